// The contact law against its closed forms and invariants, and ODE collision patches against
// analytic geometry: sphere and box on a plane, mesh against primitive.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/error.h"
#include "contact/collision_world.h"
#include "contact/contact_law.h"
#include "geometry/mesh.h"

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
              "wall: stiffness = -5.000000 is invalid: expected a positive finite stiffness in "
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
