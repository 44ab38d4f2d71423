#pragma once
// `clampsim render SCENE.lua`: the script sets up its simulation as usual, and sim:run()
// renders the set-up into `file` instead of running it; with `video`, sim:run() runs and
// its first simulation is recorded to that MP4 instead.
#include <functional>
#include <string>
#include <vector>

namespace clampsim::sim {
class Simulation;
}

namespace clampsim::lua {

struct RenderRequest {
  std::string file;            // empty: scripts run normally
  std::string camera = "auto";  // a named camera (render::CameraNames())
  int width = 800, height = 600;
  std::vector<std::string> overlays;
  std::string video;           // not empty: run, and record the run to this MP4
  double fps = 30, speed = 1;  // video frames per s; simulated s per video s
  // Instead of writing `file`: called with the set-up simulation (benchmarks, checks).
  std::function<void(sim::Simulation&)> on_setup;
  bool active() const { return !file.empty() || on_setup != nullptr; }
};

}  // namespace clampsim::lua
