#pragma once
// `clampsim render SCENE.lua`: the script sets up its simulation as usual, and sim:run()
// renders the set-up into `file` instead of running it.
#include <functional>
#include <string>
#include <vector>

namespace clampsim::sim {
class Simulation;
}

namespace clampsim::lua {

struct RenderRequest {
  std::string file;            // empty: scripts run normally
  std::string camera = "iso";  // a named camera (render::CameraNames())
  int width = 800, height = 600;
  std::vector<std::string> overlays;
  // Instead of writing `file`: called with the set-up simulation (benchmarks, checks).
  std::function<void(sim::Simulation&)> on_setup;
  bool active() const { return !file.empty() || on_setup != nullptr; }
};

}  // namespace clampsim::lua
