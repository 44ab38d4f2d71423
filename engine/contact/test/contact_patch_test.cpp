// The contact patch model (contact_patch.h) against Hertz's closed forms (Johnson, Contact
// Mechanics, 1985): a sphere into a half-space, crossed cylinders, a cylinder's side, a flat
// punch, a sphere as a triangle mesh; and the rays of CollisionWorld that measure the overlap.
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "common/error.h"
#include "contact/collision_world.h"
#include "contact/contact_patch.h"
#include "geometry/mesh.h"

namespace clampsim::contact {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d At(const Eigen::Vector3d& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

// A shape of group 0 pressed `depth` into the top face (z = 0) of a large tissue box of
// group 1; returns its patch pressure for a normal force F.
struct Press {
  CollisionWorld world;
  int a = -1, b = -1;
  ContactPatch patch;
  // `modulus`: the tissue's E* (EstimatePatch), 0 for the patch at the overlap's depth.
  PatchPressure Run(const Shape& shape, const Eigen::Isometry3d& X_WA, double F, double modulus = 0) {
    a = world.Add(shape, 0, X_WA);
    b = world.Add(Shape::Box(1, 1, 0.2), 1, At({0, 0, -0.1}));
    const auto patches = world.Collide(0, 1);
    EXPECT_EQ(patches.size(), 1u);
    if (patches.empty()) return {};
    patch = patches[0];
    return EstimatePatch(
        [&](const Eigen::Vector3d& p) { return world.Overlap(a, b, patch.n_W, p); }, patch.p_WC,
        patch.n_W, patch.depth, F, world.PairReach(a, b), 0.01, 0, modulus);
  }
};

TEST(ContactPatchTest, RaysMeasureTheOverlapOfAPair) {
  CollisionWorld world;
  const int a = world.Add(Shape::Sphere(0.05), 0, At({0, 0, 0.05 - 0.002}));
  const int b = world.Add(Shape::Box(1, 1, 0.2), 1, At({0, 0, -0.1}));
  EXPECT_NEAR(world.CastRay(a, {0, 0, -1}, {0, 0, 1}, 2), 1 - 0.002, 1e-12);
  EXPECT_TRUE(std::isnan(world.CastRay(a, {1, 0, -1}, {0, 0, 1}, 2)));  // misses
  EXPECT_TRUE(std::isnan(world.CastRay(a, {0, 0, -1}, {0, 0, 1}, 0.5)));  // too short
  const Eigen::Vector3d n(0, 0, 1);
  EXPECT_NEAR(world.Overlap(a, b, n, {0, 0, 0}), 0.002, 1e-12);
  // 1 cm off the axis: the sphere's bottom is r - sqrt(r^2 - x^2) higher.
  EXPECT_NEAR(world.Overlap(a, b, n, {0.01, 0, 0}),
              0.002 - (0.05 - std::sqrt(0.05 * 0.05 - 0.01 * 0.01)), 1e-12);
  EXPECT_LT(world.Overlap(a, b, n, {0.03, 0, 0}), 0);
  EXPECT_NEAR(world.PairReach(a, b), 0.1, 1e-12);
}

// Tests the analytic ray casts against a brute-force march (steps of 0.1 mm to the first point
// inside the shape, then bisection) over random rays at random poses: a box, a rounded box, a
// sphere, a capsule and a cylinder, rays aimed near them (hits, misses and grazes).
TEST(ContactPatchTest, RaysAgreeWithABruteForceMarch) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  struct Case {
    Shape shape;
    std::function<bool(const Eigen::Vector3d&)> inside;  // in the shape's frame
  };
  auto capsule_inside = [](double r, double half) {
    return [=](const Eigen::Vector3d& p) {
      const double z = std::clamp(p.z(), -half, half);
      return (p - Eigen::Vector3d(0, 0, z)).norm() <= r;
    };
  };
  const std::vector<Case> cases = {
      {Shape::Box(0.1, 0.06, 0.04), [](const Eigen::Vector3d& p) {
         return std::abs(p.x()) <= 0.05 && std::abs(p.y()) <= 0.03 && std::abs(p.z()) <= 0.02;
       }},
      {Shape::Box(0.1, 0.06, 0.04, 0.015), [](const Eigen::Vector3d& p) {
         const Eigen::Vector3d q = p.cwiseAbs() - Eigen::Vector3d(0.035, 0.015, 0.005);
         return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) <= 0.015;
       }},
      {Shape::Sphere(0.04), [](const Eigen::Vector3d& p) { return p.norm() <= 0.04; }},
      {Shape::Capsule(0.03, 0.08), capsule_inside(0.03, 0.04)},
      {Shape::Cylinder(0.03, 0.08), [](const Eigen::Vector3d& p) {
         return std::hypot(p.x(), p.y()) <= 0.03 && std::abs(p.z()) <= 0.04;
       }},
      // Rims rounded by 1 cm: the rays see them (collision_world.h, Shape::edge_radius).
      {Shape::Cylinder(0.03, 0.08, 0.01), [](const Eigen::Vector3d& p) {
         const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - 0.02, std::abs(p.z()) - 0.03);
         return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) <= 0.01;
       }},
  };
  for (const Case& c : cases) {
    CollisionWorld world;
    const Eigen::Matrix3d R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Eigen::Isometry3d X_WG = At({u(rng), u(rng), u(rng)}, R);
    const int g = world.Add(c.shape, 0, X_WG);
    int hits = 0;
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d target = X_WG * Eigen::Vector3d(0.06 * u(rng), 0.06 * u(rng), 0.06 * u(rng));
      const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const Eigen::Vector3d origin = target - 0.3 * dir;
      auto in = [&](double t) { return c.inside(X_WG.inverse() * (origin + t * dir)); };
      double expected = std::nan("");
      for (double t = 0; t <= 0.6; t += 1e-4) {
        if (!in(t)) continue;
        double lo = t - 1e-4, hi = t;
        for (int k = 0; k < 40; ++k) (in(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
        expected = hi;
        break;
      }
      const double t = world.CastRay(g, origin, dir, 0.6);
      if (std::isnan(expected)) {
        // A miss, or a graze thinner than the march's step.
        if (!std::isnan(t)) {
          EXPECT_LT(std::abs(t - 0.3), 0.3) << "shape " << int(c.shape.type);
        }
        continue;
      }
      ++hits;
      ASSERT_FALSE(std::isnan(t)) << "ray " << i << " of shape " << int(c.shape.type) << " missed";
      EXPECT_NEAR(t, expected, 1e-9) << "ray " << i << " of shape " << int(c.shape.type);
    }
    EXPECT_GT(hits, 50);
  }
}

TEST(ContactPatchTest, SphereIntoAHalfSpaceIsHertz) {
  // Hertz holds for a depth small against the radius (a paraboloid's): 0.2% and 3% of it.
  for (const double R : {0.01, 0.05, 0.2}) {
    for (const double depth : {0.002 * R, 0.03 * R}) {
      Press press;
      const double F = 40e3 * depth;  // the forearm's k_eff
      const PatchPressure p = press.Run(Shape::Sphere(R), At({0.01, -0.02, R - depth}), F);
      const double a = std::sqrt(R * depth);  // eq. 4.23
      SCOPED_TRACE("R " + std::to_string(R) + " depth " + std::to_string(depth));
      EXPECT_NEAR(p.area, kPi * a * a, 0.02 * kPi * a * a);
      EXPECT_NEAR(p.peak_pressure, 1.5 * F / (kPi * a * a), 0.02 * 1.5 * F / (kPi * a * a));
      EXPECT_NEAR(p.mean_pressure, F / p.area, 1e-9 * p.mean_pressure);
      EXPECT_GT(p.rays, 0);
    }
  }
}

TEST(ContactPatchTest, WithATissueModulusThePatchCarriesTheForce) {
  // The overlap is the contact law's whole deflection (2 mm); with the tissue's modulus E*, a
  // sphere's patch is Hertz's for the force: a = (3 F R / (4 E*))^(1/3) (eq. 4.22), and p0 =
  // 1.5 F / (pi a^2), at forces from a light touch to a hard press.
  const double R = 0.05, depth = 2e-3, E_star = 3.5e6;
  for (const double F : {0.5, 5.0, 50.0, 300.0}) {
    Press press;
    const PatchPressure p = press.Run(Shape::Sphere(R), At({0, 0, R - depth}), F, E_star);
    // 0.5 N needs 0.3 mm of Hertz depth, 300 N 4.4 mm: more than the overlap, where the
    // shapes' gap says where they would touch.
    const double a = std::cbrt(3 * F * R / (4 * E_star));
    SCOPED_TRACE("F " + std::to_string(F));
    // 2%, and 3% at 300 N, whose Hertz depth is 9% of the radius: a sphere there departs
    // from Hertz's paraboloid.
    const double tolerance = F < 100 ? 0.02 : 0.03;
    EXPECT_NEAR(p.area, kPi * a * a, tolerance * kPi * a * a);
    EXPECT_NEAR(p.peak_pressure, 1.5 * F / (kPi * a * a), tolerance * 1.5 * F / (kPi * a * a));
  }
  // A cylinder's side: Hertz's line width b = sqrt(4 F R / (pi L E*)), p0 = 2 F / (pi b L).
  const double Rc = 0.04, L = 0.15, F = 100;
  Press press;
  const Eigen::Matrix3d along_x = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const PatchPressure line =
      press.Run(Shape::Cylinder(Rc, L), At({0, 0, Rc - depth}, along_x), F, E_star);
  const double b = std::sqrt(4 * F * Rc / (kPi * L * E_star));
  EXPECT_NEAR(line.area / L, 2 * b, 0.02 * 2 * b);
  EXPECT_NEAR(line.peak_pressure, 2 * F / (kPi * b * L), 0.02 * 2 * F / (kPi * b * L));
  // A flat punch: its face at any force.
  Press flat;
  const PatchPressure punch =
      flat.Run(Shape::Box(0.04, 0.03, 0.02), At({0, 0, 0.01 - 1e-3}), 50, E_star);
  EXPECT_NEAR(punch.area, 12e-4, 0.02 * 12e-4);
}

TEST(ContactPatchTest, CrossedCylindersGiveHertzsEllipse) {
  // A capsule (a robot link, R1 6 cm) lying across a capsule (a forearm, R2 4 cm) at 90 and at
  // 30 degrees: relative radii R', R'' whose product is R1 R2 / sin^2(angle) (Johnson 4.2).
  for (const double angle_deg : {90.0, 30.0}) {
    const double angle = angle_deg * kPi / 180, R1 = 0.06, R2 = 0.04, depth = 1e-3;
    CollisionWorld world;
    const Eigen::Matrix3d along_x = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Matrix3d turned = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix() * along_x;
    const int a = world.Add(Shape::Capsule(R1, 0.4), 0, At({0, 0, R1 - depth}, turned));
    const int b = world.Add(Shape::Capsule(R2, 0.4), 1, At({0, 0, -R2}, along_x));
    const auto patches = world.Collide(0, 1);
    ASSERT_EQ(patches.size(), 1u);
    const ContactPatch& c = patches[0];
    const PatchPressure p = EstimatePatch(
        [&](const Eigen::Vector3d& x) { return world.Overlap(a, b, c.n_W, x); }, c.p_WC, c.n_W,
        c.depth, 10, world.PairReach(a, b), 0.01);
    // The relative curvature tensor: 1/R1 across the link, 1/R2 across the forearm.
    const Eigen::Vector2d d1(std::cos(angle + kPi / 2), std::sin(angle + kPi / 2));
    const Eigen::Vector2d d2(0, 1);
    const Eigen::Matrix2d K = d1 * d1.transpose() / R1 + d2 * d2.transpose() / R2;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(K);
    const double expected = kPi * depth / std::sqrt(eig.eigenvalues()(0) * eig.eigenvalues()(1));
    SCOPED_TRACE("angle " + std::to_string(angle_deg));
    EXPECT_NEAR(p.area, expected, 0.02 * expected);
    EXPECT_NEAR(p.peak_pressure, 1.5 * 10 / p.area, 0.02 * 1.5 * 10 / p.area);
  }
}

TEST(ContactPatchTest, CylinderSideIsHertzsLineContact) {
  // A cylinder of radius R and length L lying on the tissue: half-width b = sqrt(R delta), and
  // Hertz's b = sqrt(4 F R / (pi L E*)) with the modulus E* = 4 k / (pi L) at which Hertz's line
  // law is the pair's f = k delta (contact_patch.h); peak p0 = 2 F / (pi b L) (eq. 4.43).
  const double R = 0.04, L = 0.15, depth = 1.5e-3, k = 40e3, F = k * depth;
  Press press;
  const Eigen::Matrix3d along_x = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const PatchPressure p = press.Run(Shape::Cylinder(R, L), At({0, 0, R - depth}, along_x), F);
  const double E_star = 4 * k / (kPi * L);
  const double b = std::sqrt(4 * F * R / (kPi * L * E_star));
  EXPECT_NEAR(b, std::sqrt(R * depth), 1e-12);
  EXPECT_NEAR(p.area / L, 2 * b, 0.02 * 2 * b);
  EXPECT_NEAR(p.peak_pressure, 2 * F / (kPi * b * L), 0.02 * 2 * F / (kPi * b * L));
}

TEST(ContactPatchTest, FlatPunchIsForceOverArea) {
  // A box face of 4 x 3 cm flat on the tissue, and turned by 30 degrees about the normal.
  for (const double turn : {0.0, kPi / 6}) {
    Press press;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const PatchPressure p = press.Run(Shape::Box(0.04, 0.03, 0.02), At({0, 0, 0.01 - 1e-3}, R), 50);
    EXPECT_NEAR(p.area, 12e-4, 0.02 * 12e-4);
    EXPECT_NEAR(p.peak_pressure, 50 / 12e-4, 0.02 * 50 / 12e-4);
    EXPECT_NEAR(p.mean_pressure, 50 / p.area, 1e-9 * p.mean_pressure);
  }
}

TEST(ContactPatchTest, MeshSphereMatchesThePrimitive) {
  // A capsule mesh standing on its end: its lower cap is a sphere of radius R, faceted.
  const double R = 0.05, depth = 2e-3;
  const std::string path = ::testing::TempDir() + "patch_capsule.stl";
  geometry::WriteStl(geometry::MakeCapsule({0, 0, 0}, {0, 0, 0.1}, R, 64, 24), path, "capsule");
  Press press;
  const PatchPressure p = press.Run(Shape::Mesh(path), At({0, 0, R - depth}), 20);
  const double a2 = R * depth;
  EXPECT_NEAR(p.area, kPi * a2, 0.04 * kPi * a2);
  EXPECT_NEAR(p.peak_pressure, 1.5 * 20 / (kPi * a2), 0.05 * 1.5 * 20 / (kPi * a2));
  std::remove(path.c_str());
}

TEST(ContactPatchTest, EveryTouchingPairHasAnArea) {
  // An overlap the rays never see (here: none at all) still gets a positive area, flagged.
  const PatchPressure p = EstimatePatch([](const Eigen::Vector3d&) { return -1.0; },
                                        Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1e-4,
                                        5, 0.1, 0.015);
  EXPECT_NEAR(p.area, kPi * 0.015 * 1e-4, 1e-12);
  EXPECT_LT(p.rays, 0);
  EXPECT_NEAR(p.peak_pressure, 1.5 * p.mean_pressure, 1e-9 * p.peak_pressure);
  // A NaN overlap (a ray that misses) counts as no overlap there, never as a patch.
  const PatchPressure q = EstimatePatch(
      [](const Eigen::Vector3d& x) { return x.norm() < 0.01 ? 1e-3 - 5 * x.squaredNorm() : std::nan(""); },
      Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1e-3, 5, 0.1, 0.01);
  EXPECT_GT(q.area, 0);
  EXPECT_LE(q.area, kPi * 1e-4 * 1.001);
  EXPECT_FALSE(q.floored);
  // A lower bound on the area (a mesh's smooth surface) lifts a smaller patch to it.
  const OverlapAt small = [](const Eigen::Vector3d& x) { return 1e-6 - 5 * x.squaredNorm(); };
  const PatchPressure r = EstimatePatch(small, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                        1e-6, 2, 0.1, 0.01, 1e-6);
  EXPECT_TRUE(r.floored);
  EXPECT_DOUBLE_EQ(r.area, 1e-6);
  EXPECT_DOUBLE_EQ(r.peak_pressure, 1.5 * 2 / 1e-6);
  const PatchPressure s = EstimatePatch(small, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                        1e-6, 2, 0.1, 0.01, 1e-9);
  EXPECT_FALSE(s.floored);  // measured larger than the bound
}

TEST(ContactPatchTest, RoundedTissueBoxEdgeIsACylinder) {
  // A flat plate pressed onto the rounded edge of a tissue box (edge radius r, the box's
  // x-edge at its top): the rays see a cylinder of radius r along the edge, so the patch is
  // Hertz's line contact, half-width sqrt(r delta). The rounded edge lies r (sqrt 2 - 1)
  // below the sharp box's corner.
  CollisionWorld world;
  const double r = 0.01, L = 0.1, depth = 1e-3;
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // The box's edge along x at the origin, the box below it, its diagonal vertical.
  const Eigen::Vector3d corner_G(0, 0.02, 0.02);
  const int b = world.Add(Shape::Box(L, 0.04, 0.04, r), 1, At(-(tilt * corner_G), tilt));
  EXPECT_DOUBLE_EQ(world.curvature_radius(b), r);
  const double drop = r * (std::sqrt(2.0) - 1);  // the rounded edge's top below the corner
  const int a = world.Add(Shape::Box(0.3, 0.3, 0.02), 0, At({0, 0, 0.01 - drop - depth}));
  const Eigen::Vector3d n(0, 0, 1);
  EXPECT_NEAR(world.Overlap(a, b, n, {0, 0, 0}), depth, 1e-9);
  // The straight edge is L - 2 r long; its rounded corners, spheres of radius r, add a
  // Hertz disc's two halves at its ends.
  auto expected = [&](double d) { return 2 * std::sqrt(r * d) * (L - 2 * r) + kPi * r * d; };
  const OverlapAt overlap = [&](const Eigen::Vector3d& x) { return world.Overlap(a, b, n, x); };
  PatchPressure p = EstimatePatch(overlap, {0, 0, 0}, n, depth, 20, world.PairReach(a, b), r);
  EXPECT_NEAR(p.area, expected(depth), 0.02 * expected(depth));
  // A pair deeper than the rays see (ODE's sharp edge reaches further), here by 0.3 mm, and
  // its point off the edge by 5 mm: the rounded edge's patch at the pair's depth.
  p = EstimatePatch(overlap, {0, 0.005, 0}, n, depth + 3e-4, 20, world.PairReach(a, b), r);
  EXPECT_NEAR(p.area, expected(depth + 3e-4), 0.02 * expected(depth + 3e-4));
  EXPECT_NEAR(p.overlap, depth + 3e-4, 1e-9);
  // ODE collides the rounded box too: the plate at the rays' depth, one patch of that depth.
  const auto patches = world.Collide(0, 1);
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_NEAR(patches[0].depth, depth, 1e-6);
  EXPECT_NEAR(patches[0].n_W.z(), 1, 1e-6);
  EXPECT_THROW(world.Add(Shape::Box(0.3, 0.3, 0.02, 0.011), 0, At({1, 1, 1})), Error);  // > 1 cm
  EXPECT_THROW(world.Add(Shape::Box(0.3, 0.3, 0.02, -1), 0, At({1, 1, 1})), Error);
  EXPECT_THROW(world.Add(Shape::Box(0.3, 0.3, 0.02, std::nan("")), 0, At({1, 1, 1})), Error);
}

}  // namespace
}  // namespace clampsim::contact
namespace clampsim::contact {
namespace {

// The tissue of a hand area: k = 2 k_eff = 1.5e5 N/m (bodyparts/database.lua's hands region,
// 75 kN/m), E* = k / (2 a) for the 1 cm^2 probe (contact_model.cpp TissueModulus).
constexpr double kTissueK = 1.5e5;
const double kTissueE = kTissueK / (2 * std::sqrt(1e-4 / kPi));

// Tests that a touch too light for the rays to measure at Hertz's depth (more than
// kHertzDepthReach overlaps) still gets Hertz's patch for its force: a sphere under the linear
// law's force k o, from 0.015 N to 150 N, has a = (3 F R / 4 E*)^(1/3) and p0 = 3 F / (2 pi
// a^2) (eqs. 4.22-4.23) within 2%, so its pressure falls with the force (p0 ~ F^(1/3)) instead
// of staying at the reach's. (Up to 15 N: at 150 N a = 0.39 R, where the sphere is no longer
// Hertz's paraboloid.)
TEST(ContactPatchTest, LightTouchesFollowHertzDownToNoForce) {
  const double R = 0.012;
  for (const double o : {1e-7, 1e-6, 1e-5, 1e-4}) {
    Press press;
    const double F = kTissueK * o;
    const PatchPressure p = press.Run(Shape::Sphere(R), At({0, 0, R - o}), F, kTissueE);
    const double a = std::cbrt(3 * F * R / (4 * kTissueE));
    SCOPED_TRACE("overlap " + std::to_string(o));
    EXPECT_NEAR(p.area, kPi * a * a, 0.02 * kPi * a * a);
    EXPECT_NEAR(p.peak_pressure, 1.5 * F / (kPi * a * a), 0.02 * 1.5 * F / (kPi * a * a));
  }
}

// Tests that a capsule's side lying on tissue is a line contact however ODE places its point
// on the line (at the middle, or at an end of the cylinder, where ODE's capsule-box collider
// may put it): b = sqrt(4 F R / (pi L E*)) (eq. 4.43) over the length the patch's star
// measures at half the overlap (the cylinder and sqrt(R o) of each cap), plus the caps' two
// half discs of radius b, within 2%, the same from both points.
TEST(ContactPatchTest, CapsuleSideIsALineContactFromAnyPointOnIt) {
  const double R = 0.012, L = 0.05;
  const Eigen::Matrix3d along_x = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (const double o : {1e-6, 1e-4, 1e-3}) {
    CollisionWorld world;
    const int a = world.Add(Shape::Capsule(R, L), 0, At({0, 0, R - o}, along_x));
    const int b = world.Add(Shape::Box(1, 1, 0.2), 1, At({0, 0, -0.1}));
    const double F = kTissueK * o;
    const Eigen::Vector3d n(0, 0, 1);
    const OverlapAt overlap = [&](const Eigen::Vector3d& x) { return world.Overlap(a, b, n, x); };
    const double L_star = L + 2 * std::sqrt(R * o);
    const double half_width = std::sqrt(4 * F * R / (kPi * L_star * kTissueE));
    const double expected = 2 * half_width * L + kPi * half_width * half_width;
    for (const double x : {0.0, L / 2, -L / 2}) {
      SCOPED_TRACE("overlap " + std::to_string(o) + ", point at x " + std::to_string(x));
      const PatchPressure p = EstimatePatch(overlap, {x, 0, 0}, n, o, F, world.PairReach(a, b), R, 0, kTissueE);
      EXPECT_NEAR(p.area, expected, 0.02 * expected);
    }
  }
}

// Tests a link's rounded rim (a cylinder with edge_radius, as link 7's drum, 1 cm) pressed
// into tissue at 45 degrees: ODE collides the flat cylinder, whose rim stands out by
// (sqrt 2 - 1) e here, so the pair is that much deeper than the rays see; the patch is the
// round rim's, Hertz's point contact for the force (Johnson 1985, 4.2) with radii e across the
// rim and (rho + e cos phi) / cos phi along it, within 3%; the flat cylinder's sharp rim gives
// several times that pressure.
TEST(ContactPatchTest, RoundedRimIsHertzsPointContact) {
  const double r = 0.05, h = 0.055, e = 0.01, th = kPi / 4, rho = r - e;
  const double R2 = (rho + e * std::sin(th)) / std::sin(th);  // cos phi = sin th at the bottom
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (const double F : {5.0, 50.0}) {
    const double a = std::cbrt(3 * F * std::sqrt(e * R2) / (4 * kTissueE));
    const double depth = 1e-3;  // the round rim's, from its lowest point
    const double low = (h - e) * std::cos(th) + rho * std::sin(th) + e;
    Press rounded, sharp;
    const PatchPressure p = rounded.Run(Shape::Cylinder(r, 2 * h, e), At({0, 0, low - depth}, tilt), F, kTissueE);
    const PatchPressure q = sharp.Run(Shape::Cylinder(r, 2 * h), At({0, 0, low - depth}, tilt), F, kTissueE);
    SCOPED_TRACE("F " + std::to_string(F));
    EXPECT_NEAR(rounded.patch.depth, depth + (std::sqrt(2.0) - 1) * e, 1e-6);  // ODE's flat rim
    EXPECT_NEAR(p.area, kPi * a * a, 0.03 * kPi * a * a);
    EXPECT_NEAR(p.peak_pressure, 1.5 * F / (kPi * a * a), 0.03 * 1.5 * F / (kPi * a * a));
    EXPECT_GT(q.peak_pressure, 2 * p.peak_pressure);
  }
  CollisionWorld world;
  EXPECT_DOUBLE_EQ(world.curvature_radius(world.Add(Shape::Cylinder(r, 2 * h, e), 0, At({0, 0, 0}))), e);
  EXPECT_THROW(world.Add(Shape::Cylinder(r, 2 * h, 0.06), 0, At({0, 0, 0})), Error);  // > r
  EXPECT_THROW(world.Add(Shape::Cylinder(r, 0.01, 0.006), 0, At({0, 0, 0})), Error);  // > L / 2
  EXPECT_THROW(world.Add(Shape::Cylinder(r, 2 * h, -1), 0, At({0, 0, 0})), Error);
  EXPECT_THROW(world.Add(Shape::Cylinder(r, 2 * h, std::nan("")), 0, At({0, 0, 0})), Error);
}

}  // namespace
}  // namespace clampsim::contact
