#pragma once
// A robot as read from URDF, in our own types: what the Simbody builder and the tests need,
// with every file reference resolved and checked. Frames: L is a link frame, P the parent link's
// frame, J a joint frame (equal to the child link frame L at q = 0).
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "robot/drive_params.h"

namespace clampsim::robot {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

// A primitive standing in for a collision mesh in contact (see CollisionShapeDescription): a
// capsule around the segment p0-p1 (reaching `radius` past both ends; p0 = p1 is a sphere), or
// a cylinder with flat faces at p0 and p1, their rims rounded by `edge_radius` (0: sharp).
// Points in the mesh's own frame G, metres.
struct CollisionPrimitive {
  enum class Kind { kCapsule, kCylinder };
  Kind kind = Kind::kCapsule;
  Eigen::Vector3d p0_G = Eigen::Vector3d::Zero(), p1_G = Eigen::Vector3d::Zero();
  double radius = 0;
  double edge_radius = 0;  // cylinders only
};

// One collision shape of a link, from URDF <collision>: a mesh or a primitive.
struct CollisionShapeDescription {
  enum class Kind { kMesh, kBox, kSphere, kCylinder };
  Kind kind = Kind::kMesh;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: sides; sphere: (r); cylinder: (r, length)
  std::string mesh_path;                            // kMesh: absolute path
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // shape pose in the link frame
  // kMesh only: the primitives the mesh was built from, when a sidecar file `<mesh stem>.primitives`
  // lies next to the mesh (ReadCollisionPrimitives). Contact then collides these analytically
  // instead of the triangles; rendering, OBB trees and surface points keep the mesh. Empty: the
  // mesh itself collides (a real, scanned or CAD mesh).
  std::vector<CollisionPrimitive> primitives;
};

struct LinkDescription {
  std::string name;
  double mass = 0;                      // kg
  Eigen::Vector3d p_LoLcm_L = Eigen::Vector3d::Zero();  // centre of mass in L, m
  Eigen::Matrix3d I_Lcm_L = Eigen::Matrix3d::Zero();    // inertia about the COM, in L, kg m^2
  std::vector<std::string> mesh_paths;  // absolute paths of the link's visual/collision meshes
  std::vector<Eigen::Isometry3d> X_LM;  // pose of each mesh in L
  std::vector<CollisionShapeDescription> collisions;  // what the link collides with
};

struct JointDescription {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;                 // index into RobotDescription::links
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       // unit axis in J
  double q_min = -1e30, q_max = 1e30;   // rad or m; +-1e30 when unlimited
  double qdot_max = 0;                  // rad/s or m/s (0 = not given)
  double tau_max = 0;                   // Nm or N (0 = not given)
  double friction = 0;                  // URDF <dynamics friction>: Coulomb level, Nm
  double damping = 0;                   // URDF <dynamics damping>: viscous, Nm s/rad
};

struct RobotDescription {
  std::string name;
  std::string urdf_path;
  std::vector<LinkDescription> links;     // links[0] is the root
  std::vector<JointDescription> joints;   // in depth-first order from the root
  std::vector<int> movable_joints;        // indices into joints, in the robot's q order

  int num_dofs() const { return static_cast<int>(movable_joints.size()); }
  int FindLink(const std::string& name) const;    // -1 if absent
  // Throws clampsim::Error naming the link and the known ones.
  int GetLinkIndex(const std::string& name, const std::string& context) const;
  const JointDescription& movable_joint(int i) const { return joints[movable_joints[i]]; }
  // The joint whose child is `link`, and that joint's parent link; -1 for the root.
  int parent_joint(int link) const;
  int parent_link(int link) const;
};

// Reads a primitives sidecar: one primitive per line, `capsule x0 y0 z0 x1 y1 z1 r` or
// `cylinder x0 y0 z0 x1 y1 z1 r` (metres, the mesh's frame), `#` starts a comment. Throws
// clampsim::Error naming the file, the line and the value for anything else.
std::vector<CollisionPrimitive> ReadCollisionPrimitives(const std::string& path);
// The sidecar path of a mesh: its path with the extension replaced by ".primitives".
std::string CollisionPrimitivesPath(const std::string& mesh_path);

// Reads a URDF file through urdfdom. Throws clampsim::Error naming the file (and, when urdfdom
// says it, the reason) for a missing or malformed file, a missing mesh, or a joint type or
// inertial this simulator does not support.
RobotDescription LoadUrdf(const std::string& path);

// Throws Error naming the joint, its value and its URDF limits when q (one value per movable
// joint) is not finite or lies outside a joint's [q_min, q_max]: a target beyond a stop holds
// the arm on the stop, which no experiment means. `what` names the target ("robot:controller
// q_d").
void CheckWithinJointLimits(const RobotDescription& robot, const Eigen::VectorXd& q,
                            const std::string& what);

// Where a robot's drive parameters are looked for when a script names none: flexible.lua next
// to its URDF (robots/panda/flexible.lua for robots/panda/panda.urdf).
std::string DefaultDriveParamsPath(const std::string& urdf_path);

// Drive parameters of a rigid robot without a parameter file: no rotor inertia, and the URDF's
// joint friction as the Coulomb term.
DriveParams RigidDriveParams(const RobotDescription& description);

}  // namespace clampsim::robot
