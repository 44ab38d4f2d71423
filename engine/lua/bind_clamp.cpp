// Lua bindings of engine/clamp: OBB distances for users' own geometry experiments, and the
// batch evaluator behind scripts/thesis/obb_distance.lua (timing inside Lua would time Lua).
#include <cmath>

#include "clamp/obb.h"
#include "clamp/obb_distance.h"
#include "clamp/obb_evaluation.h"
#include "lua/bindings.h"
#include "lua/lua_util.h"

namespace clampsim::lua {
namespace {

// {center = {x, y, z}, rotation = {r11, ..., r33} (row-major, box -> world), half = {hx, hy, hz}}
clamp::Obb ToObb(lua_State* L, int index, const std::string& context) {
  if (!lua_istable(L, index)) {
    throw Error(context + ": expected a box {center = {x, y, z}, rotation = {r11, ..., r33}, "
                          "half = {hx, hy, hz}}, got " + luaL_typename(L, index));
  }
  CheckKeys(L, index, {"center", "rotation", "half"}, context);
  for (const char* key : {"center", "half"})
    if (!HasField(L, index, key)) throw Error(context + ": field '" + key + "' is required");
  clamp::Obb box;
  box.p_WBo = OptVectorField(L, index, "center", 3, Eigen::Vector3d::Zero(), context);
  box.half = OptVectorField(L, index, "half", 3, Eigen::Vector3d::Zero(), context);
  const Eigen::VectorXd r =
      OptVectorField(L, index, "rotation", 9, Eigen::Matrix<double, 9, 1>::Zero(), context);
  if (HasField(L, index, "rotation")) {
    for (int row = 0; row < 3; ++row)
      for (int col = 0; col < 3; ++col) box.R_WB(row, col) = r(3 * row + col);
  }
  clamp::CheckObb(box, context);
  // Within the tolerance, snap to the nearest rotation so the distance identities hold.
  box.R_WB = clamp::Orthonormalized(box.R_WB);
  return box;
}

clamp::SatAxisSystems ToSystems(lua_State* L, int index, const std::string& context) {
  if (lua_isnoneornil(L, index)) return clamp::SatAxisSystems::kBest;
  luaL_checktype(L, index, LUA_TTABLE);
  CheckKeys(L, index, {"systems"}, context);
  const std::string systems = OptStringField(L, index, "systems", "best", context);
  if (systems == "best") return clamp::SatAxisSystems::kBest;
  if (systems == "thesis") return clamp::SatAxisSystems::kThesis;
  throw Error(context + ": field 'systems' = '" + systems + "': expected 'best' or 'thesis'");
}

void PushDistance(lua_State* L, const clamp::ObbDistance& d) {
  lua_pushnumber(L, d.d_min);
  lua_pushnumber(L, d.d_max);
  lua_pushboolean(L, d.overlap);
}

// clampsim.obb_distance(a, b [, {systems = "best" | "thesis"}]) -> d_min, d_max, overlap
int l_obb_distance(lua_State* L) {
  return Guard(L, [L] {
    const std::string ctx = "clampsim.obb_distance";
    const clamp::Obb a = ToObb(L, 1, ctx + ": box a (argument 1)");
    const clamp::Obb b = ToObb(L, 2, ctx + ": box b (argument 2)");
    PushDistance(L, clamp::CalcObbDistanceSat(a, b, ToSystems(L, 3, ctx)));
    return 3;
  });
}

// clampsim.obb_distance_exact(a, b) -> d_min, d_max, overlap (FCL GJK, corner enumeration)
int l_obb_distance_exact(lua_State* L) {
  return Guard(L, [L] {
    const std::string ctx = "clampsim.obb_distance_exact";
    const clamp::Obb a = ToObb(L, 1, ctx + ": box a (argument 1)");
    const clamp::Obb b = ToObb(L, 2, ctx + ": box b (argument 2)");
    PushDistance(L, clamp::CalcObbDistanceExact(a, b));
    return 3;
  });
}

// clampsim.obb_overlap(a, b) -> boolean (15-axis SAT)
int l_obb_overlap(lua_State* L) {
  return Guard(L, [L] {
    const std::string ctx = "clampsim.obb_overlap";
    const clamp::Obb a = ToObb(L, 1, ctx + ": box a (argument 1)");
    const clamp::Obb b = ToObb(L, 2, ctx + ": box b (argument 2)");
    lua_pushboolean(L, clamp::CalcObbOverlap(a, b));
    return 1;
  });
}

void PushStats(lua_State* L, const clamp::ErrorStats& s) {
  lua_createtable(L, 0, 4);
  lua_pushinteger(L, s.n);
  lua_setfield(L, -2, "n");
  lua_pushnumber(L, s.e_max);
  lua_setfield(L, -2, "e_max");
  lua_pushnumber(L, s.e_mean);
  lua_setfield(L, -2, "e_mean");
  lua_pushnumber(L, s.e_std);
  lua_setfield(L, -2, "e_std");
}

void SetNumber(lua_State* L, const char* key, double v) {
  lua_pushnumber(L, v);
  lua_setfield(L, -2, key);
}

// clampsim.obb_random_pairs{n, seed, side_max, offset_max, repeats, samples}: the thesis'
// evaluation (Sec. 3.1.1) run in C++; returns the error statistics and the timings.
int l_obb_random_pairs(lua_State* L) {
  return Guard(L, [L] {
    const std::string ctx = "clampsim.obb_random_pairs";
    if (lua_isnoneornil(L, 1)) lua_newtable(L);
    luaL_checktype(L, 1, LUA_TTABLE);
    CheckKeys(L, 1, {"n", "seed", "side_max", "offset_max", "repeats", "samples"}, ctx);
    clamp::RandomObbPairsOptions o;
    const double n = OptNumberField(L, 1, "n", o.n, ctx);
    const double seed = OptNumberField(L, 1, "seed", 1, ctx);
    const double repeats = OptNumberField(L, 1, "repeats", 5, ctx);
    if (!(n >= 1 && n <= 1e7) || n != std::floor(n))
      throw Error(ctx + ": field 'n' must be an integer in [1, 1e7] (got " + FormatNumber(n) + ")");
    if (!(seed >= 0) || seed != std::floor(seed))
      throw Error(ctx + ": field 'seed' must be an integer >= 0 (got " + FormatNumber(seed) + ")");
    if (!(repeats >= 0 && repeats <= 1000) || repeats != std::floor(repeats))
      throw Error(ctx + ": field 'repeats' must be an integer in [0, 1000] (got " +
                  FormatNumber(repeats) + ")");
    o.n = static_cast<int>(n);
    o.seed = static_cast<uint64_t>(seed);
    o.side_max = OptNumberField(L, 1, "side_max", o.side_max, ctx);
    o.offset_max = OptNumberField(L, 1, "offset_max", o.offset_max, ctx);
    if (!(o.side_max > 0) || !std::isfinite(o.side_max) || !(o.offset_max >= 0) ||
        !std::isfinite(o.offset_max)) {
      throw Error(ctx + ": fields 'side_max' (> 0) and 'offset_max' (>= 0) must be finite (got " +
                  FormatNumber(o.side_max) + ", " + FormatNumber(o.offset_max) + ")");
    }
    const bool samples = OptBoolField(L, 1, "samples", false, ctx);

    const std::vector<clamp::ObbPair> pairs = clamp::MakeRandomObbPairs(o);
    const clamp::ObbAccuracy best = clamp::EvaluateObbAccuracy(pairs, clamp::SatAxisSystems::kBest);
    const clamp::ObbAccuracy thesis =
        clamp::EvaluateObbAccuracy(pairs, clamp::SatAxisSystems::kThesis);
    lua_newtable(L);
    lua_pushinteger(L, o.n);
    lua_setfield(L, -2, "pairs");
    lua_pushinteger(L, best.colliding);
    lua_setfield(L, -2, "colliding");
    lua_pushinteger(L, best.overlap_mismatches);
    lua_setfield(L, -2, "overlap_mismatches");
    PushStats(L, best.d_min_approx);
    lua_setfield(L, -2, "d_min_approx");
    PushStats(L, best.d_max_approx);
    lua_setfield(L, -2, "d_max_approx");
    PushStats(L, best.d_max_adhoc);
    lua_setfield(L, -2, "d_max_adhoc");
    lua_newtable(L);  // Algorithm 3 with the single published axis system
    PushStats(L, thesis.d_min_approx);
    lua_setfield(L, -2, "d_min_approx");
    PushStats(L, thesis.d_max_approx);
    lua_setfield(L, -2, "d_max_approx");
    lua_setfield(L, -2, "thesis_systems");
    if (repeats > 0) {
      const clamp::ObbTimings t = clamp::TimeObbDistances(pairs, static_cast<int>(repeats));
      lua_newtable(L);
      SetNumber(L, "ours_ns", t.sat_distance_ns);
      SetNumber(L, "fcl_ns", t.fcl_distance_ns);
      SetNumber(L, "sat_overlap_ns", t.sat_overlap_ns);
      SetNumber(L, "fcl_collide_ns", t.fcl_collide_ns);
      SetNumber(L, "d_max_exact_ns", t.corner_d_max_ns);
      lua_pushinteger(L, t.repeats);
      lua_setfield(L, -2, "repeats");
      lua_setfield(L, -2, "timing");
    }
    if (samples) {
      // One row per pair: d_min exact, d~min, d_max exact, d~max, ad-hoc d_max, colliding (0/1).
      lua_createtable(L, o.n, 0);
      for (int k = 0; k < o.n; ++k) {
        const clamp::ObbPairSample& s = best.samples[k];
        Eigen::VectorXd row(6);
        row << s.d_min_exact, s.d_min_approx, s.d_max_exact, s.d_max_approx, s.d_max_adhoc,
            s.overlap_exact ? 1 : 0;
        PushVector(L, row);
        lua_rawseti(L, -2, k + 1);
      }
      lua_setfield(L, -2, "samples");
    }
    return 1;
  });
}

}  // namespace

void RegisterClamp(lua_State* L) {
  static const luaL_Reg functions[] = {{"obb_distance", l_obb_distance},
                                       {"obb_distance_exact", l_obb_distance_exact},
                                       {"obb_overlap", l_obb_overlap},
                                       {"obb_random_pairs", l_obb_random_pairs},
                                       {nullptr, nullptr}};
  luaL_setfuncs(L, functions, 0);
}

}  // namespace clampsim::lua
