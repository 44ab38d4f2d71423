#pragma once
// Shared by the sim tests: the Panda's URDF, home pose and drive parameters built in code, so
// that tests choose torque-loop gains and damping independently of robots/panda/flexible.lua;
// and a helper that writes test files.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "robot/drive_params.h"
#include "scene/body_parts.h"
#include "sim/clamp_monitor.h"
#include "robot/robot_description.h"
#include "sim/simulation.h"

namespace clampsim::sim::test {

// Writes a file (a test URDF, say) into the temp folder and returns its path.
inline std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

// A one-joint robot: one link of `mass` kg (inertia diagonal `inertia` kg m^2) with the
// collision geometry `geometry` (URDF XML) on a prismatic joint along `axis` from a fixed base,
// written to the temporary file `file` (make it per process, so that tests running in parallel
// never read one half-written).
inline std::string SliderUrdf(const std::string& file, const std::string& robot,
                              const std::string& link, double mass, double inertia,
                              const std::string& geometry, const std::string& axis, double effort) {
  std::ostringstream urdf;
  urdf << "<robot name=\"" << robot << "\">\n  <link name=\"base\"/>\n  <link name=\"" << link
       << "\">\n    <inertial><mass value=\"" << mass << "\"/><inertia ixx=\"" << inertia
       << "\" iyy=\"" << inertia << "\" izz=\"" << inertia
       << "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>\n    <collision><geometry>" << geometry
       << "</geometry></collision>\n  </link>\n  <joint name=\"x\" type=\"prismatic\"><parent "
          "link=\"base\"/><child link=\""
       << link << "\"/><axis xyz=\"" << axis << "\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\""
       << effort << "\" velocity=\"10\"/></joint>\n</robot>\n";
  return WriteTempFile(file, urdf.str());
}

// A 2 kg pusher plate (10 x 10 x 2 cm) on a slider along world x.
inline std::string PusherUrdf() {
  return SliderUrdf("clampsim_pusher_" + std::to_string(::getpid()) + ".urdf", "pusher", "plate",
                    2, 1e-2, "<box size=\"0.02 0.1 0.1\"/>", "1 0 0", 1000);
}

// Adds the pusher as a rigid robot without joint limits, torque rate limit or controller.
inline void AddRigidPusher(Simulation* sim) {
  robot::RobotOptions rigid;
  rigid.joints = robot::JointMode::kRigid;
  rigid.joint_limits = false;
  robot::DriveParams drive;
  drive.joints.assign(1, robot::JointDriveParams{});
  drive.tau_rate_max = 0;
  sim->AddRobot(robot::LoadUrdf(PusherUrdf()), drive, rigid);
}

inline const std::string kPandaUrdf =
    std::string(CLAMPSIM_SOURCE_DIR) + "/robots/panda/panda.urdf";

inline Eigen::VectorXd PandaHome() {
  Eigen::VectorXd q(7);
  q << 0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4;
  return q;
}

// K and B as in flexible.lua; K_S for a torque-loop damping ratio of 0.7 with the link held;
// friction levels from the URDF with a common sigmoid shape.
inline robot::DriveParams PandaDrive(double K_T, double D) {
  const robot::RobotDescription panda = robot::LoadUrdf(kPandaUrdf);
  robot::DriveParams drive;
  const double K[7] = {1e4, 1e4, 1e4, 1e4, 5e3, 5e3, 5e3};
  const double B[7] = {0.6057, 0.6057, 0.4625, 0.4625, 0.2055, 0.2055, 0.2055};
  for (int i = 0; i < 7; ++i) {
    robot::JointDriveParams p;
    p.K = K[i];
    p.B = B[i];
    p.D = D;
    p.K_T = K_T;
    p.K_S = 2 * 0.7 * std::sqrt((1 + K_T) * B[i] / K[i]);
    p.friction_A = panda.movable_joint(i).friction;
    p.friction_phi = 0.03;
    p.friction_alpha = 10;
    drive.joints.push_back(p);
  }
  return drive;
}

// A database of one body-part item (a sphere of radius r as its geometry model) in one region.
inline scene::BodyPartDatabase OneItemDatabase(const std::string& name, double size_min,
                                               double size_max, double f_max, double r,
                                               const scene::IsoRegion& region) {
  scene::BodyPartItem item;
  item.name = name;
  item.size_min = size_min;
  item.size_max = size_max;
  item.f_max = f_max;
  item.region = region.name;
  item.shape = contact::Shape::Sphere(r);
  return scene::BodyPartDatabase("test", {region}, {item});
}

// Monitor options with trees coarser than the defaults (quick to build in tests).
inline ClampMonitorOptions CoarseTrees(int depth, double r_fine, double r_coarse,
                                       double env_r_fine, double env_r_coarse) {
  ClampMonitorOptions o;
  o.tree.depth = depth;
  o.tree.r_fine = r_fine;
  o.tree.r_coarse = r_coarse;
  o.env_r_fine = env_r_fine;
  o.env_r_coarse = env_r_coarse;
  return o;
}

}  // namespace clampsim::sim::test
