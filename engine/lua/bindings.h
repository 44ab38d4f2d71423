#pragma once
// Internal: what the binding files share. One bind_<module>.cpp per engine module registers
// its types; module.cpp opens the `clampsim` table.
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <lua.hpp>

#include "common/folder_lock.h"
#include "lua/render_request.h"
#include "render/recorder.h"
#include "lua/script.h"
#include "sim/simulation.h"

namespace clampsim::lua {

using SimPtr = std::shared_ptr<sim::Simulation>;

// Per-script state, kept in the Lua registry.
struct ScriptContext {
  std::string script_path;
  std::string out_override;             // --out
  std::map<std::string, std::string> sets;  // --set name=value
  std::set<std::string> used_sets;
  std::map<std::string, std::string> parameters;  // every parameter the script read
  bool progress = false;
  RenderRequest render;  // `clampsim render`: sim:run() renders instead (bind_render.cpp)
  std::vector<SimPtr> sims;
  std::vector<Expectation> expectations;  // clampsim.expect_* (expectations.cpp)
  // Each simulation's snapshots and videos (render/recorder.h), drawn after its run.
  std::map<const sim::Simulation*, std::shared_ptr<render::Recorder>> recorders;
  // Where each body part was placed: "script.lua:12: " by simulation and name (bind_scene.cpp).
  std::map<std::pair<const sim::Simulation*, std::string>, std::string> placed_at;
  // Depth of Lua controller functions and sim callbacks running now: inside them the step is
  // under way, so stepping, or replacing the running controller, is refused with a named error.
  int controller_depth = 0;
  int callback_depth = 0;
  // Simulations whose robot state was set (set_q, set_theta) or that have stepped: before
  // that, Simbody's state is not realized and state queries say "call robot:set_q first".
  std::set<const sim::Simulation*> configured;
  // clampsim.new{max_integrator_steps, max_step_wall_time}: the work bound of a control step,
  // applied by sim:robot (robot::RobotOptions), per simulation.
  std::map<const sim::Simulation*, std::pair<double, double>> step_bounds;
  // The output folders this script writes, each locked against a second live run (FolderLock).
  std::vector<std::shared_ptr<FolderLock>> folder_locks;
};

// bind_render.cpp: draws the snapshots and videos a simulation captured (after sim:run(),
// and at the end of the script for simulations stepped by hand); records `render_s` in its
// results. RenderSeconds: the wall time spent so, kept out of the run's own wall time and rtf.
void FlushRenders(ScriptContext& context, sim::Simulation& sim);
double RenderSeconds(const ScriptContext& context, const sim::Simulation& sim);
// bind_scene.cpp: an error of the run about a body part, pointed at its sim:bodypart line.
[[noreturn]] void RethrowAtPlacement(lua_State* L, const sim::Simulation& sim,
                                     const std::exception& e);

// Counts a nesting level of ScriptContext for the lifetime of the object (exceptions included).
class DepthScope {
 public:
  explicit DepthScope(int* depth) : depth_(depth) { ++*depth_; }
  ~DepthScope() { --*depth_; }
  DepthScope(const DepthScope&) = delete;
  DepthScope& operator=(const DepthScope&) = delete;

 private:
  int* depth_;
};

// Throws a named error when `what` (e.g. "sim:step") is called from inside a Lua controller
// function or a sim:every/sim:at callback.
void CheckNotInsideStep(lua_State* L, const std::string& what);
// Throws "<what>: call robot:set_q first" while the simulation's state is not set.
void CheckConfigured(lua_State* L, const sim::Simulation& sim, const std::string& what);
void MarkConfigured(lua_State* L, const sim::Simulation& sim);

ScriptContext& GetContext(lua_State* L);
void SetContext(lua_State* L, ScriptContext* context);

// A file named by a script: as given if it exists, else next to the script, else in the
// project's data folder (robots/, environments/, ... under the source tree).
std::string ResolvePath(lua_State* L, const std::string& path);

constexpr const char* kSimType = "clampsim.Simulation";
constexpr const char* kRobotType = "clampsim.Robot";
constexpr const char* kControllerType = "clampsim.Controller";

SimPtr& CheckSim(lua_State* L, int index);
void PushRobot(lua_State* L, const SimPtr& sim);
// The controller of the Controller userdata at index 1; Error naming `what` when a later
// robot:controller call replaced it.
control::JointController& CheckController(lua_State* L, const std::string& what);

// Each adds its functions to the module table on top of the stack and creates its metatables.
void RegisterSim(lua_State* L);      // bind_sim.cpp: clampsim.new and the Simulation type
void RegisterRobot(lua_State* L);    // bind_robot.cpp: Robot and Controller types
void RegisterScene(lua_State* L);    // bind_scene.cpp: body parts and zones (after RegisterSim)
void RegisterHuman(lua_State* L);    // bind_human.cpp: the human, zones from it (after RegisterSim)
void RegisterRender(lua_State* L);   // bind_render.cpp: sim:snapshot, sim:plot (after RegisterSim)
void RegisterClamp(lua_State* L);    // bind_clamp.cpp: OBB geometry (clampsim.obb_distance ...)
void RegisterMonitor(lua_State* L);  // bind_monitor.cpp: sim:clamp_monitor, sim:clamp_state
void RegisterControl(lua_State* L);  // bind_control.cpp: plant-independent control laws
// bind_cartesian.cpp: the Cartesian controllers' methods on the Controller type (after
// RegisterRobot), and their construction for robot:controller.
void RegisterCartesian(lua_State* L);
std::unique_ptr<control::JointController> MakeCartesianController(lua_State* L, sim::Simulation& sim,
                                                                   const std::string& name);
void RegisterReport(lua_State* L);   // bind_report.cpp: sim:iso_report (after RegisterSim)
void RegisterExpectations(lua_State* L);  // expectations.cpp: clampsim.expect_*
int OpenModule(lua_State* L);        // module.cpp: pushes the clampsim table

}  // namespace clampsim::lua
