#include "lua/data_chunk.h"

#include <fstream>

#include "common/error.h"
#include "common/json_file.h"

namespace clampsim::lua {
namespace {

// What a data file may call: functions of their arguments only.
constexpr const char* kBasic[] = {"assert", "error",  "ipairs",   "next",     "pairs",
                                  "pcall",  "select", "tonumber", "tostring", "type",
                                  "rawequal", "rawget", "rawlen", "rawset", "xpcall",
                                  "setmetatable", "getmetatable"};
constexpr const char* kLibraries[] = {"math", "string", "table", "utf8"};

int DataDofile(lua_State* L);

// Pushes the data environment: the pure functions of the state's standard library, each
// library a copy (a data file cannot change what the script's `math` holds).
void PushSandbox(lua_State* L) {
  lua_newtable(L);
  const int env = lua_gettop(L);
  for (const char* name : kBasic) {
    lua_getglobal(L, name);
    lua_setfield(L, env, name);
  }
  for (const char* library : kLibraries) {
    if (lua_getglobal(L, library) != LUA_TTABLE) {
      lua_pop(L, 1);
      continue;
    }
    lua_newtable(L);
    for (lua_pushnil(L); lua_next(L, -3) != 0;) {
      lua_pushvalue(L, -2);
      lua_insert(L, -2);
      lua_settable(L, -4);
    }
    lua_setfield(L, env, library);
    lua_pop(L, 1);
  }
  lua_pushcfunction(L, DataDofile);
  lua_setfield(L, env, "dofile");
  lua_getfield(L, env, "string");
  if (lua_istable(L, -1)) {
    lua_pushnil(L);
    lua_setfield(L, -2, "dump");  // functions as bytes are code, not data
  }
  lua_pop(L, 1);
}

// dofile(path) inside a data file: another data file, in a data environment of its own (a
// drive-parameter file may start from the shipped one). Nesting is bounded.
int DataDofile(lua_State* L) {
  static int depth = 0;
  const char* path = luaL_checkstring(L, 1);
  if (depth >= 16) return luaL_error(L, "dofile('%s'): data files nested deeper than 16", path);
  bool failed = false;
  ++depth;
  try {
    RunDataChunk(L, path, "data file");
  } catch (const std::exception& e) {
    lua_pushstring(L, e.what());
    failed = true;
  }
  --depth;
  if (failed) return lua_error(L);  // no C++ object lives in this frame any more
  return 1;
}

}  // namespace

void RunDataChunk(lua_State* L, const std::string& path, const std::string& what) {
  CheckReadableFile(path, what);
  // "t": text only. A precompiled chunk could break the VM's invariants.
  if (luaL_loadfilex(L, path.c_str(), "t") != LUA_OK) {
    const std::string message = lua_tostring(L, -1) ? lua_tostring(L, -1) : "cannot load";
    lua_pop(L, 1);
    throw Error(what + " " + message);
  }
  PushSandbox(L);
  lua_setupvalue(L, -2, 1);  // the chunk's _ENV
  lua_pushcfunction(L, [](lua_State* S) -> int {
    luaL_traceback(S, S, lua_tostring(S, 1), 1);
    return 1;
  });
  lua_insert(L, -2);
  const int status = lua_pcall(L, 0, 1, -2);
  lua_remove(L, -2);  // the message handler
  if (status != LUA_OK) {
    std::string message = lua_tostring(L, -1) ? lua_tostring(L, -1) : "error";
    lua_pop(L, 1);
    throw Error(what + " " + path + " (data: only math, string, table, utf8 and dofile of data are available): " +
                message);
  }
}

}  // namespace clampsim::lua
