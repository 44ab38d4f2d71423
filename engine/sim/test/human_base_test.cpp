// The human's compliant base: the trunk on a Gimbal on a massless carrier's Translation (the
// six coordinates of Simbody's Bushing mobilizer), its springs and dampers as mobility forces,
// moves as Simbody's own Force::LinearBushing on a free trunk (built here, independently, as the
// reference), holds a push with the springs' deflection, and comes back
// to rest with its energy decreasing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "sim/scene_assembly.h"
#include "sim/test/human_test_support.h"

namespace clampsim::sim {
namespace {

const Eigen::Vector3d kGravity_W(0, 0, -9.81);

// A standing 50th percentile man, turned and moved off the origin so that the base's rest
// frame is not Ground's; `rigid`: every joint fixed, the person one body on the base.
HumanSpec Person(bool rigid = false) {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WH.translation() << 0.3, -0.2, 0.05;
  human::HumanOptions options;
  if (rigid)
    for (const human::Segment& seg : test::MakePerson(options, X_WH).model.segments)
      if (seg.parent >= 0) options.fixed_joints.push_back(seg.joint);
  return test::MakePerson(options, X_WH);
}

// A scene with only the human: mobilized body 1 is the base's carrier, 2 the trunk.
std::unique_ptr<SceneAssembly> HumanScene(bool rigid = false) {
  auto scene = std::make_unique<SceneAssembly>(kGravity_W);
  scene->AddHuman(Person(rigid));
  scene->Build();
  return scene;
}

const SimTK::MobilizedBody& Carrier(const SceneAssembly& scene) {
  return scene.system().getMatterSubsystem().getMobilizedBody(SimTK::MobilizedBodyIndex(1));
}
const SimTK::MobilizedBody& Trunk(const SceneAssembly& scene) {
  return scene.system().getMatterSubsystem().getMobilizedBody(SimTK::MobilizedBodyIndex(2));
}
// The base's six coordinates in the Bushing's order (angles, then offset), their speeds, and
// the State entries of the speeds.
SimTK::Vec6 BaseQ(const SceneAssembly& scene, const SimTK::State& s) {
  const SimTK::Vector a = Trunk(scene).getQAsVector(s), p = Carrier(scene).getQAsVector(s);
  return SimTK::Vec6(a[0], a[1], a[2], p[0], p[1], p[2]);
}
SimTK::Vec6 BaseU(const SceneAssembly& scene, const SimTK::State& s) {
  const SimTK::Vector a = Trunk(scene).getUAsVector(s), p = Carrier(scene).getUAsVector(s);
  return SimTK::Vec6(a[0], a[1], a[2], p[0], p[1], p[2]);
}
int BaseUIndex(const SceneAssembly& scene, const SimTK::State& s, int i) {
  return i < 3 ? Trunk(scene).getFirstUIndex(s) + i : Carrier(scene).getFirstUIndex(s) + i - 3;
}
void SetBase(const SceneAssembly& scene, SimTK::State* s, const SimTK::Vec6& q, const SimTK::Vec6& u) {
  Trunk(scene).setQFromVector(*s, SimTK::Vector(SimTK::Vec3(q[0], q[1], q[2])));
  Trunk(scene).setUFromVector(*s, SimTK::Vector(SimTK::Vec3(u[0], u[1], u[2])));
  Carrier(scene).setQFromVector(*s, SimTK::Vector(SimTK::Vec3(q[3], q[4], q[5])));
  Carrier(scene).setUFromVector(*s, SimTK::Vector(SimTK::Vec3(u[3], u[4], u[5])));
}


// Forces copied from the scene at one state: every body force and every mobility force
// except the base's, applied as they are (the reference's bodies are where the scene's are).
class CopiedForces final : public SimTK::Force::Custom::Implementation {
 public:
  explicit CopiedForces(const std::shared_ptr<const std::pair<SimTK::Vector_<SimTK::SpatialVec>, SimTK::Vector>>& f)
      : f_(f) {}
  void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    body_forces += f_->first;
    mobility_forces += f_->second;
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  std::shared_ptr<const std::pair<SimTK::Vector_<SimTK::SpatialVec>, SimTK::Vector>> f_;
};

// The human built the old way, from the scene's own bodies: the same tree, mass properties and
// joint frames, but the trunk on a Free mobilizer held by Simbody's Force::LinearBushing between
// the base's rest frame on Ground and the trunk frame, with the base's gains. The carrier
// becomes a massless body welded at the rest frame, so that the bodies keep their indices.
struct Reference {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Force::LinearBushing bushing;
  std::shared_ptr<std::pair<SimTK::Vector_<SimTK::SpatialVec>, SimTK::Vector>> copied =
      std::make_shared<std::pair<SimTK::Vector_<SimTK::SpatialVec>, SimTK::Vector>>();
  std::vector<SimTK::MobilizedBody> bodies;  // by the scene's MobilizedBodyIndex
  SimTK::State state;

  Reference(const SceneAssembly& scene, const SimTK::Vec6& K, const SimTK::Vec6& C) {
    const SimTK::SimbodyMatterSubsystem& m = scene.system().getMatterSubsystem();
    bodies.reserve(m.getNumBodies());  // `parent` below refers into it
    bodies.push_back(matter.updGround());
    for (SimTK::MobilizedBodyIndex i(1); i < m.getNumBodies(); ++i) {
      const SimTK::MobilizedBody& b = m.getMobilizedBody(i);
      SimTK::MobilizedBody& parent = bodies[b.getParentMobilizedBody().getMobilizedBodyIndex()];
      const SimTK::Body::Rigid body(b.getBody().getDefaultRigidBodyMassProperties());
      const SimTK::Transform X_PF = b.getDefaultInboardFrame(), X_BM = b.getDefaultOutboardFrame();
      if (i == 1) {
        EXPECT_TRUE(SimTK::MobilizedBody::Translation::isInstanceOf(b));
        EXPECT_EQ(b.getBody().getDefaultRigidBodyMassProperties().getMass(), 0);
        bodies.push_back(SimTK::MobilizedBody::Weld(parent, X_PF, SimTK::Body::Massless(), X_BM));
      } else if (i == 2) {  // the trunk: its rest frame is the carrier's inboard frame
        EXPECT_TRUE(SimTK::MobilizedBody::Gimbal::isInstanceOf(b));
        const SimTK::MobilizedBody& carrier = b.getParentMobilizedBody();
        const SimTK::Transform X_GF = carrier.getDefaultInboardFrame();
        EXPECT_EQ(b.getDefaultInboardFrame().p().norm(), 0);  // the Gimbal sits at the carrier
        EXPECT_EQ(carrier.getDefaultOutboardFrame().p().norm(), 0);
        bodies.push_back(SimTK::MobilizedBody::Free(bodies[0], X_GF, body, X_BM));
        bushing = SimTK::Force::LinearBushing(forces, bodies[0], X_GF, bodies.back(), X_BM, K, C);
      } else if (SimTK::MobilizedBody::Gimbal::isInstanceOf(b)) {
        bodies.push_back(SimTK::MobilizedBody::Gimbal(parent, X_PF, body, X_BM));
      } else if (SimTK::MobilizedBody::Universal::isInstanceOf(b)) {
        bodies.push_back(SimTK::MobilizedBody::Universal(parent, X_PF, body, X_BM));
      } else if (SimTK::MobilizedBody::Pin::isInstanceOf(b)) {
        bodies.push_back(SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM));
      } else {
        ADD_FAILURE() << "mobilized body " << i << " of an unexpected type";
      }
    }
    SimTK::Force::Custom(forces, new CopiedForces(copied));
    state = system.realizeTopology();
    system.realizeModel(state);
  }

  // Puts the reference where the scene's state s is (realized to Dynamics), with the scene's
  // applied forces less the base's mobility forces, and realizes its accelerations.
  void MatchAndRealize(const SceneAssembly& scene, const SimTK::State& s) {
    const SimTK::SimbodyMatterSubsystem& m = scene.system().getMatterSubsystem();
    copied->first = scene.system().getRigidBodyForces(s, SimTK::Stage::Dynamics);
    copied->second = SimTK::Vector(state.getNU(), 0.0);
    const SimTK::Vector& f = scene.system().getMobilityForces(s, SimTK::Stage::Dynamics);
    for (SimTK::MobilizedBodyIndex i(1); i < m.getNumBodies(); ++i) {
      const SimTK::MobilizedBody& b = m.getMobilizedBody(i);
      if (i == 1) continue;  // the carrier: welded in the reference
      if (i == 2) {
        // The trunk in its rest frame: the carrier's offset, then the Gimbal's rotation (the
        // carrier does not turn, so both mobilizers' frames are aligned with the rest frame).
        const SimTK::MobilizedBody& carrier = b.getParentMobilizedBody();
        bodies[i].setQToFitTransform(state, carrier.getMobilizerTransform(s) * b.getMobilizerTransform(s));
        bodies[i].setUToFitVelocity(
            state, SimTK::SpatialVec(b.getMobilizerVelocity(s)[0], carrier.getMobilizerVelocity(s)[1]));
        continue;
      }
      bodies[i].setQFromVector(state, b.getQAsVector(s));
      bodies[i].setUFromVector(state, b.getUAsVector(s));
      for (int k = 0; k < b.getNumU(s); ++k)
        copied->second[bodies[i].getFirstUIndex(state) + k] = f[b.getFirstUIndex(s) + k];
    }
    system.realize(state, SimTK::Stage::Acceleration);
  }
};

double Norm(const SimTK::SpatialVec& v) { return std::sqrt(v[0].normSqr() + v[1].normSqr()); }

// The human's mechanical energy: kinetic plus its springs' (the person holds their own
// weight: gravity leaves the human's bodies out, and has no potential energy of them).
double MechanicalEnergy(const SceneAssembly& scene, const SimTK::State& s) {
  scene.system().realize(s, SimTK::Stage::Dynamics);
  return scene.system().calcEnergy(s);
}

// Tests that the new base has the old one's physics: at random base displacements (rotations
// up to 0.3 rad, offsets up to 4 cm) and velocities, with the joints moved and moving too, the
// bushing mobilizer's q and u are the coordinates Force::LinearBushing infers from the two
// frames, the base's mobility forces are LinearBushing's generalized forces, its springs'
// energy is LinearBushing's, and every body's spatial acceleration is the reference's to 1e-9
// relative.
TEST(HumanBaseTest, BaseCoordinatesMatchSimbodysLinearBushingOnAFreeTrunk) {
  const auto scene = HumanScene();
  ASSERT_EQ(Carrier(*scene).getNumQ(scene->default_state()), 3);  // no quaternion
  ASSERT_EQ(Trunk(*scene).getNumQ(scene->default_state()), 3);
  // No LinearBushing is left: it would hold its dissipated energy in a z.
  EXPECT_EQ(scene->default_state().getNZ(), 0);
  const human::HumanModel& model = Person().model;
  const double kr = model.base_rot_stiffness, k = model.base_stiffness;
  const double cr = model.base_rot_damping, c = model.base_damping;
  Reference ref(*scene, SimTK::Vec6(kr, kr, kr, k, k, k), SimTK::Vec6(cr, cr, cr, c, c, c));
  const SimTK::SimbodyMatterSubsystem& matter = scene->system().getMatterSubsystem();

  double worst = 0;  // the largest relative acceleration difference seen
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int sample = 0; sample < 8; ++sample) {
    SimTK::State s = scene->default_state();
    SimTK::Vec6 q, u;
    for (int i = 0; i < 3; ++i) {
      q[i] = 0.3 * unit(rng), q[3 + i] = 0.04 * unit(rng);
      u[i] = 2.0 * unit(rng), u[3 + i] = 0.3 * unit(rng);
    }
    SetBase(*scene, &s, q, u);
    // The base's springs' energy: the human's with its joints at their rest angles.
    SimTK::State at_rest = s;
    scene->system().realize(at_rest, SimTK::Stage::Dynamics);
    ref.MatchAndRealize(*scene, at_rest);
    const double e_ref = ref.bushing.getPotentialEnergy(ref.state);
    const double e = scene->system().calcPotentialEnergy(at_rest);
    EXPECT_NEAR(e, e_ref, 1e-9 * e_ref) << "sample " << sample;
    for (SimTK::MobilizedBodyIndex i(3); i < matter.getNumBodies(); ++i) {
      const SimTK::MobilizedBody& b = matter.getMobilizedBody(i);
      for (int j = 0; j < b.getNumQ(s); ++j) {
        b.setOneQ(s, j, b.getOneQ(s, j) + 0.2 * unit(rng));
        b.setOneU(s, j, 1.0 * unit(rng));
      }
    }
    scene->system().realize(s, SimTK::Stage::Acceleration);
    ref.MatchAndRealize(*scene, s);
    SCOPED_TRACE("sample " + std::to_string(sample));

    const SimTK::Vec6 q_ref = ref.bushing.getQ(ref.state), qdot_ref = ref.bushing.getQDot(ref.state);
    const SimTK::Vec6 f_ref = ref.bushing.getF(ref.state);
    const SimTK::Vector& f = scene->system().getMobilityForces(s, SimTK::Stage::Dynamics);
    EXPECT_EQ(BaseQ(*scene, s), q);
    EXPECT_EQ(BaseU(*scene, s), u);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(q[i], q_ref[i], 1e-12) << "q " << i;
      EXPECT_NEAR(u[i], qdot_ref[i], 1e-12 * (1 + std::abs(u[i]))) << "u " << i;
      EXPECT_NEAR(f[BaseUIndex(*scene, s, i)], f_ref[i], 1e-9 * std::abs(f_ref[i]) + 1e-9) << "f " << i;
    }
    // The accelerations, relative to the largest of the reference's.
    double scale = 0;
    for (SimTK::MobilizedBodyIndex i(1); i < matter.getNumBodies(); ++i)
      scale = std::max(scale, Norm(ref.bodies[i].getBodyAcceleration(ref.state)));
    ASSERT_GT(scale, 1.0);  // the springs are stretched: not a state at rest
    for (SimTK::MobilizedBodyIndex i(2); i < matter.getNumBodies(); ++i) {  // not the carrier
      const SimTK::SpatialVec A = matter.getMobilizedBody(i).getBodyAcceleration(s);
      const SimTK::SpatialVec A_ref = ref.bodies[i].getBodyAcceleration(ref.state);
      EXPECT_LT(Norm(A - A_ref), 1e-9 * scale) << "body " << i << ": " << A << " vs " << A_ref;
      worst = std::max(worst, Norm(A - A_ref) / scale);
    }
  }
  std::printf("largest acceleration difference: %.3g of the largest acceleration\n", worst);
}

// Tests that a 100 N push on the trunk's origin (the bushing's centre) for 1.5 s deflects the
// base by F / k along the push in the base's rest frame without turning it, and that after the
// push the base comes back to rest while its energy only decreases. The person is rigid (all
// joints fixed), so the base's modes are the only ones.
TEST(HumanBaseTest, PushedBaseHoldsItsDeflectionAndReturnsToRest) {
  auto scene = HumanScene(true);
  ASSERT_EQ(scene->system().getMatterSubsystem().getNumBodies(), 3);  // Ground, carrier, trunk
  const HumanSpec person = Person();
  const double k = person.model.base_stiffness;
  const Eigen::Vector3d f_W(60, -80, 0);
  // The push lives in the State: in the default State, so every run from it is pushed.
  scene->AddHumanForce(&scene->upd_default_state(), scene->FindHumanSegment("trunk"),
                       Eigen::Vector3d::Zero(), f_W);
  auto run = [&](SimTK::State s, double duration, std::vector<double>* energy) {
    SimTK::RungeKuttaMersonIntegrator integ(scene->system());
    integ.setAccuracy(1e-8);
    integ.initialize(s);
    const double t0 = integ.getTime();
    for (int n = 1; n <= static_cast<int>(std::lround(duration / 0.005)); ++n) {
      integ.stepTo(t0 + 0.005 * n);
      if (energy) energy->push_back(MechanicalEnergy(*scene, integ.getState()));
    }
    return integ.getState();
  };
  SimTK::State pushed = run(scene->default_state(), 1.5, nullptr);
  // The rest frame is the person's (yaw 0.7 about z): the offset p_FM is expressed in it.
  const Eigen::Vector3d p_F = person.X_WH.linear().transpose() * f_W / k;
  const SimTK::Vec6 q = BaseQ(*scene, pushed);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(q[3 + i], p_F(i), 1e-3 * p_F.norm()) << "offset " << i;
    EXPECT_LT(std::abs(q[i]), 1e-4) << "angle " << i;
  }

  scene->ClearExternalForces(&pushed);
  const double e0 = MechanicalEnergy(*scene, pushed);
  EXPECT_NEAR(e0, 0.5 * f_W.squaredNorm() / k, 0.01 * e0);  // the spring's F^2 / 2k
  std::vector<double> energy;
  const SimTK::State rest = run(pushed, 3.0, &energy);
  double previous = e0;
  for (size_t n = 0; n < energy.size(); ++n) {
    EXPECT_LE(energy[n], previous + 1e-9 * e0) << "at " << 0.005 * (n + 1) << " s after the push";
    previous = energy[n];
  }
  EXPECT_LT(energy.back(), 1e-6 * e0);
  const SimTK::Vec6 q_end = BaseQ(*scene, rest), u_end = BaseU(*scene, rest);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(std::abs(q_end[i]), 1e-6) << "q " << i;
    EXPECT_LT(std::abs(u_end[i]), 1e-5) << "u " << i;
  }
}

// Tests that fixed_joints "base" holds the trunk at the compliant base's rest frame (the trunk
// is part of Ground): the same trunk pose at rest, six coordinates fewer, and a 100 N push on
// the trunk for 0.5 s moves nothing, where the compliant base deflects by F / k.
TEST(HumanBaseTest, HeldBaseKeepsTheTrunkAtItsRestFrame) {
  const HumanSpec compliant = Person();
  HumanSpec held = compliant;
  human::HumanOptions options;
  options.fixed_joints = {"base"};
  held.model = test::MakePerson(options, compliant.X_WH).model;
  ASSERT_TRUE(held.model.base_fixed);
  SceneAssembly free_scene(kGravity_W), held_scene(kGravity_W);
  free_scene.AddHuman(compliant);
  free_scene.Build();
  held_scene.AddHuman(held);
  held_scene.Build();
  EXPECT_EQ(held_scene.default_state().getNQ() + 6, free_scene.default_state().getNQ());
  EXPECT_EQ(held_scene.default_state().getNU() + 6, free_scene.default_state().getNU());
  const int trunk = held_scene.FindHumanSegment("trunk");
  auto trunk_pose = [&](const SceneAssembly& scene, const SimTK::State& s) {
    scene.system().realize(s, SimTK::Stage::Position);
    return scene.HumanSegmentPose(s, trunk);
  };
  const Eigen::Isometry3d X_rest = trunk_pose(free_scene, free_scene.default_state());
  EXPECT_TRUE(trunk_pose(held_scene, held_scene.default_state()).isApprox(X_rest, 1e-12));
  SimTK::State s = held_scene.default_state();
  held_scene.AddHumanForce(&s, trunk, Eigen::Vector3d::Zero(), Eigen::Vector3d(60, -80, 0));
  SimTK::RungeKuttaMersonIntegrator integ(held_scene.system());
  integ.setAccuracy(1e-8);
  integ.initialize(s);
  integ.stepTo(0.5);
  EXPECT_TRUE(trunk_pose(held_scene, integ.getState()).isApprox(X_rest, 1e-12));
  try {
    human::HumanOptions bad;
    bad.fixed_joints = {"pelvis"};
    test::MakePerson(bad, compliant.X_WH);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no joint 'pelvis' (valid: 'base', 'neck'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace clampsim::sim

namespace clampsim::sim {
namespace {

// Tests that a joint spring's rest angle is part of the State (a discrete variable): setting it
// in a copy of the State changes that copy's rest angle and the joint's generalized force
// there, and leaves the original State, its force and the default rest angle as they were. So a
// saved State carries the person's scripted posture with it.
TEST(HumanBaseTest, JointRestAnglesLiveInTheState) {
  const std::unique_ptr<SceneAssembly> scene = HumanScene();
  const std::pair<int, int> elbow = scene->FindHumanCoordinate("elbow_r");
  const SimTK::State& original = scene->default_state();
  SimTK::State copy = original;
  const double rest = scene->HumanJointRest(original, elbow);
  scene->SetHumanJointRest(&copy, elbow, rest + 0.3);
  EXPECT_NEAR(scene->HumanJointRest(copy, elbow), rest + 0.3, 1e-15);
  EXPECT_EQ(scene->HumanJointRest(original, elbow), rest);
  auto mobility_forces = [&](const SimTK::State& s) {
    scene->system().realize(s, SimTK::Stage::Dynamics);
    return SimTK::Vector(scene->system().getMobilityForces(s, SimTK::Stage::Dynamics));
  };
  const SimTK::Vector f_original = mobility_forces(original);
  const SimTK::Vector f_copy = mobility_forces(copy);
  // Exactly one generalized force differs: the elbow's, by K times the 0.3 rad of rest angle.
  int differing = 0;
  for (int i = 0; i < f_original.size(); ++i) differing += f_original[i] != f_copy[i];
  EXPECT_EQ(differing, 1);
  EXPECT_EQ(scene->HumanJointRest(scene->default_state(), elbow), rest);
}

// Tests that a scripted push is part of the State: added to a copy, it moves that copy's
// accelerations, not the original's; cleared there, the copy moves as the original again.
TEST(HumanBaseTest, ExternalForcesLiveInTheState) {
  const std::unique_ptr<SceneAssembly> scene = HumanScene();
  const SimTK::State& original = scene->default_state();
  SimTK::State copy = original;
  scene->AddHumanForce(&copy, scene->FindHumanSegment("hand_r"), Eigen::Vector3d::Zero(),
                       Eigen::Vector3d(0, 20, 0));
  auto udot = [&](const SimTK::State& s) {
    scene->system().realize(s, SimTK::Stage::Acceleration);
    return SimTK::Vector(s.getUDot());
  };
  const SimTK::Vector a_original = udot(original);
  EXPECT_GT((udot(copy) - a_original).norm(), 1.0);
  scene->ClearExternalForces(&copy);
  EXPECT_EQ((udot(copy) - a_original).norm(), 0.0);
  EXPECT_EQ((udot(scene->default_state()) - a_original).norm(), 0.0);
}

}  // namespace
}  // namespace clampsim::sim
