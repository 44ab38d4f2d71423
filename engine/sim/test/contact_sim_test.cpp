// Contact inside the simulation loop: energy of a bouncing sphere, static equilibrium depth,
// friction on a tilted plane, and the reports that logging and scripts read.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/error.h"
#include "robot/robot_description.h"
#include "sim/simulation.h"
#include "sim/test/panda_test_support.h"

namespace clampsim::sim {
namespace {

namespace fs = std::filesystem;

// Per process, so that tests running in parallel never read a file another one is writing.
std::string WriteUrdf(const std::string& name, const std::string& text) {
  return test::WriteTempFile(std::to_string(::getpid()) + "_" + name, text);
}

// A 0.5 kg sphere of radius 5 cm on a vertical slider.
std::string BallUrdf() {
  return WriteUrdf("clampsim_ball.urdf", R"(<robot name="ball">
  <link name="base"/>
  <link name="ball">
    <inertial><mass value="0.5"/><inertia ixx="5e-4" iyy="5e-4" izz="5e-4" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="z" type="prismatic"><parent link="base"/><child link="ball"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="100" velocity="10"/></joint>
</robot>)");
}

// A 1 kg box 10 x 10 x 5 cm on an x-z planar slider.
std::string BlockUrdf() {
  return WriteUrdf("clampsim_block.urdf", R"(<robot name="block">
  <link name="base"/>
  <link name="carriage"><inertial><mass value="1e-3"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="block">
    <inertial><mass value="1"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.05"/></geometry></collision>
  </link>
  <joint name="x" type="prismatic"><parent link="base"/><child link="carriage"/><axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" effort="100" velocity="10"/></joint>
  <joint name="z" type="prismatic"><parent link="carriage"/><child link="block"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="100" velocity="10"/></joint>
</robot>)");
}

robot::DriveParams NoDrive(int n) {
  robot::DriveParams drive;
  drive.joints.assign(n, robot::JointDriveParams{});
  drive.tau_rate_max = 0;
  return drive;
}

robot::RobotOptions Rigid() {
  robot::RobotOptions o;
  o.joints = robot::JointMode::kRigid;
  o.joint_limits = false;
  return o;
}

contact::EnvironmentPart Floor(double stiffness, double dissipation, double friction) {
  contact::EnvironmentPart floor;
  floor.name = "floor";
  floor.shape = contact::Shape::Plane();
  floor.material.stiffness = stiffness;
  floor.material.dissipation = dissipation;
  floor.material.friction = friction;
  return floor;
}

contact::ContactOptions RigidCovers() {
  contact::ContactOptions o;
  o.robot_material.stiffness = 1e12;  // the robot side rigid: the floor's law alone acts
  return o;
}

// The ball on its slider over a floor of the given law (the ball's side rigid).
void AddBallOverFloor(Simulation* sim, double stiffness, double dissipation) {
  sim->AddRobot(robot::LoadUrdf(BallUrdf()), NoDrive(1), Rigid());
  sim->SetContactOptions(RigidCovers());
  sim->AddEnvironmentPart(Floor(stiffness, dissipation, 0));
}

// Tests that with dissipation >= 0 a bouncing sphere never gains energy (kinetic + gravity +
// contact elastic), and loses it when dissipation > 0.
TEST(ContactSimTest, BouncingSphereNeverGainsEnergy) {
  for (const double c : {0.0, 0.5}) {
    SimulationOptions options;
    options.accuracy = 1e-8;
    options.duration = 1.0;
    Simulation sim(options);
    AddBallOverFloor(&sim, 2e4, c);
    sim.SetConfiguration(Eigen::VectorXd::Constant(1, 0.15), Eigen::VectorXd::Zero(1), false);
    const double e0 = sim.energy();
    double worst = 0, min_q = 1;
    int touching_steps = 0;
    for (int k = 0; k < 1000; ++k) {
      sim.Step(1);
      worst = std::max(worst, (sim.energy() - e0) / e0);
      min_q = std::min(min_q, sim.q()(0));
      touching_steps += sim.Contacts().empty() ? 0 : 1;
    }
    EXPECT_GT(touching_steps, 10) << "c = " << c;
    EXPECT_LT(min_q, 0.05);  // it reached the floor
    EXPECT_LT(worst, 1e-6) << "c = " << c;
    if (c > 0) {
      EXPECT_LT(sim.energy(), 0.9 * e0);
    }
  }
}

// Tests that the contact report follows the configuration a script sets at one instant: the
// contact model collides once per configuration (t, q) and serves repeated questions from it,
// so a new q at the same t must be collided afresh (sphere of radius 5 cm over a floor at z = 0).
TEST(ContactSimTest, ContactsFollowTheConfigurationSetAtOneInstant) {
  SimulationOptions options;
  options.duration = 1.0;
  Simulation sim(options);
  AddBallOverFloor(&sim, 5e4, 0);
  for (const double z : {0.04, 0.2, 0.045, 0.045, 0.0499, 0.06, 0.03}) {
    sim.SetConfiguration(Eigen::VectorXd::Constant(1, z), Eigen::VectorXd::Zero(1), false);
    const std::vector<contact::PairReport> contacts = sim.Contacts();
    const double depth = 0.05 - z;
    SCOPED_TRACE("z = " + std::to_string(z));
    if (depth <= 0) {
      EXPECT_TRUE(contacts.empty());
      continue;
    }
    ASSERT_EQ(contacts.size(), 1u);
    EXPECT_NEAR(contacts[0].depth, depth, 1e-9);
    EXPECT_NEAR(contacts[0].normal_force, 5e4 * depth, 1e-4);
  }
}

// Tests that a sphere resting on a linear floor settles at the depth m g / k within 1%.
TEST(ContactSimTest, RestingDepthIsWeightOverStiffness) {
  SimulationOptions options;
  options.duration = 2.0;
  Simulation sim(options);
  AddBallOverFloor(&sim, 5e4, 2.0);
  sim.SetConfiguration(Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Zero(1), false);
  sim.Run();
  const std::vector<contact::PairReport> contacts = sim.Contacts();
  ASSERT_EQ(contacts.size(), 1u);
  const double expected = 0.5 * 9.81 / 5e4;
  EXPECT_NEAR(contacts[0].depth / expected, 1.0, 0.01);
  EXPECT_NEAR(contacts[0].normal_force / (0.5 * 9.81), 1.0, 0.01);
  EXPECT_EQ(contacts[0].link, "ball");
  EXPECT_EQ(contacts[0].part, "floor");
  EXPECT_TRUE(contacts[0].n_W.isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
}

// Runs the block on the floor with gravity tilted by `angle` about y (a plane tilted the
// other way) and returns how far it moved along x in `duration` s.
double SlideDistance(double angle, double mu, contact::FrictionModel model, double duration,
                     double min_stretch = contact::ContactOptions{}.stiction_min_stretch) {
  SimulationOptions options;
  options.duration = duration;
  options.gravity_W = 9.81 * Eigen::Vector3d(std::sin(angle), 0, -std::cos(angle));
  Simulation sim(options);
  sim.AddRobot(robot::LoadUrdf(BlockUrdf()), NoDrive(2), Rigid());
  contact::ContactOptions contact_options = RigidCovers();
  contact_options.robot_material.friction = mu;
  contact_options.friction_model = model;
  contact_options.v_slip = 1e-3;  // sharp regularization for this test
  contact_options.stiction_min_stretch = min_stretch;
  sim.SetContactOptions(contact_options);
  sim.AddEnvironmentPart(Floor(1e5, 1.0, mu));
  // Start at rest on the floor at its equilibrium depth.
  Eigen::VectorXd q(2);
  q << 0, 0.025 - 9.81 * std::cos(angle) / 1e5;
  sim.SetConfiguration(q, Eigen::VectorXd::Zero(2), false);
  sim.Run();
  return sim.q()(0);
}

// Tests that a block on a tilted plane sticks below atan(mu) and slides above it, with the
// sliding acceleration g (sin a - mu cos a), for both friction models. The acceleration is
// taken from x at 0.5, 1 and 1.5 s, so the start (a stick spring stretching, an overshoot that
// slips a little) does not enter it. Regularized friction creeps below atan(mu) at about v_slip
// for good; stiction stops.
TEST(ContactSimTest, BlockSticksBelowFrictionAngleAndSlidesAbove) {
  const double mu = 0.5, critical = std::atan(mu);
  const double a = 1.2 * critical, expected = 9.81 * (std::sin(a) - mu * std::cos(a));
  for (const auto model : {contact::FrictionModel::kStiction, contact::FrictionModel::kRegularized}) {
    const bool stiction = model == contact::FrictionModel::kStiction;
    const char* name = stiction ? "stiction" : "regularized";
    for (const double below : {0.8, 0.98}) {
      const double x1 = SlideDistance(below * critical, mu, model, 1.0);
      const double x2 = SlideDistance(below * critical, mu, model, 1.5);
      std::printf("%s at %.2f atan(mu): %.3g m in 1 s, %.3g m/s after\n", name, below, x1,
                  (x2 - x1) / 0.5);
      // Stiction's stretch before slip is its floor here, 10 um (mu d / ratio would be 5 um): a
      // creep of 1 um/s shows. Released at rest with no stretch under 0.98 of the Coulomb
      // limit, the block overshoots past the limit and slips about 0.2 mm before it sticks.
      if (stiction) {
        EXPECT_LT(std::abs(x2 - x1) / 0.5, 1e-6) << name << " at " << below;
      } else if (below == 0.98) {
        EXPECT_GT(std::abs(x2 - x1) / 0.5, 1e-5) << "regularized creeps";
      }
      EXPECT_LT(std::abs(x1), stiction ? 4e-4 : 5e-3);
    }
    const double x05 = SlideDistance(a, mu, model, 0.5), x10 = SlideDistance(a, mu, model, 1.0),
                 x15 = SlideDistance(a, mu, model, 1.5);
    const double accel = (x15 - 2 * x10 + x05) / (0.5 * 0.5);
    std::printf("%s above: %.4g m/s^2 (Coulomb %.4g)\n", name, accel, expected);
    EXPECT_NEAR(accel / expected, 1.0, 0.01) << name;
  }
}

// Tests that a lightly loaded stuck contact settles at the stretch its friction force needs,
// m g sin(a) = k_t s: with the floor on the stretch before slip (min_stretch), k_t is the
// Coulomb limit over it, mu m g cos(a) / min_stretch, so s = min_stretch tan(a) / mu; without
// it, k_t is ratio times the normal stiffness. The block's 9.4 N on the floor (depth 94 um)
// would slip after mu d / ratio = 4.7 um: the floor of 10 um applies.
TEST(ContactSimTest, LightStictionStretchesToItsFloor) {
  const double mu = 0.5, a = 0.5 * std::atan(mu), g = 9.81;
  const double s_min = contact::ContactOptions{}.stiction_min_stretch;
  const double with_floor = SlideDistance(a, mu, contact::FrictionModel::kStiction, 1.0);
  EXPECT_NEAR(with_floor / (s_min * std::tan(a) / mu), 1.0, 0.01);
  const double k = 1 / (1 / 1e5 + 1 / 1e12);  // the floor in series with the rigid cover
  const double without = SlideDistance(a, mu, contact::FrictionModel::kStiction, 1.0, 0);
  EXPECT_NEAR(without / (1.001 * g * std::sin(a) / (10 * k)), 1.0, 0.01);
  std::printf("stretch at rest: %.4g m with the floor, %.4g m without\n", with_floor, without);
}

// The stretch at rest of the block on a plane tilted by a = 0.5 atan(mu) (as above, no floor on
// the stretch before slip): on the environment's floor (a hard pair) or on a fixed tissue slab
// (a body part with the hand region's faces, 2 k_eff = 1.5e5 N/m), at the given ratios.
double RestingStretch(bool on_tissue, double hard_ratio, double tissue_ratio) {
  const double mu = 0.5, a = 0.5 * std::atan(mu);
  SimulationOptions options;
  options.duration = 1.0;
  options.gravity_W = 9.81 * Eigen::Vector3d(std::sin(a), 0, -std::cos(a));
  Simulation sim(options);
  sim.AddRobot(robot::LoadUrdf(BlockUrdf()), NoDrive(2), Rigid());
  contact::ContactOptions contact_options = RigidCovers();
  contact_options.robot_material.friction = mu;
  contact_options.stiction_min_stretch = 0;
  contact_options.stiction_ratio = hard_ratio;
  contact_options.tissue_stiction_ratio = tissue_ratio;
  sim.SetContactOptions(contact_options);
  double k = 1e5;
  if (on_tissue) {
    BodyPartSpec slab;
    slab.name = "slab";
    slab.item.name = "slab";
    slab.item.region = "hands_and_fingers";
    slab.item.shape = contact::Shape::Box(1, 1, 0.1);
    slab.region.name = "hands_and_fingers";
    slab.region.F_qs = 140;
    slab.region.k_eff = 75e3;
    slab.region.m_eff = 0.6;
    slab.fixed = true;
    slab.friction = mu;
    slab.X_WP.translation() << 0, 0, -0.05;  // top face at z = 0
    sim.AddBodyPart(slab);
    k = 2 * 75e3;
  } else {
    sim.AddEnvironmentPart(Floor(1e5, 1.0, mu));
  }
  Eigen::VectorXd q(2);
  q << 0, 0.025 - 9.81 * std::cos(a) / k;
  sim.SetConfiguration(q, Eigen::VectorXd::Zero(2), false);
  sim.Run();
  return sim.q()(0);
}

// Tests that a pair with tissue sticks at tissue_stiction_ratio and a pair of two hard bodies
// at stiction_ratio: the stretch at rest, m g sin(a) / (ratio k), scales with the ratio of its
// own pair and not with the other.
TEST(ContactSimTest, TissuePairsStickAtTheTissueRatio) {
  const double tissue = RestingStretch(true, 10, 2.0 / 3.0);
  const double mu = 0.5, a = 0.5 * std::atan(mu);
  const double k = 1 / (1 / 1.5e5 + 1 / 1e12);
  EXPECT_NEAR(tissue / (9.81 * std::sin(a) / (2.0 / 3.0 * k)), 1.0, 0.02);
  EXPECT_NEAR(tissue / RestingStretch(true, 10, 10), 15.0, 0.15);
  EXPECT_EQ(tissue, RestingStretch(true, 30, 2.0 / 3.0));  // the hard ratio does not enter
  const double hard = RestingStretch(false, 10, 2.0 / 3.0);
  EXPECT_NEAR(hard / RestingStretch(false, 30, 2.0 / 3.0), 3.0, 0.03);
  EXPECT_EQ(hard, RestingStretch(false, 10, 10));  // nor the tissue ratio on the floor
  std::printf("stretch at rest: %.4g m on tissue, %.4g m on the floor\n", tissue, hard);
}

// Tests that environment parts are validated and named.
TEST(ContactSimTest, BadEnvironmentIsNamed) {
  Simulation sim(SimulationOptions{});
  try {
    sim.AddEnvironmentPart(Floor(-5, 0, 0.5));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "environment part 'floor': stiffness = -5 is invalid: "
                                     "expected a positive finite stiffness in N/m^exponent");
  }
  sim.AddEnvironmentPart(Floor(1e4, 0, 0.5));
  EXPECT_THROW(sim.AddEnvironmentPart(Floor(1e4, 0, 0.5)), Error);  // duplicate name
}

}  // namespace
}  // namespace clampsim::sim
