#include "batch/sweep.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <memory>

#include <lua.hpp>

#include "common/error.h"
#include "lua/data_chunk.h"
#include "common/format.h"

namespace clampsim::batch {
namespace {

namespace fs = std::filesystem;

// A parameter value as `--set` takes it: numbers in shortest round-trip form.
std::string ValueText(lua_State* L, int index, const std::string& where) {
  switch (lua_type(L, index)) {
    case LUA_TBOOLEAN: return lua_toboolean(L, index) ? "true" : "false";
    case LUA_TSTRING: return lua_tostring(L, index);
    case LUA_TNUMBER: {
      if (lua_isinteger(L, index)) return std::to_string(lua_tointeger(L, index));
      const double v = lua_tonumber(L, index);
      // Checked before any run: "nan" would reach every run as text.
      if (!std::isfinite(v)) throw Error(where + " = " + FormatExact(v) + ": not a finite number");
      return FormatExact(v);
    }
    default:
      throw Error(where + ": expected a number, string or boolean, got " +
                  luaL_typename(L, index));
  }
}

// A table of name = value at `index` into `out`.
void ReadAssignments(lua_State* L, int index, const std::string& where,
                     std::map<std::string, std::string>* out) {
  index = lua_absindex(L, index);
  if (!lua_istable(L, index)) throw Error(where + ": expected a table of name = value");
  lua_pushnil(L);
  while (lua_next(L, index) != 0) {
    if (lua_type(L, -2) != LUA_TSTRING)
      throw Error(where + ": parameter names must be strings");
    const std::string name = lua_tostring(L, -2);
    (*out)[name] = ValueText(L, -1, where + "." + name);
    lua_pop(L, 1);
  }
}

std::string ResolveScript(const std::string& script, const std::string& sweep_file) {
  if (fs::exists(script)) return script;
  const fs::path next_to = fs::path(sweep_file).parent_path() / script;
  if (!fs::path(script).is_absolute() && fs::exists(next_to)) return next_to.string();
  throw Error("sweep " + sweep_file + ": script '" + script +
              "' not found (looked in the current folder and next to the sweep file)");
}

}  // namespace

Sweep LoadSweep(const std::string& path) {
  if (!fs::is_regular_file(path)) throw Error("sweep file '" + path + "' not found");
  std::unique_ptr<lua_State, void (*)(lua_State*)> state(luaL_newstate(), lua_close);
  lua_State* L = state.get();
  luaL_openlibs(L);
  lua::RunDataChunk(L, path, "sweep");
  if (!lua_istable(L, -1)) throw Error("sweep " + path + ": the file must return a table");
  const int t = lua_gettop(L);
  for (lua_pushnil(L); lua_next(L, t) != 0; lua_pop(L, 1)) {
    const std::string key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "?";
    if (key != "script" && key != "grid" && key != "list" && key != "set" && key != "name")
      throw Error("sweep " + path + ": unknown field '" + key +
                  "' (known: script, grid, list, set, name)");
  }
  Sweep sweep;
  sweep.file = path;
  lua_getfield(L, t, "script");
  if (lua_type(L, -1) != LUA_TSTRING) throw Error("sweep " + path + ": 'script' must name a Lua script");
  sweep.script = ResolveScript(lua_tostring(L, -1), path);
  lua_pop(L, 1);
  lua_getfield(L, t, "name");
  sweep.name = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : fs::path(path).stem().string();
  lua_pop(L, 1);
  std::map<std::string, std::string> fixed;
  lua_getfield(L, t, "set");
  if (!lua_isnil(L, -1)) ReadAssignments(L, -1, "sweep " + path + ": set", &fixed);
  lua_pop(L, 1);

  std::vector<std::map<std::string, std::string>> combos;
  lua_getfield(L, t, "grid");
  lua_getfield(L, t, "list");
  const bool has_grid = !lua_isnil(L, -2), has_list = !lua_isnil(L, -1);
  if (has_grid == has_list) throw Error("sweep " + path + ": give exactly one of 'grid' and 'list'");
  if (has_grid) {
    if (!lua_istable(L, -2)) throw Error("sweep " + path + ": 'grid' must be a table");
    std::map<std::string, std::vector<std::string>> axes;  // sorted by name
    for (lua_pushnil(L); lua_next(L, -3) != 0; lua_pop(L, 1)) {
      if (lua_type(L, -2) != LUA_TSTRING) throw Error("sweep " + path + ": grid names must be strings");
      const std::string name = lua_tostring(L, -2);
      const std::string where = "sweep " + path + ": grid." + name;
      if (!lua_istable(L, -1) || lua_rawlen(L, -1) == 0)
        throw Error(where + ": expected a non-empty array of values");
      std::vector<std::string>& values = axes[name];
      for (lua_Integer i = 1; i <= static_cast<lua_Integer>(lua_rawlen(L, -1)); ++i) {
        lua_rawgeti(L, -1, i);
        values.push_back(ValueText(L, -1, where + "[" + std::to_string(i) + "]"));
        lua_pop(L, 1);
      }
    }
    if (axes.empty()) throw Error("sweep " + path + ": 'grid' is empty");
    combos.push_back({});
    for (const auto& [name, values] : axes) {  // the last name varies fastest
      std::vector<std::map<std::string, std::string>> next;
      for (const auto& c : combos) {
        for (const std::string& v : values) {
          next.push_back(c);
          next.back()[name] = v;
        }
      }
      combos = std::move(next);
    }
  } else {
    if (!lua_istable(L, -1) || lua_rawlen(L, -1) == 0)
      throw Error("sweep " + path + ": 'list' must be a non-empty array of tables");
    for (lua_Integer i = 1; i <= static_cast<lua_Integer>(lua_rawlen(L, -1)); ++i) {
      lua_rawgeti(L, -1, i);
      combos.emplace_back();
      ReadAssignments(L, -1, "sweep " + path + ": list[" + std::to_string(i) + "]", &combos.back());
      lua_pop(L, 1);
    }
  }
  lua_pop(L, 2);

  const int width = std::max<int>(4, static_cast<int>(std::to_string(combos.size()).size()));
  for (size_t i = 0; i < combos.size(); ++i) {
    RunSpec run;
    std::string id = std::to_string(i + 1);
    run.id = std::string(width - id.size(), '0') + id;
    run.parameters = fixed;
    for (const auto& [name, value] : combos[i]) {
      if (std::find(sweep.swept.begin(), sweep.swept.end(), name) == sweep.swept.end())
        sweep.swept.push_back(name);
      if (fixed.count(name))
        throw Error("sweep " + path + ": '" + name + "' is both fixed (set) and swept");
      run.parameters[name] = value;
    }
    sweep.runs.push_back(std::move(run));
  }
  std::sort(sweep.swept.begin(), sweep.swept.end());
  return sweep;
}

std::vector<std::string> UnreadParameters(const Sweep& sweep) {
  // The script's text and that of the Lua files it names (a regression script dofile()s its
  // experiment), one level deep.
  auto read = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  };
  std::string text = read(sweep.script);
  const fs::path dir = fs::path(sweep.script).parent_path();
  std::vector<std::string> named;
  for (size_t at = text.find(".lua"); at != std::string::npos; at = text.find(".lua", at + 4)) {
    const size_t end = at + 4;
    if (end >= text.size() || (text[end] != '"' && text[end] != '\'')) continue;
    const size_t start = text.find_last_of("\"'", at);
    if (start == std::string::npos || text[start] != text[end]) continue;
    named.push_back(text.substr(start + 1, end - start - 1));
  }
  for (const std::string& name : named) {
    for (const fs::path& p : {fs::path(name), dir / name, dir.parent_path() / name}) {
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) {
        text += read(p);
        break;
      }
    }
  }
  const std::set<std::string> options = {"dt", "duration", "seed", "accuracy", "max_step",
                                         "integrator"};
  std::vector<std::string> unread;
  for (const std::string& name : sweep.swept) {
    if (options.count(name)) continue;
    if (text.find("\"" + name + "\"") == std::string::npos &&
        text.find("'" + name + "'") == std::string::npos)
      unread.push_back(name);
  }
  return unread;
}

std::vector<RunSpec> Shard(const std::vector<RunSpec>& runs, int k, int n) {
  if (n < 1 || k < 1 || k > n)
    throw Error("--shard " + std::to_string(k) + "/" + std::to_string(n) + ": need 1 <= K <= N");
  std::vector<RunSpec> out;
  for (size_t i = 0; i < runs.size(); ++i)
    if (static_cast<int>(i % n) == k - 1) out.push_back(runs[i]);
  return out;
}

std::pair<int, int> ParseShard(const std::string& text) {
  int k = 0, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 1 || k > n)
    throw Error("--shard '" + text + "': expected K/N with 1 <= K <= N (e.g. 2/4)");
  return {k, n};
}

std::string RunKey(const std::string& script_bytes,
                   const std::map<std::string, std::string>& parameters) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  auto add = [&h](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // separator, so "ab" + "c" differs from "a" + "bc"
    h *= 1099511628211ull;
  };
  add(script_bytes);
  for (const auto& [name, value] : parameters) add(name + "=" + value);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace clampsim::batch
