// The anthropometric human in the loop: it stands still, a pushed hand swings at the wrist,
// joint targets follow a minimum-jerk path, and a human placed into the scene is an error.
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "common/error.h"
#include "control/joint_controllers.h"
#include "robot/robot_description.h"
#include "sim/simulation.h"
#include "sim/test/human_test_support.h"
#include "sim/test/panda_test_support.h"

namespace clampsim::sim {
namespace {

// A 50th percentile man standing 1.5 m behind the pusher (x = -1.5), facing +x.
HumanSpec Person(const std::string& posture = "standing") {
  human::HumanOptions o;
  o.posture = posture;
  return test::MakePerson(o, Eigen::Isometry3d(Eigen::Translation3d(-1.5, 0, 0)));
}

void AddScene(Simulation* sim, const HumanSpec& person) {
  test::AddRigidPusher(sim);
  contact::EnvironmentPart floor;  // under the person only: the plate is at the origin
  floor.name = "floor";
  floor.shape = contact::Shape::Box(1, 1, 0.1);
  floor.X_WP.translation() << -1.5, 0, -0.05;
  sim->AddEnvironmentPart(floor);
  sim->AddHuman(person);
}

SimulationOptions Options(double duration) {
  SimulationOptions o;
  o.duration = duration;
  return o;
}

double RotationAngle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// Tests that a standing person left alone keeps its base and its posture over 3 s.
TEST(HumanSimTest, StandingHumanStaysStanding) {
  Simulation sim(Options(3));
  AddScene(&sim, Person());
  sim.SetConfiguration(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), false);
  const Eigen::Isometry3d trunk0 = sim.HumanSegmentPose("trunk");
  const Eigen::Isometry3d head0 = sim.HumanSegmentPose("head");
  sim.Run();
  const Eigen::Isometry3d trunk1 = sim.HumanSegmentPose("trunk");
  EXPECT_LT((trunk1.translation() - trunk0.translation()).norm(), 1e-4);
  EXPECT_LT(RotationAngle(trunk0, trunk1), 1e-4);
  EXPECT_LT((sim.HumanSegmentPose("head").translation() - head0.translation()).norm(), 1e-4);
  EXPECT_NEAR(sim.HumanJointAngle("elbow_r"), 0.15, 1e-4);
  EXPECT_NEAR(sim.HumanJointAngle("shoulder_l_abduction"), 0.12, 1e-4);
  // The soles stay just above the floor: the base holds the person.
  for (const contact::PairReport& r : sim.Contacts()) EXPECT_NE(r.part, "floor") << r.link;
}

// Tests that a 1 N push on the palm swings the hand at the wrist: the wrist angle moves, the
// forearm turns less than the hand.
TEST(HumanSimTest, PushedHandSwingsAtTheWrist) {
  Simulation sim(Options(0.4));
  AddScene(&sim, Person());
  sim.SetConfiguration(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), false);
  const Eigen::Isometry3d hand0 = sim.HumanSegmentPose("hand_r");
  const Eigen::Isometry3d forearm0 = sim.HumanSegmentPose("forearm_r");
  const double wrist0 = sim.HumanJointAngle("wrist_r_flexion");
  // On the palm's centre (the palm faces +y on the right hand), pushing it outward.
  sim.AddHumanForce("hand_r", Eigen::Vector3d(0, 0.015, -0.09), Eigen::Vector3d(0, -1, 0));
  sim.Run();
  const double wrist = sim.HumanJointAngle("wrist_r_flexion") - wrist0;
  const double hand_turn = RotationAngle(hand0, sim.HumanSegmentPose("hand_r"));
  const double forearm_turn = RotationAngle(forearm0, sim.HumanSegmentPose("forearm_r"));
  std::printf("wrist %.4f rad, hand turned %.4f rad, forearm %.4f rad\n", wrist, hand_turn,
              forearm_turn);
  EXPECT_LT(wrist, -0.02);  // extension: the palm pushed back
  EXPECT_LT(forearm_turn, 0.5 * hand_turn);
}

// Tests that a joint target follows the minimum-jerk path and ends at its angle at rest.
TEST(HumanSimTest, MinimumJerkTargetReachesItsAngleWithZeroEndVelocity) {
  Simulation sim(Options(5));
  AddScene(&sim, Person());
  sim.SetConfiguration(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), false);
  sim.AddHumanJointTarget("elbow_r", 1.15, 1.0);
  sim.Step(500);
  // Halfway the blend 10 s^3 - 15 s^4 + 6 s^5 is 1/2 (the reference set at t = 0.499 s).
  const double tau = 0.499;
  const double blend = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
  EXPECT_NEAR(sim.HumanJointReference("elbow_r"), 0.15 + blend, 1e-12);
  sim.Step(499);
  const double before_end = sim.HumanJointReference("elbow_r");
  sim.Step(2);
  EXPECT_DOUBLE_EQ(sim.HumanJointReference("elbow_r"), 1.15);
  // The reference arrives with zero slope: its last millisecond moved it by O(dt^3).
  EXPECT_LT(1.15 - before_end, 1e-7);
  sim.Run();
  EXPECT_NEAR(sim.HumanJointAngle("elbow_r"), 1.15, 1e-3);
  EXPECT_NEAR(sim.HumanJointRate("elbow_r"), 0, 1e-3);
}

// Tests that a human placed into the environment at the start is an error naming it, also
// when his base and joints are held (his geometry then never moves, and exerts no force).
TEST(HumanSimTest, OverlapAtStartIsAnError) {
  for (const bool held : {false, true}) {
    Simulation sim(Options(0.1));
    human::HumanOptions o;
    if (held) {
      o.fixed_joints = {"base"};
      for (const human::Segment& seg : Person().model.segments)
        if (seg.parent >= 0) o.fixed_joints.push_back(seg.joint);
    }
    HumanSpec person = test::MakePerson(o, Eigen::Isometry3d(Eigen::Translation3d(-1.5, 0, -0.05)));
    AddScene(&sim, person);  // feet 5 cm into the floor
    try {
      sim.Run();
      ADD_FAILURE() << "no error, held " << held;
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("sim:human 'human': segment '"), std::string::npos) << m;
      EXPECT_NE(m.find("_r' overlaps 'floor' by"), std::string::npos) << m;
    }
  }
}

// Tests that unknown segment and joint names are errors listing the valid ones.
TEST(HumanSimTest, UnknownNamesListTheValidOnes) {
  Simulation sim(Options(0.1));
  AddScene(&sim, Person());
  try {
    sim.HumanJointAngle("ankle_r");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(valid: neck_flexion, "), std::string::npos) << e.what();
  }
  try {
    sim.AddHumanForce("tail", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(valid: trunk, head, "), std::string::npos) << e.what();
  }
}


// Tests that a small probe touching each of ISO/TS 15066 Table A.2's 29 body areas on the
// standing person is reported under that area (the right hand dominant), the thumbs' too, and
// that a probe on a foot is reported on the foot's own area, outside the table.
TEST(HumanSimTest, ProbeOnEachAreaIsReportedUnderIt) {
  HumanSpec person = Person();
  person.overlap_tolerance = 0.01;  // the probes press into the surface
  const human::HumanModel& m = person.model;
  auto dims = [&](const std::string& geometry) {
    for (const auto& s : m.segments)
      for (const auto& g : s.geometries)
        if (g.name == geometry) return g;
    ADD_FAILURE() << geometry;
    return human::SegmentGeometry();
  };
  struct Probe {
    std::string geometry, area;
    Eigen::Vector3d p_G, n_G;  // surface point and outward normal in the geometry frame
  };
  std::vector<Probe> probes;
  // An ellipsoid or elliptic cylinder of semi-axes (a, b, c) about its centre, at direction d.
  auto ellipsoid = [&](const std::string& name, const std::string& area, Eigen::Vector3d d,
                       bool cylinder) {
    const Eigen::AlignedBox3d box = human::GeometryBounds(dims(name));
    const Eigen::Vector3d abc = box.sizes() / 2;
    if (cylinder) d.z() = 0;
    const Eigen::Vector3d q = d.cwiseQuotient(abc);
    const Eigen::Vector3d p = d / q.norm();
    probes.push_back({name, area, p, p.cwiseQuotient(abc.cwiseProduct(abc)).normalized()});
  };
  ellipsoid("head", "middle_of_forehead", {1, 0, 0.5}, false);
  ellipsoid("head", "temple", {0, 1, 0.3}, false);
  ellipsoid("head", "masticatory_muscle", {1, 0.3, -0.5}, false);
  ellipsoid("thorax", "sternum", {1, 0, 0}, true);
  ellipsoid("thorax", "pectoral_muscle", {std::cos(M_PI / 4), std::sin(M_PI / 4), 0}, true);
  ellipsoid("thorax", "shoulder_joint", {-1, 0, 0}, true);
  ellipsoid("abdomen", "abdominal_muscle", {1, 0, 0}, true);
  ellipsoid("abdomen", "fifth_lumbar_vertebra", {-1, 0, 0}, true);
  ellipsoid("pelvis", "pelvic_bone", {1, 0, 0}, true);
  // Capsules: radius r, axis z; (x, y) the side, z along the axis.
  auto capsule = [&](const std::string& name, const std::string& area, double x, double y, double z) {
    const double r = dims(name).shape.size.x();
    const Eigen::Vector3d n(x, y, 0);
    probes.push_back({name, area, Eigen::Vector3d(r * x, r * y, z), n});
  };
  const double L_ua = m.lengths.at("upper_arm"), L_th = m.lengths.at("thigh");
  const double neck_half = dims("neck").shape.size.y() / 2;
  capsule("neck", "neck_muscle", 1, 0, -neck_half / 2);
  capsule("neck", "seventh_neck_muscle", -1, 0, -neck_half / 2);
  capsule("upper_arm_r", "deltoid_muscle", 0, -1, L_ua / 3);
  capsule("upper_arm_r", "humerus", 0, -1, -L_ua / 4);
  capsule("forearm_r", "radial_bone", 1, 0, 0);
  capsule("forearm_r", "forearm_muscle", 0, 1, 0);  // the palm side faces +y on the right
  capsule("forearm_r", "arm_nerve", -1, 0, 0);
  capsule("thigh_r", "thigh_muscle", 1, 0, 0);
  capsule("thigh_r", "kneecap", 1, 0, -0.35 * L_th);
  capsule("shank_r", "middle_of_shin", 1, 0, 0);
  capsule("shank_r", "calf_muscle", -1, 0, 0);
  // Boxes: a point on a face, the face's normal.
  auto box = [&](const std::string& name, const std::string& area, const Eigen::Vector3d& f,
                 int axis, double sign) {
    const Eigen::Vector3d half = dims(name).shape.size / 2;
    Eigen::Vector3d p = f.cwiseProduct(half);
    p(axis) = sign * half(axis);
    probes.push_back({name, area, p, sign * Eigen::Vector3d::Unit(axis)});
  };
  for (const char* side : {"_r", "_l"}) {
    const std::string s = side, dn = s == "_r" ? "_d" : "_nd";
    const double medial = s == "_r" ? 1 : -1;  // the palm's side in y
    box("hand" + s, "palm" + dn, {-0.5, 0, 0}, 1, medial);
    box("hand" + s, "back_of_hand" + dn, {0, 0, 0}, 1, -medial);
    box("fingers" + s, "forefinger_pad" + dn, {0.75, 0, -0.7}, 1, medial);
    box("fingers" + s, "forefinger_end_joint" + dn, {0.75, 0, -0.7}, 1, -medial);
  }
  box("hand_r", "thenar_eminence", {0.5, 0, 0.5}, 1, 1);
  ASSERT_EQ(probes.size(), 29u);
  // The thumbs (Table A.2 has none): the distal half the forefinger's areas, the base the
  // thenar eminence and the back of the hand.
  const double thumb_half = dims("thumb_r").shape.size.y() / 2;
  capsule("thumb_r", "forefinger_pad_d", 0, 1, thumb_half / 2);
  capsule("thumb_r", "forefinger_end_joint_d", 0, -1, thumb_half / 2);
  capsule("thumb_r", "thenar_eminence", 0, 1, -thumb_half / 2);
  capsule("thumb_r", "back_of_hand_d", 0, -1, -thumb_half / 2);
  capsule("thumb_l", "forefinger_pad_nd", 0, -1, thumb_half / 2);
  capsule("thumb_l", "back_of_hand_nd", 0, 1, -thumb_half / 2);
  // The feet (Table A.2 has none): their own area, "foot", on the toes' end and the instep.
  box("foot_r", "foot", {0, 0, 0}, 0, 1);
  box("foot_l", "foot", {0.8, 0, 0}, 2, 1);
  Simulation sim(Options(0.1));
  AddScene(&sim, person);
  const double r = 0.004;
  for (size_t k = 0; k < probes.size(); ++k) {
    contact::EnvironmentPart probe;
    probe.name = "probe" + std::to_string(k);
    probe.shape = contact::Shape::Sphere(r);
    // 0.5 mm into primitives; 3 mm into the generated meshes, whose facets lie up to about
    // 2 mm inside the surface they approximate.
    const bool mesh = dims(probes[k].geometry).shape.type == contact::ShapeType::kMesh;
    probe.X_WP.translation() = sim.HumanGeometryPose(probes[k].geometry) *
                               (probes[k].p_G + probes[k].n_G.normalized() * (r - (mesh ? 3e-3 : 5e-4)));
    sim.AddEnvironmentPart(probe);
  }
  sim.SetConfiguration(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), false);
  std::set<std::string> areas;
  for (size_t k = 0; k < probes.size(); ++k) {
    bool found = false;
    for (const contact::PairReport& c : sim.Contacts()) {
      if (c.part != "probe" + std::to_string(k) || c.link != probes[k].geometry) continue;
      found = true;
      EXPECT_EQ(c.body_area, probes[k].area) << probes[k].geometry;
      areas.insert(c.body_area);
    }
    EXPECT_TRUE(found) << "no contact of the probe on " << probes[k].geometry << " ("
                       << probes[k].area << ")";
  }
  EXPECT_EQ(areas.count("foot"), 1u);
  areas.erase("foot");
  EXPECT_EQ(areas.size(), 29u);  // every Table A.2 area
  for (const std::string& id : areas) EXPECT_TRUE(person.areas.at(id).table_a2) << id;
  EXPECT_FALSE(person.areas.at("foot").table_a2);
}

// A one-joint robot: a 0.5 kg pad (2 x 4 x 4 cm) on a slider along its base's x; per process.
std::string PadUrdf() {
  return test::SliderUrdf("clampsim_pad_" + std::to_string(::getpid()) + ".urdf", "pad", "pad", 0.5,
                          1e-4, "<box size=\"0.02 0.04 0.04\"/>", "1 0 0", 1000);
}

// Adds the pad 5 mm off a surface point p_face of outward normal n_out (y_W: the pad's y
// along the surface), its axis along -n_out, pushed by a force ramped to `push` N over 0.5 s
// and damped (10 N s/m).
void AddPadFacing(Simulation* sim, const Eigen::Vector3d& p_face, const Eigen::Vector3d& n_out,
                  const Eigen::Vector3d& y_W, double push) {
  robot::RobotOptions rigid;
  rigid.joints = robot::JointMode::kRigid;
  rigid.joint_limits = false;
  Eigen::Matrix3d R;
  R.col(0) = -n_out;
  R.col(1) = y_W;
  R.col(2) = R.col(0).cross(R.col(1));
  rigid.X_WB.linear() = R;
  rigid.X_WB.translation() = p_face + n_out * (0.01 + 0.005);  // the pad's face 5 mm off
  robot::DriveParams drive;
  drive.joints.assign(1, robot::JointDriveParams{});
  drive.tau_rate_max = 0;
  sim->AddRobot(robot::LoadUrdf(PadUrdf()), drive, rigid);
  sim->SetController(std::make_unique<control::FunctionController>(
      "push", [push](const control::JointSensors& s) {
        return Eigen::VectorXd::Constant(1, push * std::min(1.0, s.t / 0.5) - 10.0 * s.qdot(0));
      }));
}

// The scene of the joint-limit tests: a person whose right wrist rests flexed at 0.9 rad (its
// range ends at 1.2 rad), every other joint held, without gravity, and the pad (a rigid
// one-joint robot) off the back of his right hand, three quarters of the palm's length from the
// wrist (AddPadFacing).
struct WristPress {
  std::unique_ptr<Simulation> sim;
  Eigen::Vector3d a_W;  // the wrist's flexion axis (the forearm's x, held)
};
WristPress PressBackOfHand(double push, const std::vector<std::string>& more_fixed = {}) {
  human::HumanOptions o;
  o.joints["wrist_r_flexion"] = 0.9;
  o.fixed_joints = {"neck", "shoulder_r", "shoulder_l", "elbow_r", "elbow_l", "wrist_l",
                    "hip_r", "hip_l", "knee_r", "knee_l"};
  o.fixed_joints.insert(o.fixed_joints.end(), more_fixed.begin(), more_fixed.end());
  const HumanSpec person = test::MakePerson(o, Eigen::Isometry3d(Eigen::Translation3d(-1.5, 0, 0)));
  SimulationOptions options;
  options.duration = 1.5;
  options.gravity_W.setZero();
  WristPress w;
  w.sim = std::make_unique<Simulation>(options);
  // The back of the hand (the palm box's -y face on the right hand) at rest, from the model.
  const std::vector<Eigen::Isometry3d> X_HS = human::RestPoses(person.model);
  const int i_hand = person.model.FindSegment("hand_r");
  const int i_forearm = person.model.FindSegment("forearm_r");
  const human::SegmentGeometry& palm = person.model.segments[i_hand].geometries.front();
  const Eigen::Isometry3d X_WG = person.X_WH * X_HS[i_hand] * palm.X_SG;
  const Eigen::Vector3d n_out = X_WG.linear() * -Eigen::Vector3d::UnitY();
  const Eigen::Vector3d p_face =
      X_WG * Eigen::Vector3d(0, -palm.shape.size.y() / 2, -palm.shape.size.z() / 4);
  w.a_W = (person.X_WH * X_HS[i_forearm]).linear().col(0);
  AddPadFacing(w.sim.get(), p_face, n_out, X_WG.linear().col(0), push);
  w.sim->AddHuman(person);
  w.sim->SetConfiguration(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), false);
  return w;
}

// Tests that a link pressing the back of the hand with 30 N drives the wrist past its range (1.2 rad) into
// its stop, and that the clamp truth reports a clamp of the hand against the wrist's limit,
// with the stop's force: the stop's torque, 20 x 1.5 N m/rad x (angle - 1.2 rad) (x (1 + 1 s/rad
// x rate), Hunt-Crossley; bodyparts/human.lua and scene_human.cpp), over the lever of the
// link's contact point about the flexion axis, directed against the link's push.
TEST(HumanSimTest, HandPressedPastTheWristsRangeIsClampedAgainstTheJointLimit) {
  WristPress w = PressBackOfHand(30);
  Simulation& sim = *w.sim;
  sim.Run();
  const double angle = sim.HumanJointAngle("wrist_r_flexion");
  const double rate = sim.HumanJointRate("wrist_r_flexion");
  std::printf("wrist %.4f rad, rate %.2g rad/s\n", angle, rate);
  EXPECT_GT(angle, 1.2);         // past the range
  EXPECT_LT(angle, 1.2 + 0.1);   // and held by the stop
  const contact::PairReport* press = nullptr;
  for (const contact::PairReport& r : sim.Contacts())
    if (r.link == "pad" && r.part == "hand_r" && (!press || r.normal_force > press->normal_force)) press = &r;
  ASSERT_NE(press, nullptr);
  const std::vector<PartSupport> supports = sim.HumanJointLimitSupports();
  ASSERT_EQ(supports.size(), 1u);
  const PartSupport& s = supports[0];
  EXPECT_EQ(s.part, "hand_r");
  EXPECT_EQ(s.what, "joint_limit:wrist_r");
  const Eigen::Vector3d r = press->p_WC - sim.HumanSegmentPose("hand_r").translation();
  const double lever = (r - r.dot(w.a_W) * w.a_W).norm();
  const double stop = 20 * 1.5 * (angle - 1.2) * (1 + rate);
  std::printf("press %.2f N at lever %.4f m; stop %.4f N m; support %.2f N\n", press->normal_force,
              lever, stop, s.force);
  // (the axis from the rest pose: the compliant base has turned it by micro-radians since)
  EXPECT_NEAR(s.force * lever, stop, 1e-4 * stop);
  EXPECT_NEAR(s.d_W.norm(), 1, 1e-12);
  EXPECT_LT(s.d_W.dot(-press->n_W), std::cos(0.75 * M_PI));  // opposes the link's push
  const ClampTruth* truth = sim.clamp_truth();
  ASSERT_NE(truth, nullptr);
  EXPECT_TRUE(truth->clamped("hand_r"));
  // The truth's last step saw the state one step before this one.
  EXPECT_NEAR(truth->force("hand_r"), std::min(s.force, press->normal_force), 1e-3 * s.force);
  ASSERT_FALSE(truth->episodes().empty());
  const ClampEpisode& e = truth->episodes().back();
  EXPECT_EQ(e.part, "hand_r");
  EXPECT_EQ(e.against, std::set<std::string>{"joint_limit:wrist_r"});
  EXPECT_EQ(e.links, std::set<std::string>{"pad"});
  EXPECT_FALSE(e.end_step.has_value());
}

// Tests that a link pressing a segment of a held base (here the hand, its wrist held too) is
// a warning, once, naming the link, the segment and the remedy: the truth cannot judge a
// segment that cannot be pushed away. A hand free to turn at the wrist of a held person, and a
// held hand on the compliant base, are not.
TEST(HumanSimTest, PressOnAHeldBaseIsAWarning) {
  auto warnings = [](const std::vector<std::string>& more_fixed) {
    WristPress w = PressBackOfHand(3, more_fixed);
    w.sim->Run();
    EXPECT_EQ(w.sim->status(), RunStatus::kCompleted);
    return w.sim->warnings();
  };
  const std::vector<std::string> held = warnings({"base", "wrist_r"});
  ASSERT_EQ(held.size(), 1u);
  std::printf("%s\n", held[0].c_str());
  for (const char* word : {"pad presses 'hand_r' with ", "the held base (fixed_joints \"base\")",
                           "the clamp truth does not judge it", "compliant base"})
    EXPECT_NE(held[0].find(word), std::string::npos) << word;
  EXPECT_TRUE(warnings({"base"}).empty());     // the hand turns at the wrist: judged
  EXPECT_TRUE(warnings({"wrist_r"}).empty());  // the compliant base gives way: judged
}

// Tests that the same press at 3 N turns the wrist by about 0.15 rad, within its range: no
// support from the joint limit, no clamp.
TEST(HumanSimTest, HandPressedWithinTheWristsRangeIsNotClamped) {
  WristPress w = PressBackOfHand(3);
  Simulation& sim = *w.sim;
  sim.Run();
  const double angle = sim.HumanJointAngle("wrist_r_flexion");
  std::printf("wrist %.4f rad\n", angle);
  EXPECT_GT(angle, 0.95);  // the press turned it
  EXPECT_LT(angle, 1.2);   // within the range
  bool pressed = false;
  for (const contact::PairReport& r : sim.Contacts()) pressed = pressed || (r.link == "pad" && r.normal_force > 1);
  EXPECT_TRUE(pressed);
  EXPECT_TRUE(sim.HumanJointLimitSupports().empty());
  ASSERT_NE(sim.clamp_truth(), nullptr);
  EXPECT_TRUE(sim.clamp_truth()->episodes().empty());
}

// The pad 5 mm off the front of the right foot (the foot box's +x face) at its rest pose.
void AddPadAtFoot(Simulation* sim, const HumanSpec& person, double push) {
  const int i_shank = person.model.FindSegment("shank_r");
  const human::SegmentGeometry* foot = nullptr;
  for (const auto& g : person.model.segments[i_shank].geometries) if (g.name == "foot_r") foot = &g;
  ASSERT_NE(foot, nullptr);
  const Eigen::Isometry3d X_WG = person.X_WH * human::RestPoses(person.model)[i_shank] * foot->X_SG;
  AddPadFacing(sim, X_WG * Eigen::Vector3d(foot->shape.size.x() / 2, 0, 0), X_WG.linear().col(0),
               X_WG.linear().col(1), push);
}

// Tests that the pad pressing the toes' end of the right foot is an ISO/TS 15066 contact on the
// area "foot", of the lower legs, reported with the note that Table A.2 has no foot and its
// limits are assumed; the terminal table marks it.
TEST(HumanSimTest, FootContactIsReportedOnItsOwnArea) {
  human::HumanOptions o;
  const HumanSpec person = test::MakePerson(o, Eigen::Isometry3d(Eigen::Translation3d(-1.5, 0, 0)));
  SimulationOptions options;
  options.duration = 0.3;
  options.gravity_W.setZero();
  Simulation sim(options);
  AddPadAtFoot(&sim, person, 5);
  sim.AddHuman(person);
  sim.SetConfiguration(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), false);
  sim.Run();
  const report::IsoReport r = sim.iso_report();
  ASSERT_FALSE(r.contacts.empty());
  for (const report::ContactEpisode& e : r.contacts) {
    EXPECT_EQ(e.body_part, "foot_r");
    EXPECT_EQ(e.limits.body_area, "foot");
    EXPECT_EQ(e.limits.region, "lower_legs");
    EXPECT_DOUBLE_EQ(e.limits.F_qs, 130);
    EXPECT_NE(e.limits.area_note.find("not in ISO/TS 15066 Table A.2"), std::string::npos);
  }
  EXPECT_NE(report::FormatTable(r).find("foot*"), std::string::npos) << report::FormatTable(r);
}

// Tests that a held person's geometries stay where the person stands while the rest of the
// scene moves: with every joint and the base held, the whole person is part of Ground (static
// geometry). The pad pressed into the foot reports the depth its own position sets, at each of
// three configurations, as on the same person on the compliant base at rest.
TEST(HumanSimTest, HeldPersonsContactsFollowTheMovingPad) {
  auto foot_depths = [](bool held) {
    human::HumanOptions o;
    const HumanSpec any = test::MakePerson(o, Eigen::Isometry3d::Identity());
    if (held) {
      o.fixed_joints = {"base"};
      for (const human::Segment& seg : any.model.segments)
        if (seg.parent >= 0) o.fixed_joints.push_back(seg.joint);
    }
    const HumanSpec person = test::MakePerson(o, Eigen::Isometry3d(Eigen::Translation3d(-1.5, 0, 0)));
    SimulationOptions options;
    options.gravity_W.setZero();
    Simulation sim(options);
    AddPadAtFoot(&sim, person, 0);
    sim.AddHuman(person);
    std::vector<double> depths;
    for (const double q : {0.006, 0.009, 0.0065}) {  // the pad's face 5 mm off at q = 0
      sim.SetConfiguration(Eigen::VectorXd::Constant(1, q), Eigen::VectorXd::Zero(1), false);
      double depth = 0;
      for (const contact::PairReport& r : sim.Contacts())
        if (r.link == "pad" && r.part == "foot_r") depth = r.depth;
      depths.push_back(depth);
    }
    return depths;
  };
  const std::vector<double> held = foot_depths(true), compliant = foot_depths(false);
  const double expected[] = {0.001, 0.004, 0.0015};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(held[i], expected[i], 1e-9) << i;
    EXPECT_NEAR(held[i], compliant[i], 1e-12) << i;
  }
}

}  // namespace
}  // namespace clampsim::sim
