#include <cmath>
#include <filesystem>

#include "common/data_path.h"
#include "common/format.h"
#include "lua/bindings.h"
#include "lua/lua_util.h"

#ifndef CLAMPSIM_VERSION
#define CLAMPSIM_VERSION "0.0.0"
#endif
namespace clampsim::lua {
namespace {

const char kContextKey = 0;  // its address keys the context in the registry

// clampsim.param(name, default): a script parameter, overridable by `--set name=value`.
int l_param(lua_State* L) {
  return Guard(L, [L] {
    const std::string name = luaL_checkstring(L, 1);
    ScriptContext& context = GetContext(L);
    auto it = context.sets.find(name);
    if (it != context.sets.end()) {
      context.used_sets.insert(name);
      context.parameters[name] = it->second;
      const std::string& text = it->second;
      const std::string what = "--set " + name + "=" + text;
      // The default says the parameter's type: a value of another type, or a number that is
      // not finite, never reaches the script.
      const int default_type = lua_type(L, 2);
      if (lua_stringtonumber(L, text.c_str()) != 0) {
        if (!std::isfinite(lua_tonumber(L, -1)))
          throw Error(what + ": not a finite number");
        if (default_type == LUA_TBOOLEAN)
          throw Error(what + ": expected true or false (the script's default is a boolean)");
      } else if (text == "true" || text == "false") {
        if (default_type == LUA_TNUMBER)
          throw Error(what + ": expected a number (the script's default is " +
                      FormatExact(lua_tonumber(L, 2)) + ")");
        lua_pushboolean(L, text == "true");
      } else {
        if (default_type == LUA_TNUMBER)
          throw Error(what + ": expected a number (the script's default is " +
                      FormatExact(lua_tonumber(L, 2)) + ")");
        if (default_type == LUA_TBOOLEAN)
          throw Error(what + ": expected true or false (the script's default is a boolean)");
        lua_pushstring(L, text.c_str());
      }
      return 1;
    }
    lua_settop(L, 2);
    if (lua_isnil(L, 2)) throw Error("clampsim.param: '" + name + "' has no default and no --set");
    context.parameters[name] = luaL_tolstring(L, 2, nullptr);
    lua_pop(L, 1);
    return 1;
  });
}

// clampsim.resolve(path): a file found as scripts find theirs (as given, next to the
// script, in the source tree), e.g. to dofile an experiment from a regression script.
int l_resolve(lua_State* L) {
  return Guard(L, [L] {
    lua_pushstring(L, ResolvePath(L, luaL_checkstring(L, 1)).c_str());
    return 1;
  });
}

int l_version(lua_State* L) {
  lua_pushstring(L, CLAMPSIM_VERSION);
  return 1;
}

}  // namespace

ScriptContext& GetContext(lua_State* L) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kContextKey);
  auto* context = static_cast<ScriptContext*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  if (!context) throw Error("clampsim: no script context (module used outside a script run)");
  return *context;
}

const std::string* ScriptPath(lua_State* L) {
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kContextKey);
  auto* context = static_cast<ScriptContext*>(lua_touserdata(L, -1));
  lua_pop(L, 1);
  return context ? &context->script_path : nullptr;
}

void SetContext(lua_State* L, ScriptContext* context) {
  lua_pushlightuserdata(L, context);
  lua_rawsetp(L, LUA_REGISTRYINDEX, &kContextKey);
}

void CheckNotInsideStep(lua_State* L, const std::string& what) {
  const ScriptContext& context = GetContext(L);
  if (context.controller_depth > 0) {
    throw Error(what + ": not allowed inside a Lua controller function (it runs in the middle "
                "of a control step); call it from the script or from sim:every / sim:at");
  }
  if (context.callback_depth > 0 && what.rfind("sim:", 0) == 0) {
    throw Error(what + ": not allowed inside a sim:every / sim:at callback (the run is already "
                "stepping); use sim:stop() to end the run early");
  }
}

void CheckConfigured(lua_State* L, const sim::Simulation& sim, const std::string& what) {
  if (GetContext(L).configured.count(&sim) || sim.step_count() > 0) return;
  throw Error(what + ": the robot's state is not set yet: call robot:set_q first");
}

void MarkConfigured(lua_State* L, const sim::Simulation& sim) {
  GetContext(L).configured.insert(&sim);
}

std::string ResolvePath(lua_State* L, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path)) return path;
  const fs::path script_dir = fs::path(GetContext(L).script_path).parent_path();
  if (!script_dir.empty() && fs::exists(script_dir / path)) return (script_dir / path).string();
  return FindDataFile(path);
}

int OpenModule(lua_State* L) {
  lua_newtable(L);
  RegisterSim(L);
  RegisterRobot(L);
  RegisterCartesian(L);
  RegisterScene(L);
  RegisterHuman(L);
  RegisterRender(L);
  RegisterClamp(L);
  RegisterMonitor(L);
  RegisterControl(L);
  RegisterReport(L);
  RegisterExpectations(L);
  lua_pushcfunction(L, l_param);
  lua_setfield(L, -2, "param");
  lua_pushcfunction(L, l_version);
  lua_setfield(L, -2, "version");
  lua_pushcfunction(L, l_resolve);
  lua_setfield(L, -2, "resolve");
  return 1;
}

}  // namespace clampsim::lua
