#include "lua/script.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>

#include "common/json_file.h"
#include "lua/bindings.h"
#include "lua/lua_util.h"
#include "sim/run_guard.h"

namespace clampsim::lua {
namespace {

// Lua code checks for an interrupt signal every this many instructions: a script looping in
// Lua (between or around runs) stops within milliseconds.
constexpr int kHookInstructions = 10000;

void InterruptHook(lua_State* L, lua_Debug*) {
  if (const int signal = PendingSignal())
    luaL_error(L, "interrupted by %s", SignalName(signal).c_str());
}

// The true end of each of the script's simulations, once the script is over: a summary must
// never say "completed" for a run the script failed after, was interrupted in, or left by
// os.exit (the ISO/TS 15066 verdict of such a run is then incomplete, Simulation::iso_report).
// `unused_sets` are --set parameters the script never read: a warning in every summary.
void FinishSimulations(const ScriptContext& context, const std::string& failure, int signal,
                       int exit_code, const std::vector<std::string>& unused_sets) {
  for (const SimPtr& sim : context.sims) {
    for (const std::string& name : unused_sets)
      sim->AddWarning("--set " + name + " was not read by the script");
    const sim::RunStatus before = sim->status();
    const bool ran_to_end =
        before == sim::RunStatus::kCompleted || before == sim::RunStatus::kStopped;
    const std::string at = " at t = " + FormatExact(sim->time()) + " s";
    if (signal) {
      sim->Conclude(sim::RunStatus::kInterrupted,
                    "interrupted by " + SignalName(signal) + at, signal);
    } else if (exit_code >= 0) {
      sim->Conclude(sim::RunStatus::kExited,
                    "the script called os.exit(" + std::to_string(exit_code) + ")" + at, 0,
                    exit_code);
    } else if (before == sim::RunStatus::kDiverged || before == sim::RunStatus::kError) {
      sim->Finish(before, sim->stop_reason());  // already true (a no-op once finished)
    } else if (!failure.empty()) {
      sim->Conclude(sim::RunStatus::kError,
                    ran_to_end ? "the script failed after this run: " + failure : failure);
    } else if (!ran_to_end) {
      const bool stepped = sim->step_count() > 0;
      sim->Finish(stepped ? sim::RunStatus::kCompleted : sim::RunStatus::kNotRun,
                  stepped ? "stepped by the script (sim:step)" : "the script never ran it");
    }
  }
}

std::vector<std::string> UnusedSets(const ScriptContext& context) {
  std::vector<std::string> unused;
  for (const auto& [name, value] : context.sets)
    if (!context.used_sets.count(name)) unused.push_back(name);
  return unused;
}

// os.exit(code): the outputs are written first, with status "exited" and the code, then the
// process ends with that code (as Lua's own os.exit, which would lose them).
int l_exit(lua_State* L) {
  int code = EXIT_SUCCESS;
  if (lua_isboolean(L, 1))
    code = lua_toboolean(L, 1) ? EXIT_SUCCESS : EXIT_FAILURE;
  else if (!lua_isnoneornil(L, 1))
    code = static_cast<int>(luaL_checkinteger(L, 1));
  try {
    FinishSimulations(GetContext(L), "", 0, code & 0xff, UnusedSets(GetContext(L)));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clampsim: error: %s\n", e.what());
  }
  std::fflush(stdout);
  std::fflush(stderr);
  std::exit(code);
}

}  // namespace

ScriptOutcome RunScript(const ScriptOptions& options) {
  CheckReadableFile(options.path, "script");
  ScriptContext context;
  context.script_path = options.path;
  context.out_override = options.out_dir;
  context.sets = options.sets;
  context.progress = options.progress;
  context.render = options.render;

  std::string failure;
  int signal = 0;
  {
    std::unique_ptr<lua_State, void (*)(lua_State*)> state(luaL_newstate(), lua_close);
    lua_State* L = state.get();
    luaL_openlibs(L);
    SetContext(L, &context);
    luaL_requiref(L, "clampsim", OpenModule, 1);  // also the global `clampsim`
    lua_pop(L, 1);
    lua_getglobal(L, "os");
    lua_pushcfunction(L, l_exit);
    lua_setfield(L, -2, "exit");
    lua_pop(L, 1);
    lua_sethook(L, InterruptHook, LUA_MASKCOUNT, kHookInstructions);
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
    signal = PendingSignal();
    // Nothing is lost on failure: every simulation writes its summary and closes its log.
    FinishSimulations(context, failure, signal, -1, UnusedSets(context));
  }
  ScriptOutcome outcome;
  outcome.signal = signal;
  if (!failure.empty() && !signal) throw Error(failure);
  for (const SimPtr& sim : context.sims) {
    outcome.out_dirs.push_back(sim->options().out_dir);
    if (!sim->body_parts().empty() || sim->human())
      outcome.iso_tables.push_back(report::FormatTable(sim->iso_report()));
  }
  outcome.expectations = context.expectations;
  outcome.unused_sets = UnusedSets(context);
  return outcome;
}

}  // namespace clampsim::lua
