// The contact law against its closed forms and invariants, and ODE collision patches against
// analytic geometry: sphere and box on a plane, mesh against primitive.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/error.h"
#include "contact/collision_world.h"
#include "contact/contact_law.h"
#include "geometry/mesh.h"
#include "robot/robot_description.h"

namespace clampsim::contact {
namespace {

namespace fs = std::filesystem;

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << x, y, z;
  return X;
}

// Tests the normal force against k d^n (1 + c ddot), including never pulling.
TEST(ContactLawTest, NormalForceMatchesClosedForm) {
  Material linear;
  linear.stiffness = 75e3;  // ISO/TS 15066 hands and fingers: 75 N/mm
  EXPECT_DOUBLE_EQ(CalcNormalForce(linear, 2e-3, 0), 150.0);
  EXPECT_EQ(CalcNormalForce(linear, -1e-3, 0), 0.0);
  Material hertz;
  hertz.stiffness = 1e6;
  hertz.exponent = 1.5;
  hertz.dissipation = 0.5;
  const double d = 4e-3, rate = 0.2;
  EXPECT_NEAR(CalcNormalForce(hertz, d, rate), 1e6 * std::pow(d, 1.5) * (1 + 0.5 * rate), 1e-9);
  // Fast separation would make the damping term pull: the law clamps at zero.
  EXPECT_EQ(CalcNormalForce(hertz, d, -10.0), 0.0);
}

// Tests that two linear springs in series combine exactly, and Hertz-like ones too.
TEST(ContactLawTest, SeriesCombinationIsExact) {
  Material a, b;
  a.stiffness = 1e4;
  b.stiffness = 3e4;
  const Material ab = Combine(a, b);
  EXPECT_NEAR(ab.stiffness, 7500, 1e-9);
  // Same force through both springs: total compression is the sum of the two.
  a.exponent = b.exponent = 1.5;
  const Material h = Combine(a, b);
  const double F = 20;
  const double d_total = std::pow(F / a.stiffness, 1 / 1.5) + std::pow(F / b.stiffness, 1 / 1.5);
  EXPECT_NEAR(CalcNormalForce(h, d_total, 0), F, 1e-9);
}

// Tests elastic stiction against its closed form: a spring-damper on the stretch below the
// Coulomb limit, exactly mu f_n along the same direction above it, nothing without a normal
// force; and the gains against the normal law's own derivative.
TEST(ContactLawTest, StictionMatchesClosedForm) {
  const Eigen::Vector3d s_t(1e-5, -2e-5, 0), v_t(0.01, 0, 0);
  const double mu = 0.5, f_n = 100, k_t = 1e6, c_t = 50;
  const Eigen::Vector3d below = CalcStictionForce(mu, f_n, s_t, v_t, k_t, c_t);
  EXPECT_TRUE(below.isApprox(-(k_t * s_t + c_t * v_t), 1e-15));
  const Eigen::Vector3d far = 100 * s_t;  // |k_t s_t| = 2236 N > mu f_n = 50 N
  const Eigen::Vector3d above = CalcStictionForce(mu, f_n, far, v_t, k_t, c_t);
  EXPECT_NEAR(above.norm(), mu * f_n, 1e-12);
  const Eigen::Vector3d trial = -(k_t * far + c_t * v_t);
  EXPECT_NEAR(above.dot(trial.normalized()), mu * f_n, 1e-12);
  EXPECT_EQ(CalcStictionForce(mu, 0, far, v_t, k_t, c_t), Eigen::Vector3d::Zero());
  EXPECT_EQ(CalcStictionForce(0, f_n, far, v_t, k_t, c_t), Eigen::Vector3d::Zero());

  Material hertz;
  hertz.stiffness = 1e6;
  hertz.exponent = 1.5;
  hertz.dissipation = 0.5;
  const double d = 4e-3, h = 1e-9;
  double k, c;
  CalcStictionGains(hertz, d, 10, 0, &k, &c);
  const double dF_dd = (CalcNormalForce(hertz, d + h, 0) - CalcNormalForce(hertz, d - h, 0)) / (2 * h);
  EXPECT_NEAR(k / (10 * dF_dd), 1.0, 1e-6);
  // c_t is sqrt(ratio) times the Hunt-Crossley coefficient (the normal force's rate term per
  // unit depth rate): the tangential damping ratio is the normal one.
  const double c_n = CalcNormalForce(hertz, d, 1.0) - CalcNormalForce(hertz, d, 0);
  EXPECT_NEAR(c, std::sqrt(10.0) * c_n, 1e-9);
  EXPECT_NEAR(c / std::sqrt(k), c_n / std::sqrt(dF_dd), 1e-9 * c_n / std::sqrt(dF_dd));
  CalcStictionGains(hertz, 0, 10, 0, &k, &c);
  EXPECT_EQ(k, 0);
  EXPECT_EQ(c, 0);
}

// Tests that a light contact slips no sooner than after the minimum stretch: below the depth
// where mu d / (n ratio) equals it, the gains fall together so that the Coulomb limit of the
// elastic normal force is reached at exactly that stretch; above it they are ratio times the
// normal law's, and the two meet at the crossover.
TEST(ContactLawTest, StictionStretchBeforeSlipHasAFloor) {
  for (const double n : {1.0, 1.5}) {
    Material m;
    m.stiffness = n == 1.0 ? 1.3e5 : 1e7;
    m.exponent = n;
    m.dissipation = 0.5;
    m.friction = 0.5;
    const double ratio = 10, s_min = 1e-5;
    const double d_cross = n * ratio * s_min / m.friction;  // mu d / (n ratio) = s_min
    double k, c, k0, c0;
    for (const double d : {1e-6, 1.5e-5, 0.5 * d_cross}) {  // light touches
      CalcStictionGains(m, d, ratio, s_min, &k, &c);
      const double f_n = CalcNormalForce(m, d, 0), limit = m.friction * f_n;
      EXPECT_NEAR(limit / k, s_min, 1e-12 * s_min) << "n = " << n << ", d = " << d;
      // Just short of s_min the contact sticks (the spring's force below the limit), past it
      // it slips (capped at the limit).
      const Eigen::Vector3d v0 = Eigen::Vector3d::Zero();
      const Eigen::Vector3d f_in =
          CalcStictionForce(m.friction, f_n, {0.99 * s_min, 0, 0}, v0, k, c);
      const Eigen::Vector3d f_out =
          CalcStictionForce(m.friction, f_n, {1.01 * s_min, 0, 0}, v0, k, c);
      EXPECT_NEAR(f_in.norm(), 0.99 * limit, 1e-9 * limit);
      EXPECT_NEAR(f_out.norm(), limit, 1e-12 * limit);
      // Both gains take the same lower ratio, so the damping ratio stays the normal law's:
      // c_t / sqrt(k_t) = c_n / sqrt(k_n).
      const double c_n = CalcNormalForce(m, d, 1.0) - f_n, k_n = n * f_n / d;
      EXPECT_NEAR(c / std::sqrt(k), c_n / std::sqrt(k_n), 1e-9 * c_n / std::sqrt(k_n));
      CalcStictionGains(m, d, ratio, 0, &k0, &c0);
      EXPECT_LT(k, k0);
      EXPECT_LT(c, c0);
    }
    for (const double d : {d_cross, 2 * d_cross, 1e-3}) {  // heavy enough: the ratio's gains
      CalcStictionGains(m, d, ratio, s_min, &k, &c);
      CalcStictionGains(m, d, ratio, 0, &k0, &c0);
      EXPECT_NEAR(k, k0, 1e-12 * k0) << "n = " << n << ", d = " << d;
      EXPECT_NEAR(c, c0, 1e-12 * c0);
      EXPECT_LE(m.friction * CalcNormalForce(m, d, 0) / k,
                m.friction * d / (n * ratio) * (1 + 1e-12));
    }
  }
}

// Tests that with dissipation >= 0 a dropped mass never rebounds higher than it fell
// (integrated with a fine RK4 step): the law cannot create energy.
TEST(ContactLawTest, BouncingNeverGainsEnergy) {
  for (const double c : {0.0, 0.3, 3.0}) {
    Material m;
    m.stiffness = 2e4;
    m.dissipation = c;
    const double mass = 0.5, g = 9.81, h = 1e-6;
    double x = 0.1, v = 0;  // height of the lowest point above the surface
    auto accel = [&](double xx, double vv) { return -g + CalcNormalForce(m, -xx, -vv) / mass; };
    double peak_after = 0;
    bool touched = false;
    for (int k = 0; k < 600000; ++k) {
      const double k1x = v, k1v = accel(x, v);
      const double k2x = v + h / 2 * k1v, k2v = accel(x + h / 2 * k1x, k2x);
      const double k3x = v + h / 2 * k2v, k3v = accel(x + h / 2 * k2x, k3x);
      const double k4x = v + h * k3v, k4v = accel(x + h * k3x, k4x);
      x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      touched = touched || x < 0;
      if (touched && x > 0) peak_after = std::max(peak_after, x);
    }
    EXPECT_TRUE(touched);
    EXPECT_LE(peak_after, 0.1 * (1 + 1e-9)) << "c = " << c;
    if (c == 0) {
      EXPECT_NEAR(peak_after, 0.1, 1e-4);  // elastic: it comes back up
    }
    if (c > 1) {
      EXPECT_LT(peak_after, 0.09);  // dissipative: it loses height
    }
  }
}

// Tests that bad materials are named with the field and value.
TEST(ContactLawTest, BadMaterialIsNamed) {
  Material m;
  m.stiffness = -5;
  try {
    m.Validate("wall");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "wall: stiffness = -5 is invalid: expected a positive finite stiffness in "
              "N/m^exponent");
  }
}

// Tests that a sphere pressed into a plane at fixed depths gives the geometric depth, the
// plane's normal and the law's force to 1e-6 relative.
TEST(CollisionWorldTest, SpherePlaneDepthAndForce) {
  CollisionWorld world;
  const int plane = world.Add(Shape::Plane(), 1, Eigen::Isometry3d::Identity());
  const int sphere = world.Add(Shape::Sphere(0.05), 0, At(0, 0, 1));
  Material m;
  m.stiffness = 1e5;
  for (const double depth : {1e-4, 1e-3, 5e-3, 2e-2}) {
    world.SetPose(sphere, At(0.3, -0.2, 0.05 - depth));
    const std::vector<ContactPatch> patches = world.Collide(0, 1);
    ASSERT_EQ(patches.size(), 1u);
    const ContactPatch& p = patches[0];
    EXPECT_EQ(p.geom_a, sphere);
    EXPECT_EQ(p.geom_b, plane);
    EXPECT_NEAR(p.depth, depth, 1e-12);
    EXPECT_TRUE(p.n_W.isApprox(Eigen::Vector3d::UnitZ(), 1e-12)) << p.n_W;  // b (plane) into a
    const double f = CalcNormalForce(m, p.depth, 0);
    EXPECT_NEAR(f / (1e5 * depth), 1.0, 1e-6);
  }
  world.SetPose(sphere, At(0, 0, 0.06));
  EXPECT_TRUE(world.Collide(0, 1).empty());
}

// Tests that a box resting flat in a plane gives one patch of depth, normal and footprint area
// whatever the number of ODE points.
TEST(CollisionWorldTest, BoxOnPlaneIsOnePatch) {
  CollisionWorld world;
  world.Add(Shape::Plane(), 1, Eigen::Isometry3d::Identity());
  world.Add(Shape::Box(0.2, 0.1, 0.05), 0, At(0, 0, 0.025 - 2e-3));
  const std::vector<ContactPatch> patches = world.Collide(0, 1);
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_GE(patches[0].num_points, 4);
  EXPECT_NEAR(patches[0].depth, 2e-3, 1e-12);
  EXPECT_NEAR(patches[0].area, 0.2 * 0.1, 1e-9);
}

// Tests that the same sphere as a triangle mesh and as a primitive, pressed to the same depth,
// give forces within 5%, and that refining the mesh changes the force by less than that.
TEST(CollisionWorldTest, MeshSphereMatchesPrimitive) {
  const double r = 0.05, depth = 4e-3;
  auto mesh_force = [&](int segments) {
    const fs::path path = fs::temp_directory_path() / ("clampsim_sphere_" + std::to_string(segments) + ".stl");
    geometry::WriteStl(geometry::MakeCapsule(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), r,
                                             segments, segments / 4),
                       path.string(), "sphere");
    CollisionWorld world;
    world.Add(Shape::Plane(), 1, Eigen::Isometry3d::Identity());
    // A generic orientation, so that no mesh vertex sits exactly at the lowest point.
    Eigen::Isometry3d X = At(0, 0, r - depth);
    X.linear() = (Eigen::AngleAxisd(0.37, Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(0.21, Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    world.Add(Shape::Mesh(path.string()), 0, X);
    const std::vector<ContactPatch> patches = world.Collide(0, 1);
    EXPECT_EQ(patches.size(), 1u);
    Material m;
    return patches.empty() ? 0.0 : CalcNormalForce(m, patches[0].depth, 0);
  };
  Material m;
  const double primitive = CalcNormalForce(m, depth, 0);
  const double coarse = mesh_force(48), fine = mesh_force(96);
  std::printf("mesh/primitive force: 48 segments %.4f, 96 segments %.4f\n", coarse / primitive,
              fine / primitive);
  EXPECT_NEAR(coarse / primitive, 1.0, 0.05);
  EXPECT_NEAR(fine / primitive, 1.0, 0.05);
  EXPECT_NEAR(fine / coarse, 1.0, 0.05);
}

// Tests that excluded pairs are skipped and that results are ordered deterministically.
TEST(CollisionWorldTest, ExcludedPairsAreSkipped) {
  CollisionWorld world;
  const int plane = world.Add(Shape::Plane(), 1, Eigen::Isometry3d::Identity());
  const int s1 = world.Add(Shape::Sphere(0.05), 0, At(0, 0, 0.04));
  const int s2 = world.Add(Shape::Capsule(0.02, 0.1), 0, At(0.5, 0, 0.01));
  ASSERT_EQ(world.Collide(0, 1).size(), 2u);
  EXPECT_EQ(world.Collide(0, 1)[0].geom_a, s1);
  world.ExcludePair(s1, plane);
  const std::vector<ContactPatch> patches = world.Collide(0, 1);
  ASSERT_EQ(patches.size(), 1u);
  EXPECT_EQ(patches[0].geom_a, s2);
}

Eigen::Isometry3d AtRotated(double x, double y, double z, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d X = At(x, y, z);
  X.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  return X;
}

// Tests that a capsule on a box's top face, flat and tilted, gives the geometric depth of its
// lowest point, the face normal and the law's force k d, through ODE's analytic collider.
TEST(PrimitiveCollisionTest, CapsuleOnBoxMatchesClosedForm) {
  const double r = 0.03, length = 0.2, k = 2e5;
  Material m;
  m.stiffness = k;
  for (const double tilt : {0.0, 0.3}) {
    for (const double depth : {1e-4, 2e-3, 1e-2}) {
      CollisionWorld world;
      world.Add(Shape::Box(1, 1, 0.2), 1, At(0, 0, -0.1));  // top face at z = 0
      // Tilted about y, the lower end's cap carries the lowest point, length/2 sin(tilt) lower.
      const double z = r + length / 2 * std::sin(tilt) - depth;
      world.Add(Shape::Capsule(r, length), 0,
                AtRotated(0.1, 0.05, z, std::acos(-1.0) / 2 - tilt, Eigen::Vector3d::UnitY()));
      const std::vector<ContactPatch> patches = world.Collide(0, 1);
      ASSERT_EQ(patches.size(), 1u) << "tilt " << tilt << " depth " << depth;
      EXPECT_NEAR(patches[0].depth, depth, 1e-12);
      EXPECT_TRUE(patches[0].n_W.isApprox(Eigen::Vector3d::UnitZ(), 1e-9)) << patches[0].n_W;
      EXPECT_NEAR(CalcNormalForce(m, patches[0].depth, 0), k * depth, 1e-9 * k * depth);
    }
  }
}

// Tests that a sphere over a box's edge has the depth r - |c - e| of its centre's distance to
// the edge, along the direction from the edge to the centre.
TEST(PrimitiveCollisionTest, SphereOnBoxEdgeMatchesClosedForm) {
  const double r = 0.05;
  CollisionWorld world;
  world.Add(Shape::Box(0.4, 0.4, 0.4), 1, At(0, 0, -0.2));  // edge along y at x = 0.2, z = 0
  const int sphere = world.Add(Shape::Sphere(r), 0, Eigen::Isometry3d::Identity());
  for (const double angle : {0.2, 0.7, 1.2}) {  // from the top face towards the side face
    const double distance = r - 4e-3;
    const Eigen::Vector3d dir(std::sin(angle), 0, std::cos(angle));
    world.SetPose(sphere, At(0.2 + distance * dir.x(), 0.03, distance * dir.z()));
    const std::vector<ContactPatch> patches = world.Collide(0, 1);
    ASSERT_EQ(patches.size(), 1u);
    EXPECT_NEAR(patches[0].depth, r - distance, 1e-12) << angle;
    EXPECT_TRUE(patches[0].n_W.isApprox(dir, 1e-9)) << patches[0].n_W << " vs " << dir;
  }
}

// Tests that two capsules of one compound touching a plane where they meet give one patch at
// the common depth (the force of one body, as a mesh of both gave), and two patches apart.
TEST(PrimitiveCollisionTest, CompoundIsOnePatch) {
  const double r = 0.04, length = 0.2, depth = 3e-3;
  for (const int compound : {-1, 7}) {
    CollisionWorld world;
    world.Add(Shape::Plane(), 1, Eigen::Isometry3d::Identity());
    // A V standing on its tip: both lower caps centred at (0, 0, r - depth).
    for (const double angle : {0.5, -0.5}) {
      const Eigen::Vector3d axis(std::sin(angle), 0, std::cos(angle));
      const Eigen::Vector3d centre = Eigen::Vector3d(0, 0, r - depth) + axis * length / 2;
      Eigen::Isometry3d X = AtRotated(centre.x(), centre.y(), centre.z(), angle,
                                      Eigen::Vector3d::UnitY());
      world.Add(Shape::Capsule(r, length), 0, X, compound);
    }
    const std::vector<ContactPatch> patches = world.Collide(0, 1);
    ASSERT_EQ(patches.size(), compound < 0 ? 2u : 1u);
    for (const ContactPatch& p : patches) EXPECT_NEAR(p.depth, depth, 1e-12);
  }
}

// Tests the pairs ODE has no analytic collider for here (cylinder-cylinder, capsule-cylinder):
// side by side, parallel, their depth is r1 + r2 - distance to within the 48-sided mesh's chord
// error, and the normal points between the axes.
TEST(PrimitiveCollisionTest, CylinderPairsCollideThroughTheirMesh) {
  const double r1 = 0.05, r2 = 0.04, depth = 3e-3;
  const double chord = r1 * (1 - std::cos(std::acos(-1.0) / 48)) + r2 * (1 - std::cos(std::acos(-1.0) / 48));
  for (const Shape& first : {Shape::Cylinder(r1, 0.2), Shape::Capsule(r1, 0.2)}) {
    CollisionWorld world;
    world.Add(Shape::Cylinder(r2, 0.3), 1, At(0, 0, 0));
    world.Add(first, 0, At(r1 + r2 - depth, 0, 0.01));
    const std::vector<ContactPatch> patches = world.Collide(0, 1);
    ASSERT_EQ(patches.size(), 1u);
    EXPECT_NEAR(patches[0].depth, depth, chord + 1e-9);
    EXPECT_GT(patches[0].n_W.x(), 0.99) << patches[0].n_W;
  }
}

// Tests how the Panda's link 7 collides as its primitives (robots/panda/meshes/panda_link7.primitives,
// one compound) against its 24-sided mesh, pressed into a box: face on, the flange face is
// flat in both and the depths agree; side on, the mesh's facets lie inside the true cylinder by
// at most its sag r (1 - cos(pi / 24)), so the mesh reports up to that much less depth (and
// k times that less force) than the primitive, which is the shape the mesh was made from.
TEST(PrimitiveCollisionTest, PandaLinkPrimitivesAgainstItsMesh) {
  const std::string mesh = std::string(CLAMPSIM_SOURCE_DIR) + "/robots/panda/meshes/panda_link7.stl";
  const std::vector<robot::CollisionPrimitive> primitives =
      robot::ReadCollisionPrimitives(robot::CollisionPrimitivesPath(mesh));
  const double depth = 2e-3, pi = std::acos(-1.0);
  const double sag = 0.05 * (1 - std::cos(pi / 24));
  // Face on: link z pointing down, the flange face (z = 0.107) 2 mm into the top face at z = 0.
  // Side on: link z along world y, turned about it by a generic angle; the body (r = 0.05)
  // 2 mm deep.
  Eigen::Isometry3d face = AtRotated(0, 0, 0.107 - depth, pi, Eigen::Vector3d::UnitX());
  Eigen::Isometry3d side = AtRotated(0, 0, 0.05 - depth, -pi / 2, Eigen::Vector3d::UnitX());
  side.linear() = side.linear() * Eigen::AngleAxisd(0.13, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const bool side_on : {false, true}) {
    const Eigen::Isometry3d X_WL = side_on ? side : face;
    CollisionWorld as_mesh, as_primitives;
    as_mesh.Add(Shape::Box(1, 1, 0.2), 1, At(0, 0, -0.1));
    as_primitives.Add(Shape::Box(1, 1, 0.2), 1, At(0, 0, -0.1));
    as_mesh.Add(Shape::Mesh(mesh), 0, X_WL);
    for (const robot::CollisionPrimitive& p : primitives) {
      Eigen::Isometry3d X_LP = At(0, 0, 0);
      X_LP.translation() = (p.p0_G + p.p1_G) / 2;
      const Eigen::Vector3d axis = (p.p1_G - p.p0_G).normalized();
      X_LP.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
      const double length = (p.p1_G - p.p0_G).norm();
      as_primitives.Add(p.kind == robot::CollisionPrimitive::Kind::kCylinder
                            ? Shape::Cylinder(p.radius, length)
                            : Shape::Capsule(p.radius, length),
                        0, X_WL * X_LP, 0);
    }
    const std::vector<ContactPatch> m = as_mesh.Collide(0, 1), q = as_primitives.Collide(0, 1);
    ASSERT_EQ(m.size(), 1u);
    ASSERT_EQ(q.size(), 1u);
    EXPECT_NEAR(q[0].depth, depth, 1e-9) << (side_on ? "side" : "face");
    if (side_on) {
      EXPECT_GE(m[0].depth, depth - sag - 1e-6);
      EXPECT_LE(m[0].depth, depth + 1e-6);
    } else {
      EXPECT_NEAR(m[0].depth, depth, 1e-6);
    }
    EXPECT_TRUE(q[0].n_W.isApprox(Eigen::Vector3d::UnitZ(), 1e-6)) << q[0].n_W;
    std::printf("link 7 %s on: depth primitives %.4f mm, mesh %.4f mm (force ratio mesh/primitive %.3f)\n",
                side_on ? "side" : "face", 1e3 * q[0].depth, 1e3 * m[0].depth, m[0].depth / q[0].depth);
  }
}

// Tests that missing and empty meshes and bad sizes are errors naming them.
TEST(CollisionWorldTest, BadShapesAreNamed) {
  CollisionWorld world;
  try {
    world.Add(Shape::Mesh("/no/such/mesh.stl"), 0, Eigen::Isometry3d::Identity());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/mesh.stl"), std::string::npos) << e.what();
  }
  // A mesh file with vertices but no faces.
  const fs::path empty = fs::temp_directory_path() / "clampsim_no_faces.obj";
  std::ofstream(empty) << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  try {
    world.Add(Shape::Mesh(empty.string()), 0, Eigen::Isometry3d::Identity());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(empty.string()), std::string::npos) << e.what();
    std::printf("no-face mesh: %s\n", e.what());
  }
  EXPECT_THROW(world.Add(Shape::Sphere(-1), 0, Eigen::Isometry3d::Identity()), Error);
  EXPECT_THROW(world.Add(Shape::Box(0.1, 0, 0.1), 0, Eigen::Isometry3d::Identity()), Error);
}

// Tests that the meshes shipped with the environments are closed and outward, so contact
// depths against them are meaningful.
TEST(CollisionWorldTest, ShippedEnvironmentMeshesAreClosed) {
  const geometry::TriangleMesh wedge =
      geometry::LoadMesh(std::string(CLAMPSIM_SOURCE_DIR) + "/environments/meshes/wedge.obj");
  const geometry::MeshCheck check = geometry::CheckMesh(wedge);
  EXPECT_TRUE(check.outward()) << geometry::Describe(check);
  EXPECT_NEAR(check.volume, 0.5 * 0.2 * 0.1 * 0.12, 1e-9);
}

}  // namespace
}  // namespace clampsim::contact

namespace clampsim::contact {
namespace {

// Shows: an open sheet made a shell (Shape::Mesh with shell_thickness) touches as the closed
// box of that thickness does: a sphere 2 mm into a 0.2 m square sheet thickened to 1 cm gets
// the box primitive's depth and normal. The open sheet itself is no solid (the error that the
// scene files give for it: engine/lua/scene_files.cpp).
TEST(ThinShellTest, ThickenedSheetTouchesAsTheBoxOfItsThickness) {
  const std::filesystem::path sheet =
      std::filesystem::temp_directory_path() / ("clampsim_sheet_" + std::to_string(::getpid()) + ".obj");
  std::ofstream(sheet) << "v -0.1 -0.1 0\nv 0.1 -0.1 0\nv 0.1 0.1 0\nv -0.1 0.1 0\nf 1 2 3\nf 1 3 4\n";
  const double depth = 2e-3, r = 0.05;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.translation() = Eigen::Vector3d(0.01, -0.02, r - depth);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation().z() = -0.005;
  CollisionWorld shell, box;
  shell.Add(Shape::Mesh(sheet.string(), 0.01), 1, Eigen::Isometry3d::Identity());
  box.Add(Shape::Box(0.2, 0.2, 0.01), 1, X_WB);
  shell.Add(Shape::Sphere(r), 0, X_WS);
  box.Add(Shape::Sphere(r), 0, X_WS);
  const std::vector<ContactPatch> s = shell.Collide(0, 1), b = box.Collide(0, 1);
  ASSERT_EQ(s.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(b[0].depth, depth, 1e-9);
  EXPECT_NEAR(s[0].depth, b[0].depth, 1e-6);
  EXPECT_TRUE(s[0].n_W.isApprox(b[0].n_W, 1e-6)) << s[0].n_W.transpose();
  std::filesystem::remove(sheet);
}

}  // namespace
}  // namespace clampsim::contact
