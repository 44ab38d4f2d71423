// The human's compliant base: the trunk on a Bushing mobilizer, its springs and dampers as
// mobility forces, moves as Simbody's own Force::LinearBushing on a free trunk (built here,
// independently, as the reference), holds a push with the springs' deflection, and comes back
// to rest with its energy decreasing.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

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

// A scene with only the human: mobilized body 1 is its base (the trunk).
std::unique_ptr<SceneAssembly> HumanScene(bool rigid = false) {
  auto scene = std::make_unique<SceneAssembly>(kGravity_W);
  scene->AddHuman(Person(rigid));
  scene->Build();
  return scene;
}

const SimTK::MobilizedBody& Base(const SceneAssembly& scene) {
  return scene.system().getMatterSubsystem().getMobilizedBody(SimTK::MobilizedBodyIndex(1));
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
// joint frames, but the base on a Free mobilizer held by Simbody's Force::LinearBushing between
// the base's rest frame on Ground and the trunk frame, with the base's gains.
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
      if (SimTK::MobilizedBody::Bushing::isInstanceOf(b)) {
        bodies.push_back(SimTK::MobilizedBody::Free(parent, X_PF, body, X_BM));
        bushing = SimTK::Force::LinearBushing(forces, parent, X_PF, bodies.back(), X_BM, K, C);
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
      if (SimTK::MobilizedBody::Bushing::isInstanceOf(b)) {
        bodies[i].setQToFitTransform(state, b.getMobilizerTransform(s));
        bodies[i].setUToFitVelocity(state, b.getMobilizerVelocity(s));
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

// Gravity's potential energy of the scene's bodies, as Force::Gravity counts it.
double GravityPotential(const SceneAssembly& scene, const SimTK::State& s) {
  const SimTK::SimbodyMatterSubsystem& matter = scene.system().getMatterSubsystem();
  scene.system().realize(s, SimTK::Stage::Position);
  double pe = 0;
  for (SimTK::MobilizedBodyIndex i(1); i < matter.getNumBodies(); ++i) {
    const SimTK::MobilizedBody& b = matter.getMobilizedBody(i);
    const SimTK::Vec3 p = b.findMassCenterLocationInGround(s);
    pe -= b.getBodyMass(s) * (kGravity_W.x() * p[0] + kGravity_W.y() * p[1] + kGravity_W.z() * p[2]);
  }
  return pe;
}

// The human's mechanical energy: kinetic plus its springs' (the weights the person carries
// cancel gravity on every body, so gravity's potential is left out).
double MechanicalEnergy(const SceneAssembly& scene, const SimTK::State& s) {
  scene.system().realize(s, SimTK::Stage::Dynamics);
  return scene.system().calcEnergy(s) - GravityPotential(scene, s);
}

// Tests that the new base has the old one's physics: at random base displacements (rotations
// up to 0.3 rad, offsets up to 4 cm) and velocities, with the joints moved and moving too, the
// bushing mobilizer's q and u are the coordinates Force::LinearBushing infers from the two
// frames, the base's mobility forces are LinearBushing's generalized forces, its springs'
// energy is LinearBushing's, and every body's spatial acceleration is the reference's to 1e-9
// relative.
TEST(HumanBaseTest, BushingMobilizerMatchesSimbodysLinearBushingOnAFreeBase) {
  const auto scene = HumanScene();
  const SimTK::MobilizedBody& base = Base(*scene);
  ASSERT_TRUE(SimTK::MobilizedBody::Bushing::isInstanceOf(base));
  ASSERT_EQ(base.getNumQ(scene->default_state()), 6);  // no quaternion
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
    base.setQFromVector(s, SimTK::Vector(q));
    base.setUFromVector(s, SimTK::Vector(u));
    // The base's springs' energy: the human's with its joints at their rest angles.
    SimTK::State at_rest = s;
    scene->system().realize(at_rest, SimTK::Stage::Dynamics);
    ref.MatchAndRealize(*scene, at_rest);
    const double e_ref = ref.bushing.getPotentialEnergy(ref.state);
    const double e = scene->system().calcPotentialEnergy(at_rest) - GravityPotential(*scene, at_rest);
    EXPECT_NEAR(e, e_ref, 1e-9 * e_ref) << "sample " << sample;
    for (SimTK::MobilizedBodyIndex i(2); i < matter.getNumBodies(); ++i) {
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
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(q[i], q_ref[i], 1e-12) << "q " << i;
      EXPECT_NEAR(u[i], qdot_ref[i], 1e-12 * (1 + std::abs(u[i]))) << "u " << i;
      EXPECT_NEAR(f[base.getFirstUIndex(s) + i], f_ref[i], 1e-9 * std::abs(f_ref[i]) + 1e-9) << "f " << i;
    }
    // The accelerations, relative to the largest of the reference's.
    double scale = 0;
    for (SimTK::MobilizedBodyIndex i(1); i < matter.getNumBodies(); ++i)
      scale = std::max(scale, Norm(ref.bodies[i].getBodyAcceleration(ref.state)));
    ASSERT_GT(scale, 1.0);  // the springs are stretched: not a state at rest
    for (SimTK::MobilizedBodyIndex i(1); i < matter.getNumBodies(); ++i) {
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
  ASSERT_EQ(scene->system().getMatterSubsystem().getNumBodies(), 2);
  const SimTK::MobilizedBody& base = Base(*scene);
  const HumanSpec person = Person();
  const double k = person.model.base_stiffness;
  const Eigen::Vector3d f_W(60, -80, 0);
  scene->AddHumanForce(scene->FindHumanSegment("trunk"), Eigen::Vector3d::Zero(), f_W);
  auto run = [&](SimTK::State s, double duration, std::vector<double>* energy) {
    s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);  // the push lives outside the State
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
  const SimTK::Vector q = base.getQAsVector(pushed);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(q[3 + i], p_F(i), 1e-3 * p_F.norm()) << "offset " << i;
    EXPECT_LT(std::abs(q[i]), 1e-4) << "angle " << i;
  }

  scene->ClearExternalForces();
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
  const SimTK::Vector q_end = base.getQAsVector(rest), u_end = base.getUAsVector(rest);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(std::abs(q_end[i]), 1e-6) << "q " << i;
    EXPECT_LT(std::abs(u_end[i]), 1e-5) << "u " << i;
  }
}

}  // namespace
}  // namespace clampsim::sim
