#pragma once
// Per-joint parameters of the flexible-joint drive (thesis eqs. 2.10-2.12) and of the plant's
// joint friction, as read from a robot's flexible.lua.
#include <string>
#include <vector>

namespace clampsim::robot {


struct JointDriveParams {
  double K = 1e4;          // joint stiffness, Nm/rad (2.10)
  double B = 0.5;          // reflected rotor inertia, kg m^2 (2.11)
  double D = 0;            // spring damping, Nm s/rad, acts on theta_dot - q_dot
  double K_T = 0;          // torque-loop proportional gain, - (2.12)
  double K_S = 0;          // torque-loop derivative gain, s (2.12)
  double friction_A = 0;   // Gaz et al. 2019 friction: level, Nm
  double friction_phi = 0; //   offset, rad/s
  double friction_alpha = 10;  // slope, s/rad
};

struct DriveParams {
  std::string source;                  // file the values came from, for messages
  std::vector<JointDriveParams> joints;  // one per movable joint, in q order
  double tau_rate_max = 1000;          // limit on d(tau_d)/dt, Nm/s (0 = none)
  double limit_stiffness = 2e4;        // joint-limit stop, Nm/rad
  double limit_dissipation = 0.5;      // joint-limit stop Hunt-Crossley dissipation, s/rad
};

}  // namespace clampsim::robot
