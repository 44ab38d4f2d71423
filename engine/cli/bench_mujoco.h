#pragma once
// The peer in the same benchmark run: MuJoCo (Debian's libmujoco-dev 2.2.2) on the same URDF and
// scene, rigid joints, RK4 at 1 ms, the same joint impedance law. Only the benchmark links
// MuJoCo; the simulator does not depend on it. Built without MuJoCo, every run reports
// available = false and says why.
#include <string>

namespace clampsim::cli {

struct MujocoRun {
  bool available = false;
  std::string note;        // why not available, or what the run was
  double rtf = 0;          // simulated s per wall s of the stepping loop
  double peak_force = 0;   // N, largest normal force between the robot and the hand (contact run)
};

// The motion of the default experiment (bench sim's bare Simbody loop): hold the home pose
// 2 s, then minimum-jerk moves to two joint targets, for `duration` s.
MujocoRun RunMujocoFree(const std::string& urdf, double duration);
// scripts/hand_wall_press.lua: the Panda presses a spring-mounted box hand (200 N/m) into the
// wall, 3 s.
MujocoRun RunMujocoHandWall(const std::string& urdf);

}  // namespace clampsim::cli
