// URDF to Simbody for trees other than the Panda: prismatic and continuous joints, branches,
// fixed joints merged into their parent, and the errors for what is not supported.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <Eigen/LU>

#include <gtest/gtest.h>

#include "common/error.h"
#include "robot/rigid_model.h"
#include "robot/robot_description.h"

namespace clampsim::robot {
namespace {

namespace fs = std::filesystem;

std::string WriteUrdf(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

const char kInertia[] = R"(<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>)";

// A vertical prismatic lift carrying a revolute arm and, on a second branch of the lift, a
// continuous wheel; the arm has a fixed tool with mass of its own.
std::string LiftUrdf() {
  std::string s = R"(<robot name="lift">
  <link name="base"/>
  <link name="carriage"><inertial><origin xyz="0 0 0"/><mass value="2"/>)";
  s += kInertia;
  s += R"(</inertial></link>
  <link name="arm"><inertial><origin xyz="0.25 0 0"/><mass value="1"/>)";
  s += kInertia;
  s += R"(</inertial></link>
  <link name="tool"><inertial><origin xyz="0 0 0"/><mass value="0.5"/>)";
  s += kInertia;
  s += R"(</inertial></link>
  <link name="wheel"><inertial><origin xyz="0 0 0"/><mass value="0.3"/>)";
  s += kInertia;
  s += R"(</inertial></link>
  <joint name="lift" type="prismatic"><parent link="base"/><child link="carriage"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="1" effort="100" velocity="1"/></joint>
  <joint name="shoulder" type="revolute"><parent link="carriage"/><child link="arm"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="1"/></joint>
  <joint name="tool_mount" type="fixed"><parent link="arm"/><child link="tool"/>
    <origin xyz="0.5 0 0"/></joint>
  <joint name="wheel_axle" type="continuous"><parent link="carriage"/><child link="wheel"/>
    <origin xyz="0 0.2 0"/><axis xyz="1 0 0"/></joint>
</robot>)";
  return s;
}

DriveParams NoDrive(int n) {
  DriveParams drive;
  drive.joints.assign(n, JointDriveParams{});
  return drive;
}

// Tests that movable joints come out in depth-first order and fixed links stay addressable.
TEST(RobotDescriptionTest, TreeOrderAndFixedFrames) {
  const RobotDescription lift = LoadUrdf(WriteUrdf("lift.urdf", LiftUrdf()));
  ASSERT_EQ(lift.num_dofs(), 3);
  EXPECT_EQ(lift.movable_joint(0).name, "lift");
  EXPECT_EQ(lift.movable_joint(1).name, "shoulder");
  EXPECT_EQ(lift.movable_joint(2).name, "wheel_axle");
  EXPECT_EQ(lift.movable_joint(0).type, JointType::kPrismatic);
  EXPECT_EQ(lift.movable_joint(2).type, JointType::kContinuous);
  const RigidModel model(lift, NoDrive(3));
  // Lift up 0.3 m, shoulder at 90 deg about y: the arm's x axis points down (-z).
  Eigen::VectorXd q(3);
  q << 0.3, M_PI / 2, 0.7;
  const Eigen::Vector3d p_tool = model.CalcLinkPose(lift.FindLink("tool"), q).translation();
  EXPECT_TRUE(p_tool.isApprox(Eigen::Vector3d(0, 0, 0.3 + 0.1 - 0.5), 1e-12)) << p_tool;
}

// Tests gravity on the tree against hand statics: the lift carries every mass, the shoulder
// the arm's and the tool's moments, the horizontal wheel axle nothing.
// The composite-rigid-body mass matrix on a branched tree with a prismatic and a fixed joint:
// each column against Simbody's own M e_k (multiplyByM), and zero between the two branches.
TEST(RobotDescriptionTest, MassMatrixOfABranchedTreeMatchesSimbodysOperator) {
  const RobotDescription lift = LoadUrdf(WriteUrdf("lift.urdf", LiftUrdf()));
  const RigidModel model(lift, NoDrive(3));
  std::srand(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = Eigen::VectorXd::Random(3);
    const Eigen::MatrixXd M = model.CalcMassMatrix(q);
    for (int k = 0; k < 3; ++k) {
      const Eigen::VectorXd column = model.MultiplyByMassMatrix(q, Eigen::VectorXd::Unit(3, k));
      EXPECT_LT((M.col(k) - column).norm(), 1e-12 * (1 + column.norm())) << trial << " " << k;
    }
    EXPECT_EQ(M(1, 2), 0.0);  // the arm (shoulder) and the wheel sit on separate branches
    EXPECT_EQ(M(2, 1), 0.0);
  }
}

// Tests C^T qdot against the kinetic energy's gradient dT/dq, T = 1/2 qdot^T M(q) qdot, by
// central differences coordinate by coordinate, on the branched tree with its prismatic lift.
TEST(RobotDescriptionTest, CoriolisTransposeTorquesAreTheKineticEnergyGradient) {
  const RobotDescription lift = LoadUrdf(WriteUrdf("lift.urdf", LiftUrdf()));
  const RigidModel model(lift, NoDrive(3));
  std::srand(12);
  double largest = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = Eigen::VectorXd::Random(3), qdot = 2 * Eigen::VectorXd::Random(3);
    const Eigen::VectorXd term = model.CalcCoriolisTransposeTorques(q, qdot);
    Eigen::VectorXd grad(3);
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      const Eigen::VectorXd dq = h * Eigen::VectorXd::Unit(3, i);
      grad(i) = 0.5 * (qdot.dot(model.CalcMassMatrix(q + dq) * qdot) -
                       qdot.dot(model.CalcMassMatrix(q - dq) * qdot)) / (2 * h);
    }
    EXPECT_LT((term - grad).norm(), 1e-7 * (1 + grad.norm())) << trial;
    largest = std::max(largest, grad.norm());
  }
  EXPECT_GT(largest, 0.1);  // the arm's angle changes T: the check is not vacuous
}

// Tests the point Jacobian against central differences of the link pose on the branched tree:
// the tool (beyond the fixed joint) moves with the lift and the shoulder, never the wheel.
TEST(RobotDescriptionTest, JacobianOfABranchedTreeMatchesPoseDifferences) {
  const RobotDescription lift = LoadUrdf(WriteUrdf("lift.urdf", LiftUrdf()));
  const RigidModel model(lift, NoDrive(3));
  const Eigen::Vector3d p_L(0.1, -0.05, 0.2);
  std::srand(13);
  for (const char* name : {"tool", "wheel", "arm"}) {
    const int link = lift.GetLinkIndex(name, "test");
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = Eigen::VectorXd::Random(3);
      const Eigen::MatrixXd J = model.CalcJacobian(link, p_L, q);
      const double h = 1e-6;
      for (int k = 0; k < 3; ++k) {
        const Eigen::VectorXd dq = h * Eigen::VectorXd::Unit(3, k);
        const Eigen::Isometry3d X_plus = model.CalcLinkPose(link, q + dq);
        const Eigen::Isometry3d X_minus = model.CalcLinkPose(link, q - dq);
        const Eigen::Vector3d v = (X_plus * p_L - X_minus * p_L) / (2 * h);
        const Eigen::AngleAxisd turn(X_plus.linear() * X_minus.linear().transpose());
        const Eigen::Vector3d w = turn.angle() * turn.axis() / (2 * h);
        EXPECT_LT((J.col(k).head<3>() - v).norm(), 1e-8) << name << " " << k;
        EXPECT_LT((J.col(k).tail<3>() - w).norm(), 1e-8) << name << " " << k;
      }
      EXPECT_EQ(J.col(std::string(name) == "wheel" ? 1 : 2).norm(), 0.0) << name;
    }
  }
}

TEST(RobotDescriptionTest, GravityMatchesStatics) {
  const RobotDescription lift = LoadUrdf(WriteUrdf("lift.urdf", LiftUrdf()));
  const RigidModel model(lift, NoDrive(3));
  const double g = 9.81;
  Eigen::VectorXd q(3);
  q << 0.2, 0.0, 0.4;  // arm horizontal along +x
  const Eigen::VectorXd tau = model.CalcGravityTorques(q);
  EXPECT_NEAR(tau(0), (2 + 1 + 0.5 + 0.3) * g, 1e-12);
  // Gravity at r = (x, 0, 0) exerts r x F = (0, m g x, 0) about the +y axis; g(q) is the
  // torque that holds it, -(m g x) summed over the arm's COM (0.25 m) and the tool (0.5 m).
  EXPECT_NEAR(tau(1), -(1 * g * 0.25 + 0.5 * g * 0.5), 1e-12);
  EXPECT_NEAR(tau(2), 0, 1e-12);
  // The wheel's mass sits on the carriage: the lift's mass matrix entry is the total mass.
  EXPECT_NEAR(model.CalcMassMatrix(q)(0, 0), 3.8, 1e-12);
}

// Tests that an unsupported joint type and an invalid inertia are named in the error.
TEST(RobotDescriptionTest, UnsupportedInputIsNamed) {
  const std::string floating = WriteUrdf("floating.urdf", R"(<robot name="f">
  <link name="a"/><link name="b"/>
  <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint>
</robot>)");
  try {
    LoadUrdf(floating);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "URDF '" + floating + "': joint 'free' has a type this simulator does not support "
              "(revolute, continuous, prismatic and fixed are)");
  }
  const std::string bad_inertia = WriteUrdf("inertia.urdf", R"(<robot name="i">
  <link name="a"/>
  <link name="b"><inertial><mass value="1"/>
    <inertia ixx="-0.1" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>
</robot>)");
  try {
    LoadUrdf(bad_inertia);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("link 'b' has an inertia tensor that is not physically "
                                         "valid"),
              std::string::npos)
        << e.what();
  }
  const std::string massless = WriteUrdf("massless.urdf", R"(<robot name="m">
  <link name="a"/><link name="b"/>
  <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>
</robot>)");
  try {
    RigidModel model(LoadUrdf(massless), NoDrive(1));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "URDF '" + massless + "': link 'b' (moved by joint 'j') has "
                                     "no mass; give it an <inertial> with positive mass");
  }
}

// Tests that the Panda's flange sits where Franka's frame check puts it.
TEST(RobotDescriptionTest, PandaFlangeFrameCheck) {
  const RobotDescription panda =
      LoadUrdf(std::string(CLAMPSIM_SOURCE_DIR) + "/robots/panda/panda.urdf");
  EXPECT_EQ(panda.num_dofs(), 7);
  EXPECT_EQ(panda.links.size(), 9u);
  const RigidModel model(panda, NoDrive(7));
  const Eigen::Vector3d p = model.CalcLinkPose(panda.FindLink("panda_link8"),
                                               Eigen::VectorXd::Zero(7)).translation();
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(0.088, 0, 0.926), 1e-12)) << p;
  for (const LinkDescription& link : panda.links) {
    if (link.name == "panda_link8") continue;  // the flange has no geometry
    EXPECT_EQ(link.mesh_paths.size(), 1u) << link.name;
  }
}

// Tests that each Panda link mesh comes with its primitives sidecar, read back as the shapes the
// mesh generator built it from (the table of engine/geometry/panda_meshes.cpp: a capsule, or a
// cylinder with the rounded one's edge radius), and that a mesh without a sidecar keeps none.
TEST(RobotDescriptionTest, PandaMeshesCarryTheirPrimitives) {
  const RobotDescription panda =
      LoadUrdf(std::string(CLAMPSIM_SOURCE_DIR) + "/robots/panda/panda.urdf");
  int capsules = 0, cylinders = 0;
  for (const LinkDescription& link : panda.links) {
    for (const CollisionShapeDescription& c : link.collisions) {
      ASSERT_EQ(c.kind, CollisionShapeDescription::Kind::kMesh);
      EXPECT_FALSE(c.primitives.empty()) << link.name;
      for (const CollisionPrimitive& p : c.primitives) {
        (p.kind == CollisionPrimitive::Kind::kCapsule ? capsules : cylinders)++;
        EXPECT_GT(p.radius, 0.02) << link.name;
        EXPECT_LT(p.radius, 0.1) << link.name;
      }
    }
  }
  EXPECT_EQ(capsules, 15);   // the table's capsules
  EXPECT_EQ(cylinders, 3);   // the base drum and link 7's body and flange disc
  // link7's flange disc ends at the flange face, 0.107 m along z.
  const auto& flange = panda.links[panda.FindLink("panda_link7")].collisions.at(0).primitives.at(1);
  EXPECT_EQ(flange.kind, CollisionPrimitive::Kind::kCylinder);
  EXPECT_TRUE(flange.p1_G.isApprox(Eigen::Vector3d(0, 0, 0.107), 1e-12)) << flange.p1_G;
  EXPECT_DOUBLE_EQ(flange.radius, 0.035);
  EXPECT_DOUBLE_EQ(flange.edge_radius, 0.003);
  EXPECT_DOUBLE_EQ(panda.links[panda.FindLink("panda_link7")].collisions.at(0).primitives.at(0).edge_radius, 0.01);

  const fs::path dir = fs::temp_directory_path() / "clampsim_plain_mesh";
  fs::create_directories(dir);
  fs::copy_file(std::string(CLAMPSIM_SOURCE_DIR) + "/robots/panda/meshes/panda_link7.stl",
                dir / "tool.stl", fs::copy_options::overwrite_existing);
  fs::remove(dir / "tool.primitives");
  const std::string urdf = (dir / "tool.urdf").string();
  std::ofstream(urdf) << R"(<robot name="t"><link name="a"><collision><geometry>
    <mesh filename="tool.stl"/></geometry></collision></link></robot>)";
  const RobotDescription plain = LoadUrdf(urdf);
  ASSERT_EQ(plain.links.at(0).collisions.size(), 1u);
  EXPECT_TRUE(plain.links[0].collisions[0].primitives.empty());
}

// Tests that a bad primitives sidecar is an error naming the file, the line and the value.
TEST(RobotDescriptionTest, BadPrimitivesAreNamed) {
  const fs::path path = fs::temp_directory_path() / "clampsim_bad.primitives";
  auto message = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      ReadCollisionPrimitives(path.string());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string where = "collision primitives file '" + path.string() + "', line 2: ";
  EXPECT_EQ(message("# ok\ncapsule 0 0 0 0 0 1 -0.1\n"), where + "radius = -0.1 must be > 0");
  EXPECT_EQ(message("# ok\ncone 0 0 0 0 0 1 0.1\n"), where + "unknown primitive 'cone' (capsule, cylinder)");
  EXPECT_EQ(message("#\ncapsule 0 0 0 0 nan 1 0.1\n"), where + "'nan' is not a finite number");
  EXPECT_EQ(message("#\ncylinder 0 0 0 0 0 0 0.1\n"), where + "a cylinder needs two distinct end points");
  EXPECT_EQ(message("#\ncapsule 0 0 0 0 0 1\n"),
            where + "'capsule' needs 7 numbers (x0 y0 z0 x1 y1 z1 radius), got 6");
  EXPECT_EQ(message("#\ncylinder 0 0 0 0 0 1 0.1 0.2\n"),
            where + "edge radius = 0.2 must lie in [0, min(radius, half the length)]");
  EXPECT_EQ(message("#\ncylinder 0 0 0 0 0 1 0.1 0.01 7\n"), where + "unexpected '7' after the edge radius");
  EXPECT_EQ(message("#\ncapsule 0 0 0 0 0 1 0.1 0.01\n"), where + "unexpected '0.01' after the radius");
  EXPECT_EQ(message("# nothing\n"),
            "collision primitives file '" + path.string() + "' names no primitive");
  EXPECT_EQ(CollisionPrimitivesPath("/a/b/link.stl"), "/a/b/link.primitives");
}

// Tests M-bar = M + (I + K_T)^-1 B (2.14), its O(n) diagonal, M v in O(n), and Lambda = (J Mbar^-1 J^T)^-1 (2.68) on the Panda.
TEST(RobotDescriptionTest, MbarAndLambdaFollowTheirDefinitions) {
  const RobotDescription panda =
      LoadUrdf(std::string(CLAMPSIM_SOURCE_DIR) + "/robots/panda/panda.urdf");
  DriveParams drive = NoDrive(7);
  for (int i = 0; i < 7; ++i) {
    drive.joints[i].B = 0.2 + 0.1 * i;
    drive.joints[i].K_T = 1.0 + i;
  }
  const RigidModel model(panda, drive);
  Eigen::VectorXd q(7);
  q << 0.3, -0.5, 0.4, -2.0, 0.2, 1.8, -0.6;
  const Eigen::MatrixXd M = model.CalcMassMatrix(q), Mbar = model.CalcMbar(q);
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 7; ++j) {
      const double armature = i == j ? (0.2 + 0.1 * i) / (2.0 + i) : 0.0;
      EXPECT_NEAR(Mbar(i, j), M(i, j) + armature, 1e-14);
    }
  }
  // The O(n) diagonal (composite-body inertias) against the full matrix's, at random q.
  std::srand(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q_r = 2.5 * Eigen::VectorXd::Random(7);
    const Eigen::VectorXd d = model.CalcMbarDiagonal(q_r), full = model.CalcMbar(q_r).diagonal();
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(d(i), full(i), 1e-12 * full.maxCoeff()) << trial;
    // M v in O(n) against the matrix times v.
    const Eigen::VectorXd v = Eigen::VectorXd::Random(7);
    const Eigen::VectorXd Mv = model.MultiplyByMassMatrix(q_r, v);
    const Eigen::VectorXd Mv_full = model.CalcMassMatrix(q_r) * v;
    EXPECT_LT((Mv - Mv_full).norm(), 1e-12 * Mv_full.norm()) << trial;
  }
  EXPECT_THROW(model.MultiplyByMassMatrix(q, Eigen::VectorXd::Zero(6)), Error);
  const int flange = panda.FindLink("panda_link8");
  const Eigen::MatrixXd J = model.CalcJacobian(flange, Eigen::Vector3d::Zero(), q);
  const Eigen::MatrixXd Lambda = model.CalcLambda(flange, Eigen::Vector3d::Zero(), q);
  const Eigen::MatrixXd product = Lambda * (J * Mbar.inverse() * J.transpose());
  EXPECT_TRUE(product.isApprox(Eigen::MatrixXd::Identity(6, 6), 1e-9)) << product;
}

}  // namespace
}  // namespace clampsim::robot
