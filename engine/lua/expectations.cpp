// clampsim.expect_*: assertions of a scripted regression test. A failed expectation does not
// stop the script: the run goes on, its logs and summary are written, and the command
// (`clampsim test` or `clampsim run`) reports every failure and exits non-zero.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/format.h"
#include "lua/bindings.h"
#include "lua/lua_util.h"

namespace clampsim::lua {

namespace {
std::string Num(double v) { return FormatExact(v); }
}  // namespace

std::string Expectation::Describe() const {
  std::ostringstream s;
  s << "expect_" << kind << " " << name << ": ";
  const std::string v = Num(value), b = Num(bound);
  if (kind == "le") {
    s << v << (pass ? " <= " : " > ") << "bound " << b;
  } else if (kind == "ge") {
    s << v << (pass ? " >= " : " < ") << "bound " << b;
  } else if (kind == "near") {
    s << v << " vs " << b << ", |diff| " << Num(std::abs(value - bound))
      << (pass ? " <= " : " > ") << "tolerance " << Num(tolerance);
  } else if (kind == "before") {
    s << "t_a = " << v << (pass ? " < " : " is not before ") << "t_b = " << b;
  } else {
    s << (pass ? "true" : "false");
  }
  if (!where.empty()) s << " (" << where << ")";
  return s.str();
}

namespace {

// Records one expectation; returns whether it holds (also to the script).
int Record(lua_State* L, Expectation e) {
  luaL_where(L, 1);
  e.where = lua_tostring(L, -1);
  lua_pop(L, 1);
  while (!e.where.empty() && (e.where.back() == ':' || e.where.back() == ' '))
    e.where.pop_back();
  if (const std::string* path = ScriptPath(L)) e.where = RestoreChunkName(e.where, *path);
  GetContext(L).expectations.push_back(e);
  lua_pushboolean(L, e.pass);
  return 1;
}

// A value to check: a number; nil (never set) and NaN fail every comparison.
double CheckValue(lua_State* L, int index, const char* fn) {
  if (lua_isnoneornil(L, index)) return std::nan("");
  if (!lua_isnumber(L, index))
    luaL_error(L, "clampsim.%s: argument %d must be a number, got %s", fn, index,
               luaL_typename(L, index));
  return lua_tonumber(L, index);
}

int l_expect_le(lua_State* L) {
  Expectation e;
  e.kind = "le";
  e.name = luaL_checkstring(L, 1);
  e.value = CheckValue(L, 2, "expect_le");
  e.bound = luaL_checknumber(L, 3);
  e.pass = e.value <= e.bound;
  return Record(L, e);
}

int l_expect_ge(lua_State* L) {
  Expectation e;
  e.kind = "ge";
  e.name = luaL_checkstring(L, 1);
  e.value = CheckValue(L, 2, "expect_ge");
  e.bound = luaL_checknumber(L, 3);
  e.pass = e.value >= e.bound;
  return Record(L, e);
}

int l_expect_near(lua_State* L) {
  Expectation e;
  e.kind = "near";
  e.name = luaL_checkstring(L, 1);
  e.value = CheckValue(L, 2, "expect_near");
  e.bound = luaL_checknumber(L, 3);
  e.tolerance = luaL_checknumber(L, 4);
  if (!(e.tolerance >= 0)) luaL_error(L, "clampsim.expect_near: tolerance must be >= 0");
  e.pass = std::abs(e.value - e.bound) <= e.tolerance;
  return Record(L, e);
}

// expect_before(name, t_a, t_b): event a happened strictly before event b. An event that
// never happened is nil: a missing t_a fails, a missing t_b (b never came) passes.
int l_expect_before(lua_State* L) {
  Expectation e;
  e.kind = "before";
  e.name = luaL_checkstring(L, 1);
  e.value = CheckValue(L, 2, "expect_before");
  e.bound = lua_isnoneornil(L, 3) ? INFINITY : luaL_checknumber(L, 3);
  e.pass = e.value < e.bound;
  return Record(L, e);
}

int l_expect_true(lua_State* L) {
  Expectation e;
  e.kind = "true";
  e.name = luaL_checkstring(L, 1);
  e.pass = lua_toboolean(L, 2);
  e.value = e.pass ? 1 : 0;
  return Record(L, e);
}

}  // namespace

void RegisterExpectations(lua_State* L) {
  static const luaL_Reg functions[] = {{"expect_le", l_expect_le},
                                       {"expect_ge", l_expect_ge},
                                       {"expect_near", l_expect_near},
                                       {"expect_before", l_expect_before},
                                       {"expect_true", l_expect_true},
                                       {nullptr, nullptr}};
  luaL_setfuncs(L, functions, 0);
}

}  // namespace clampsim::lua
