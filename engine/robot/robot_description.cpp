#include "robot/robot_description.h"

#include <filesystem>
#include <fstream>
#include <cmath>
#include <functional>
#include <map>

#include <Eigen/Eigenvalues>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>

#include "common/error.h"
#include "common/json_file.h"
#include "common/format.h"

namespace clampsim::robot {
namespace {

namespace fs = std::filesystem;

// urdfdom reports why it rejects a file through console_bridge only; collect those messages so
// the exception can carry them instead of scattering them on stderr.
class CollectingHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z).normalized().toRotationMatrix();
  X.translation() << pose.position.x, pose.position.y, pose.position.z;
  return X;
}

// A URDF number must be finite (urdfdom accepts "nan" and "inf"); `what` names the element.
void CheckFinite(const std::string& path, const std::string& what, double v) {
  if (!std::isfinite(v)) {
    std::ostringstream msg;
    msg << "URDF '" << path << "': " << what << " = " << v << " is not a finite number";
    throw Error(msg.str());
  }
}

// Neither NaN nor a negative value may switch a check off: only +0 means "not given".
void CheckNonNegative(const std::string& path, const std::string& what, double v) {
  CheckFinite(path, what, v);
  if (v < 0) {
    std::ostringstream msg;
    msg << "URDF '" << path << "': " << what << " = " << v << " must be >= 0";
    throw Error(msg.str());
  }
}

void CheckPositive(const std::string& path, const std::string& what, double v) {
  CheckFinite(path, what, v);
  if (!(v > 0)) {
    std::ostringstream msg;
    msg << "URDF '" << path << "': " << what << " = " << v << " must be > 0";
    throw Error(msg.str());
  }
}

void CheckPose(const std::string& path, const std::string& what, const urdf::Pose& pose) {
  const double v[] = {pose.position.x, pose.position.y, pose.position.z, pose.rotation.x,
                      pose.rotation.y, pose.rotation.z, pose.rotation.w};
  for (double x : v) CheckFinite(path, what + " origin", x);
}

std::string ResolveMesh(const std::string& urdf_path, const std::string& link,
                        const std::string& filename) {
  std::string name = filename;
  if (name.rfind("file://", 0) == 0) name = name.substr(7);
  if (name.find("://") != std::string::npos) {
    throw Error("URDF '" + urdf_path + "': link '" + link + "' names mesh '" + filename +
                "': only plain paths (relative to the URDF) or file:// are supported");
  }
  fs::path p(name);
  if (p.is_relative()) p = fs::path(urdf_path).parent_path() / p;
  if (!fs::exists(p)) {
    throw Error("URDF '" + urdf_path + "': link '" + link + "' names mesh '" + filename +
                "', which does not exist (looked for '" + p.lexically_normal().string() + "')");
  }
  return p.lexically_normal().string();
}

void AddGeometry(const std::string& urdf_path, const urdf::Link& link,
                 const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin,
                 LinkDescription* out) {
  if (!geometry || geometry->type != urdf::Geometry::MESH) return;
  const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
  const std::string path = ResolveMesh(urdf_path, link.name, mesh.filename);
  for (const auto& known : out->mesh_paths)
    if (known == path) return;  // visual and collision usually share one file
  out->mesh_paths.push_back(path);
  out->X_LM.push_back(ToIsometry(origin));
}

}  // namespace

std::string CollisionPrimitivesPath(const std::string& mesh_path) {
  return fs::path(mesh_path).replace_extension(".primitives").string();
}

std::vector<CollisionPrimitive> ReadCollisionPrimitives(const std::string& path) {
  CheckReadableFile(path, "collision primitives file");
  std::ifstream in(path);
  std::vector<CollisionPrimitive> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = "collision primitives file '" + path + "', line " +
                              std::to_string(number);
    line = line.substr(0, line.find('#'));
    std::istringstream tokens(line);
    std::string kind;
    if (!(tokens >> kind)) continue;  // blank or comment
    CollisionPrimitive p;
    if (kind == "capsule") {
      p.kind = CollisionPrimitive::Kind::kCapsule;
    } else if (kind == "cylinder") {
      p.kind = CollisionPrimitive::Kind::kCylinder;
    } else {
      throw Error(where + ": unknown primitive '" + kind + "' (capsule, cylinder)");
    }
    // A cylinder may add its rims' edge radius as an eighth number.
    const int count = p.kind == CollisionPrimitive::Kind::kCylinder ? 8 : 7;
    double v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int i = 0; i < count; ++i) {
      std::string token;
      if (!(tokens >> token)) {
        if (i == 7) break;  // no edge radius: a sharp rim
        throw Error(where + ": '" + kind + "' needs 7 numbers (x0 y0 z0 x1 y1 z1 radius" +
                    (count == 8 ? " [edge_radius]" : "") + "), got " + std::to_string(i));
      }
      size_t used = 0;
      try {
        v[i] = std::stod(token, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != token.size() || !std::isfinite(v[i]))
        throw Error(where + ": '" + token + "' is not a finite number");
    }
    std::string extra;
    if (tokens >> extra)
      throw Error(where + ": unexpected '" + extra + "' after the " +
                  (count == 8 ? "edge radius" : "radius"));
    p.p0_G << v[0], v[1], v[2];
    p.p1_G << v[3], v[4], v[5];
    p.radius = v[6];
    p.edge_radius = v[7];
    if (!(p.radius > 0)) throw Error(where + ": radius = " + FormatExact(p.radius) + " must be > 0");
    if (!(p.edge_radius >= 0 && p.edge_radius <= std::min(p.radius, 0.5 * (p.p1_G - p.p0_G).norm())))
      throw Error(where + ": edge radius = " + FormatExact(p.edge_radius) +
                  " must lie in [0, min(radius, half the length)]");
    if (p.kind == CollisionPrimitive::Kind::kCylinder && !((p.p1_G - p.p0_G).norm() > 0))
      throw Error(where + ": a cylinder needs two distinct end points");
    out.push_back(p);
  }
  if (out.empty()) throw Error("collision primitives file '" + path + "' names no primitive");
  return out;
}

int RobotDescription::FindLink(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int RobotDescription::parent_joint(int link) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].child_link == link) return static_cast<int>(i);
  return -1;
}

int RobotDescription::parent_link(int link) const {
  const int j = parent_joint(link);
  return j < 0 ? -1 : joints[j].parent_link;
}

int RobotDescription::GetLinkIndex(const std::string& link_name,
                                   const std::string& context) const {
  const int i = FindLink(link_name);
  if (i >= 0) return i;
  std::string known;
  for (const auto& l : links) known += (known.empty() ? "" : ", ") + l.name;
  throw Error(context + ": robot '" + name + "' has no link '" + link_name + "' (links: " +
              known + ")");
}

RobotDescription LoadUrdf(const std::string& path) {
  CheckReadableFile(path, "URDF file");
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDFFile(path);
  } catch (const std::exception& e) {
    handler.messages += (handler.messages.empty() ? "" : "; ") + std::string(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    throw Error("URDF file '" + path + "' is malformed: " +
                (handler.messages.empty() ? std::string("urdfdom rejected it")
                                          : handler.messages));
  }

  // A tree: each link the child of one joint at most. urdfdom keeps the last parent of a link
  // with two, and the walk below would then reach it twice, under duplicated names.
  std::map<std::string, std::vector<std::string>> parents;  // child link -> its joints
  for (const auto& [name, joint] : model->joints_) parents[joint->child_link_name].push_back(name);
  for (const auto& [child, joints] : parents) {
    if (joints.size() < 2) continue;
    std::string names;
    for (const std::string& j : joints) names += (names.empty() ? "'" : ", '") + j + "'";
    throw Error("URDF '" + path + "': link '" + child + "' is the child of " +
                std::to_string(joints.size()) + " joints (" + names +
                "): a robot's links form a tree, each link with one parent joint");
  }

  RobotDescription robot;
  robot.name = model->getName();
  robot.urdf_path = path;

  // Depth-first walk from the root, so that parents come before children and the movable
  // joints come out in the order of the chain.
  std::function<int(const urdf::LinkConstSharedPtr&)> add_link =
      [&](const urdf::LinkConstSharedPtr& link) -> int {
    LinkDescription out;
    out.name = link->name;
    if (link->inertial) {
      const auto& in = *link->inertial;
      const std::string what = "link '" + link->name + "' inertial";
      CheckPose(path, what, in.origin);
      CheckFinite(path, what + " mass", in.mass);
      for (double x : {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz})
        CheckFinite(path, what + " inertia", x);
      out.mass = in.mass;
      const Eigen::Isometry3d X_LI = ToIsometry(in.origin);
      Eigen::Matrix3d I_I;
      I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      out.p_LoLcm_L = X_LI.translation();
      out.I_Lcm_L = X_LI.linear() * I_I * X_LI.linear().transpose();
      if (!(in.mass >= 0) || !out.I_Lcm_L.allFinite()) {
        throw Error("URDF '" + path + "': link '" + link->name +
                    "' has a negative or non-finite mass or inertia");
      }
      if (in.mass > 0) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(out.I_Lcm_L);
        const Eigen::Vector3d d = eig.eigenvalues();
        if (d.minCoeff() <= 0 || d(0) + d(1) < d(2) * (1 - 1e-9)) {
          std::ostringstream msg;
          msg << "URDF '" << path << "': link '" << link->name
              << "' has an inertia tensor that is not physically valid (principal moments "
              << d.transpose() << " kg m^2 must be positive and obey the triangle inequality)";
          throw Error(msg.str());
        }
      }
    }
    for (const auto& v : link->visual_array) AddGeometry(path, *link, v->geometry, v->origin, &out);
    for (const auto& c : link->collision_array) {
      AddGeometry(path, *link, c->geometry, c->origin, &out);
      if (!c->geometry) continue;
      CollisionShapeDescription shape;
      CheckPose(path, "link '" + link->name + "' collision", c->origin);
      shape.X_LG = ToIsometry(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(*c->geometry);
          shape.kind = CollisionShapeDescription::Kind::kMesh;
          shape.mesh_path = ResolveMesh(path, link->name, mesh.filename);
          if (fs::exists(CollisionPrimitivesPath(shape.mesh_path)))
            shape.primitives = ReadCollisionPrimitives(CollisionPrimitivesPath(shape.mesh_path));
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& box = static_cast<const urdf::Box&>(*c->geometry);
          shape.kind = CollisionShapeDescription::Kind::kBox;
          shape.size << box.dim.x, box.dim.y, box.dim.z;
          for (int k = 0; k < 3; ++k)
            CheckPositive(path, "link '" + link->name + "' collision box size", shape.size(k));
          break;
        }
        case urdf::Geometry::SPHERE:
          shape.kind = CollisionShapeDescription::Kind::kSphere;
          shape.size << static_cast<const urdf::Sphere&>(*c->geometry).radius, 0, 0;
          CheckPositive(path, "link '" + link->name + "' collision sphere radius", shape.size(0));
          break;
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
          shape.kind = CollisionShapeDescription::Kind::kCylinder;
          shape.size << cyl.radius, cyl.length, 0;
          CheckPositive(path, "link '" + link->name + "' collision cylinder radius", cyl.radius);
          CheckPositive(path, "link '" + link->name + "' collision cylinder length", cyl.length);
          break;
        }
        default:
          continue;
      }
      out.collisions.push_back(shape);
    }
    robot.links.push_back(out);
    const int index = static_cast<int>(robot.links.size()) - 1;

    for (const auto& joint : link->child_joints) {
      JointDescription j;
      j.name = joint->name;
      switch (joint->type) {
        case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
        case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
        case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
        default:
          throw Error("URDF '" + path + "': joint '" + joint->name +
                      "' has a type this simulator does not support (revolute, continuous, "
                      "prismatic and fixed are)");
      }
      j.parent_link = index;
      const std::string jwhat = "joint '" + joint->name + "'";
      CheckPose(path, jwhat, joint->parent_to_joint_origin_transform);
      j.X_PJ = ToIsometry(joint->parent_to_joint_origin_transform);
      CheckFinite(path, jwhat + " axis", joint->axis.x);
      CheckFinite(path, jwhat + " axis", joint->axis.y);
      CheckFinite(path, jwhat + " axis", joint->axis.z);
      j.axis_J << joint->axis.x, joint->axis.y, joint->axis.z;
      if (j.type != JointType::kFixed) {
        if (!(j.axis_J.norm() > 0)) {
          throw Error("URDF '" + path + "': joint '" + joint->name + "' has a zero axis");
        }
        j.axis_J.normalize();
      }
      if (joint->limits && j.type != JointType::kContinuous && j.type != JointType::kFixed) {
        CheckFinite(path, jwhat + " limit lower", joint->limits->lower);
        CheckFinite(path, jwhat + " limit upper", joint->limits->upper);
        j.q_min = joint->limits->lower;
        j.q_max = joint->limits->upper;
        if (!(j.q_min <= j.q_max)) {
          throw Error("URDF '" + path + "': joint '" + joint->name + "' has lower limit " +
                      std::to_string(j.q_min) + " above upper limit " + std::to_string(j.q_max));
        }
      }
      if (joint->limits) {
        CheckNonNegative(path, jwhat + " limit velocity", joint->limits->velocity);
        CheckNonNegative(path, jwhat + " limit effort", joint->limits->effort);
        j.qdot_max = joint->limits->velocity;
        j.tau_max = joint->limits->effort;
      }
      if (joint->dynamics) {
        CheckNonNegative(path, jwhat + " dynamics friction", joint->dynamics->friction);
        CheckNonNegative(path, jwhat + " dynamics damping", joint->dynamics->damping);
        j.friction = joint->dynamics->friction;
        j.damping = joint->dynamics->damping;
      }
      const size_t joint_index = robot.joints.size();
      robot.joints.push_back(j);
      if (j.type != JointType::kFixed) robot.movable_joints.push_back(static_cast<int>(joint_index));
      urdf::LinkConstSharedPtr child = model->getLink(joint->child_link_name);
      const int child_index = add_link(child);
      robot.joints[joint_index].child_link = child_index;
    }
    return index;
  };
  add_link(model->getRoot());
  return robot;
}

std::string DefaultDriveParamsPath(const std::string& urdf_path) {
  return (std::filesystem::path(urdf_path).parent_path() / "flexible.lua").string();
}

DriveParams RigidDriveParams(const RobotDescription& description) {
  DriveParams drive;
  drive.joints.assign(description.num_dofs(), JointDriveParams{});
  for (int i = 0; i < description.num_dofs(); ++i) {
    drive.joints[i].B = 0;
    drive.joints[i].friction_A = description.movable_joint(i).friction;
  }
  return drive;
}

void CheckWithinJointLimits(const RobotDescription& robot, const Eigen::VectorXd& q,
                            const std::string& what) {
  for (int i = 0; i < robot.num_dofs() && i < q.size(); ++i) {
    const JointDescription& j = robot.movable_joint(i);
    const char* unit = j.type == JointType::kPrismatic ? " m" : " rad";
    if (!std::isfinite(q(i)))
      throw Error(what + ": joint '" + j.name + "' = " + FormatExact(q(i)) + " is not a number");
    if (q(i) < j.q_min || q(i) > j.q_max)
      throw Error(what + ": joint '" + j.name + "' = " + FormatExact(q(i)) + unit +
                  " is outside its URDF limits [" + FormatExact(j.q_min) + ", " +
                  FormatExact(j.q_max) + "]" + unit);
  }
}

}  // namespace clampsim::robot
