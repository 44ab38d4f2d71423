// Built when CMake found no MuJoCo: the benchmarks say so instead of comparing.
#include "cli/bench_mujoco.h"

namespace clampsim::cli {

MujocoRun RunMujocoFree(const std::string&, double) {
  return {false, "MuJoCo not found at build time (install libmujoco-dev and re-run cmake)"};
}
MujocoRun RunMujocoHandWall(const std::string&) { return RunMujocoFree("", 0); }

}  // namespace clampsim::cli
