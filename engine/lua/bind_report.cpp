// sim:iso_report(): the ISO/TS 15066 verdict of the run so far, as summary.json holds it;
// sim:result(key): a recorded figure, for the checks of regression scripts.
#include <cmath>

#include <nlohmann/json.hpp>

#include "lua/bindings.h"
#include "lua/lua_util.h"
#include "report/iso_ts_15066.h"

namespace clampsim::lua {
namespace {

// JSON => Lua: objects become tables with the same keys, arrays 1-based arrays, null nil.
void PushJson(lua_State* L, const nlohmann::ordered_json& j) {
  if (j.is_object()) {
    lua_createtable(L, 0, static_cast<int>(j.size()));
    for (const auto& [key, value] : j.items()) {
      PushJson(L, value);
      lua_setfield(L, -2, key.c_str());
    }
  } else if (j.is_array()) {
    lua_createtable(L, static_cast<int>(j.size()), 0);
    for (size_t i = 0; i < j.size(); ++i) {
      PushJson(L, j[i]);
      lua_rawseti(L, -2, static_cast<lua_Integer>(i) + 1);
    }
  } else if (j.is_boolean()) {
    lua_pushboolean(L, j.get<bool>());
  } else if (j.is_number()) {
    lua_pushnumber(L, j.get<double>());
  } else if (j.is_string()) {
    lua_pushstring(L, j.get<std::string>().c_str());
  } else {
    lua_pushnil(L);
  }
}

int l_iso_report(lua_State* L) {
  return Guard(L, [L] {
    PushJson(L, report::ToJson(CheckSim(L, 1)->iso_report()));
    return 1;
  });
}

// sim:result(key): a figure recorded with sim:record, or nil.
int l_result(lua_State* L) {
  return Guard(L, [L] {
    const std::string key = luaL_checkstring(L, 2);
    const auto& results = CheckSim(L, 1)->results();
    auto it = results.find(key);
    if (it == results.end() || std::isnan(it->second))  // not recorded, or "never"
      lua_pushnil(L);
    else
      lua_pushnumber(L, it->second);
    return 1;
  });
}

}  // namespace

void RegisterReport(lua_State* L) {
  luaL_getmetatable(L, kSimType);
  lua_getfield(L, -1, "__index");
  lua_pushcfunction(L, l_iso_report);
  lua_setfield(L, -2, "iso_report");
  lua_pushcfunction(L, l_result);
  lua_setfield(L, -2, "result");
  lua_pop(L, 2);
}

}  // namespace clampsim::lua
