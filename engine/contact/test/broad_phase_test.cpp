// The broad phase of CollisionWorld against ODE's spaces: the same patches, bit for bit, over
// random scenes in random motion (the oracle: margin 0 collides every pair at every call), and
// far geoms kept out of the narrow phase.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "contact/collision_world.h"

namespace clampsim::contact {
namespace {

struct Placed {
  Shape shape;
  int group = 0;
  int compound = -1;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
};

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaterniond q(n(*rng), n(*rng), n(*rng), n(*rng));
  return q.normalized().toRotationMatrix();
}

// A sphere, capsule or cylinder (the pairs the segment test culls).
Shape RandomRoundShape(std::mt19937* rng) {
  std::uniform_real_distribution<double> size(0.02, 0.12);
  switch (std::uniform_int_distribution<int>(0, 2)(*rng)) {
    case 0: return Shape::Sphere(size(*rng) / 2);
    case 1: return Shape::Capsule(size(*rng) / 2, size(*rng));
    default: return Shape::Cylinder(size(*rng) / 2, size(*rng));
  }
}

Shape RandomShape(std::mt19937* rng, bool allow_mesh) {
  std::uniform_real_distribution<double> size(0.02, 0.12);
  const int kinds = allow_mesh ? 5 : 4;
  switch (std::uniform_int_distribution<int>(0, kinds - 1)(*rng)) {
    case 0: return Shape::Box(size(*rng), size(*rng), size(*rng));
    case 1: return Shape::Sphere(size(*rng) / 2);
    case 2: return Shape::Capsule(size(*rng) / 2, size(*rng));
    case 3: return Shape::Cylinder(size(*rng) / 2, size(*rng));
    default:
      return Shape::Mesh(std::string(CLAMPSIM_SOURCE_DIR) + "/robots/panda/meshes/panda_link" +
                         std::to_string(std::uniform_int_distribution<int>(1, 7)(*rng)) + ".stl");
  }
}

bool SamePatches(const std::vector<ContactPatch>& a, const std::vector<ContactPatch>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].geom_a != b[i].geom_a || a[i].geom_b != b[i].geom_b || a[i].depth != b[i].depth ||
        a[i].p_WC != b[i].p_WC || a[i].n_W != b[i].n_W || a[i].area != b[i].area ||
        a[i].num_points != b[i].num_points)
      return false;
  }
  return true;
}

// Random scenes of boxes, spheres, capsules, cylinders, meshes, compounds and a floor plane in
// three groups, every geom on a random walk of mostly small steps with now and then a jump
// (which makes the broad phase find its candidates again): at every step the patches of the
// three group pairs must equal, exactly, those of the same world colliding through ODE's spaces.
TEST(BroadPhaseTest, SamePatchesAsOdeSpacesOverRandomMotion) {
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
  int mismatches = 0, steps_touching = 0, steps = 0;
  long long builds = 0, narrow_broad = 0, narrow_spaces = 0, poses_broad = 0, poses_spaces = 0;
  long long culls = 0;
  for (int scene = 0; scene < 12; ++scene) {
    std::vector<Placed> geoms;
    const double half = 0.3;  // the geoms move in a 0.6 m cube about the origin
    for (int i = 0; i < 14; ++i) {
      Placed p;
      p.group = i % 3;
      p.shape = RandomShape(&rng, p.group == 0 && i % 2 == 0);
      if (p.group == 0 && i >= 9) p.compound = 1;  // two of the robot group's geoms as one
      p.X_WG.linear() = RandomRotation(&rng);
      p.X_WG.translation() << half * u(rng), half * u(rng), half * u(rng);
      geoms.push_back(p);
    }
    CollisionWorld broad, spaces;
    spaces.SetBroadPhaseMargin(0);
    ASSERT_EQ(broad.broad_phase_margin(), kDefaultBroadPhaseMargin);
    std::vector<int> ids;
    for (auto* w : {&broad, &spaces}) {
      ids.clear();
      for (const Placed& p : geoms) ids.push_back(w->Add(p.shape, p.group, p.X_WG, p.compound));
      Eigen::Isometry3d X_floor = Eigen::Isometry3d::Identity();
      X_floor.translation().z() = -half;
      w->Add(Shape::Plane(), 1, X_floor);
      w->ExcludePair(ids[0], ids[1]);
    }
    std::vector<Eigen::Vector3d> velocity(geoms.size(), Eigen::Vector3d::Zero());
    for (int step = 0; step < 400; ++step, ++steps) {
      for (size_t i = 0; i < geoms.size(); ++i) {
        Placed& p = geoms[i];
        // Mostly up to 0.5 mm and 3 mrad a step (a robot link at 0.5 m/s and a 1 ms control
        // period); one geom step in a thousand jumps by up to 6 cm.
        const bool jump = unit(rng) < 0.001;
        const double dx = jump ? 0.06 : 0.0005;
        velocity[i] = 0.7 * velocity[i] + 0.3 * dx * Eigen::Vector3d(u(rng), u(rng), u(rng));
        Eigen::Vector3d x = p.X_WG.translation() + velocity[i];
        for (int k = 0; k < 3; ++k) x[k] = std::clamp(x[k], -half, half);
        p.X_WG.translation() = x;
        const double angle = (jump ? 0.5 : 0.003) * u(rng);
        p.X_WG.linear() =
            Eigen::AngleAxisd(angle, Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()) *
            p.X_WG.linear();
        broad.SetPose(ids[i], p.X_WG);
        spaces.SetPose(ids[i], p.X_WG);
      }
      bool touching = false;
      for (const auto& [a, b] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{2, 1}}) {
        const auto with_broad = broad.Collide(a, b), with_spaces = spaces.Collide(a, b);
        if (!SamePatches(with_broad, with_spaces)) ++mismatches;
        touching = touching || !with_spaces.empty();
      }
      steps_touching += touching;
    }
    builds += broad.stats().broad_phase_builds;
    narrow_broad += broad.stats().narrow_phase_pairs;
    culls += broad.stats().shape_box_culls;
    EXPECT_EQ(spaces.stats().shape_box_culls, 0);
    narrow_spaces += spaces.stats().narrow_phase_pairs;
    poses_broad += broad.stats().poses_handed;
    poses_spaces += spaces.stats().poses_handed;
    EXPECT_EQ(spaces.stats().broad_phase_builds, 0);
  }
  std::printf("%d steps, %d touching; %lld broad-phase builds; narrow-phase pairs %lld and %lld "
              "culled by the shape boxes (ODE's spaces %lld); poses handed to ODE %lld (%lld)\n",
              steps, steps_touching, builds, narrow_broad, culls, narrow_spaces, poses_broad,
              poses_spaces);
  EXPECT_EQ(mismatches, 0);
  // Not vacuous: most steps touch somewhere, the candidates are reused over many steps, and
  // the walk still makes them be found again now and then.
  EXPECT_GT(steps_touching, steps / 2) << steps_touching << " of " << steps;
  EXPECT_LT(builds, steps / 2) << builds << " builds in " << steps << " steps";
  EXPECT_GT(builds, 12);
  // The narrow phase sees the pairs ODE's spaces pass to it (both test ODE's boxes at the
  // current poses) but for those the shape boxes separate; the geoms of no candidate pair are
  // never posed in ODE.
  EXPECT_GT(narrow_broad, 0);
  EXPECT_GT(culls, 0);
  EXPECT_EQ(narrow_broad + culls, narrow_spaces);
  EXPECT_LT(poses_broad, poses_spaces);
}

// The shape boxes' and axis segments' cull is safe where it matters, near touch: pairs of
// random shapes (boxes, spheres, capsules, cylinders, meshes; a third of the pairs both round,
// a third of those with (almost) parallel axes, where the segments' closest points are
// ill-conditioned) at random orientations, placed so that the pair's surfaces are within a few
// millimetres of touching or just inside each other. A world with the cull and one through
// ODE's spaces (no cull) must give the same patches in every case: a culled pair never has an
// ODE point.
TEST(BroadPhaseTest, ShapeBoxCullNeverDropsATouchingPair) {
  std::mt19937 rng(151226);
  std::uniform_real_distribution<double> u(-1, 1);
  int mismatches = 0, touching = 0, cases = 0;
  long long culls = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const bool round = trial % 3 == 0;
    const Shape a = round ? RandomRoundShape(&rng) : RandomShape(&rng, true);
    const Shape b = round ? RandomRoundShape(&rng) : RandomShape(&rng, true);
    CollisionWorld culled, spaces;
    spaces.SetBroadPhaseMargin(0);
    Eigen::Isometry3d X_a = Eigen::Isometry3d::Identity(), X_b = Eigen::Isometry3d::Identity();
    X_a.linear() = RandomRotation(&rng);
    X_b.linear() = RandomRotation(&rng);
    if (trial % 9 == 0) {  // parallel, or within 1e-7 to 1e-2 rad of it
      const double angle = trial % 18 == 0 ? 0.0 : std::pow(10.0, -7 + 5 * (u(rng) + 1) / 2);
      X_b.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()) *
                     X_a.linear();
    }
    const int ia = culled.Add(a, 0, X_a), ib = culled.Add(b, 1, X_b);
    spaces.Add(a, 0, X_a);
    spaces.Add(b, 1, X_b);
    // Bring b toward a along a random direction until it first touches (bisection on the
    // reference's contact), then probe offsets about that distance.
    const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    auto place = [&](double d) {
      X_b.translation() = d * dir;
      culled.SetPose(ib, X_b);
      spaces.SetPose(ib, X_b);
    };
    double lo = 0, hi = 0.5;
    place(hi);
    if (!spaces.Collide(0, 1).empty()) continue;
    for (int k = 0; k < 24; ++k) {  // to 30 nm
      const double mid = (lo + hi) / 2;
      place(mid);
      (spaces.Collide(0, 1).empty() ? hi : lo) = mid;
    }
    for (const double offset : {-2e-3, -1e-4, -1e-6, 0.0, 1e-6, 1e-4, 1e-3, 5e-3}) {
      place(hi + offset);
      const auto with_cull = culled.Collide(0, 1), reference = spaces.Collide(0, 1);
      if (!SamePatches(with_cull, reference)) ++mismatches;
      touching += !reference.empty();
      ++cases;
    }
    (void)ia;
    culls += culled.stats().shape_box_culls;
  }
  std::printf("%d cases, %d touching, %lld culled by the shape boxes\n", cases, touching, culls);
  EXPECT_EQ(mismatches, 0);
  // Not vacuous: a third of the probes touch, and some of the rest, within millimetres of
  // touching, are culled.
  EXPECT_GT(touching, cases / 4);
  EXPECT_GT(culls, cases / 50);
}

// Two geoms far apart never reach the narrow phase, and one moved within half the margin keeps
// the candidates; moved beyond it, they are found again, and a pair brought into touch is
// found at once.
TEST(BroadPhaseTest, FarPairsSkipTheNarrowPhase) {
  CollisionWorld world;
  world.SetBroadPhaseMargin(0.02);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const int sphere = world.Add(Shape::Sphere(0.05), 0, X);
  X.translation().x() = 1.0;
  world.Add(Shape::Box(0.1, 0.1, 0.1), 1, X);
  EXPECT_TRUE(world.Collide(0, 1).empty());
  EXPECT_EQ(world.stats().narrow_phase_pairs, 0);
  EXPECT_EQ(world.stats().broad_phase_builds, 1);
  X.translation().x() = 0.009;  // within half the margin (0.01 m)
  world.SetPose(sphere, X);
  EXPECT_TRUE(world.Collide(0, 1).empty());
  EXPECT_EQ(world.stats().broad_phase_builds, 1);
  // Rotating the sphere moves no point of it, but the bound counts radius times ||R - R_ref||.
  X.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world.SetPose(sphere, X);
  EXPECT_TRUE(world.Collide(0, 1).empty());
  EXPECT_EQ(world.stats().broad_phase_builds, 2);
  X.translation().x() = 0.92;  // 2 cm into the box
  world.SetPose(sphere, X);
  const auto patches = world.Collide(0, 1);
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_NEAR(patches[0].depth, 0.02, 1e-9);
  EXPECT_EQ(world.stats().narrow_phase_pairs, 1);
  EXPECT_THROW(world.SetBroadPhaseMargin(-1), Error);
  EXPECT_THROW(world.SetBroadPhaseMargin(std::nan("")), Error);
}

}  // namespace
}  // namespace clampsim::contact
