#include "lua/script.h"

#include <fstream>
#include <memory>

#include "lua/bindings.h"
#include "lua/lua_util.h"

namespace clampsim::lua {

ScriptOutcome RunScript(const ScriptOptions& options) {
  if (!std::ifstream(options.path)) throw Error("script '" + options.path + "' not found");
  ScriptContext context;
  context.script_path = options.path;
  context.out_override = options.out_dir;
  context.sets = options.sets;
  context.progress = options.progress;
  context.render = options.render;

  std::string failure;
  {
    std::unique_ptr<lua_State, void (*)(lua_State*)> state(luaL_newstate(), lua_close);
    lua_State* L = state.get();
    luaL_openlibs(L);
    SetContext(L, &context);
    luaL_requiref(L, "clampsim", OpenModule, 1);  // also the global `clampsim`
    lua_pop(L, 1);
    if (luaL_loadfile(L, options.path.c_str()) != LUA_OK) {
      failure = RestoreChunkName(lua_tostring(L, -1), options.path);
    } else {
      try {
        ProtectedCall(L, 0, 0);
      } catch (const std::exception& e) {
        failure = e.what();
      }
    }
    // Snapshots and videos of simulations the script stepped by hand (sim:run draws its own).
    for (const SimPtr& sim : context.sims) {
      if (!failure.empty()) break;
      try {
        FlushRenders(context, *sim);
      } catch (const std::exception& e) {
        failure = e.what();
      }
    }
    // Nothing is lost on failure: every simulation writes its summary and closes its log.
    for (const SimPtr& sim : context.sims) {
      if (!failure.empty()) {
        sim->Finish(sim::RunStatus::kError, failure);
      } else {
        const bool stepped = sim->step_count() > 0;
        sim->Finish(stepped ? sim::RunStatus::kCompleted : sim::RunStatus::kNotRun,
                    stepped ? "stepped by the script (sim:step)" : "the script never ran it");
      }
    }
  }
  if (!failure.empty()) throw Error(failure);
  ScriptOutcome outcome;
  for (const SimPtr& sim : context.sims) {
    outcome.out_dirs.push_back(sim->options().out_dir);
    if (!sim->body_parts().empty())
      outcome.iso_tables.push_back(report::FormatTable(sim->iso_report()));
  }
  outcome.expectations = context.expectations;
  for (const auto& [name, value] : context.sets)
    if (!context.used_sets.count(name)) outcome.unused_sets.push_back(name);
  return outcome;
}

}  // namespace clampsim::lua
