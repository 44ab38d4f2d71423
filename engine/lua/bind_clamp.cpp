// Lua bindings of engine/clamp: OBB distances for users' own geometry experiments, and the
// batch evaluator behind scripts/thesis/obb_distance.lua (timing inside Lua would time Lua).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "clamp/mesh_simplification.h"
#include "clamp/obb.h"
#include "clamp/obb_distance.h"
#include "clamp/obb_evaluation.h"
#include "clamp/obb_tree.h"
#include "clamp/obb_tree_cache.h"
#include "geometry/mesh.h"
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
      throw Error(ctx + ": field 'n' must be an integer in [1, 1e7] (got " + FormatExact(n) + ")");
    if (!(seed >= 0) || seed != std::floor(seed))
      throw Error(ctx + ": field 'seed' must be an integer >= 0 (got " + FormatExact(seed) + ")");
    if (!(repeats >= 0 && repeats <= 1000) || repeats != std::floor(repeats))
      throw Error(ctx + ": field 'repeats' must be an integer in [0, 1000] (got " +
                  FormatExact(repeats) + ")");
    o.n = static_cast<int>(n);
    o.seed = static_cast<uint64_t>(seed);
    o.side_max = OptNumberField(L, 1, "side_max", o.side_max, ctx);
    o.offset_max = OptNumberField(L, 1, "offset_max", o.offset_max, ctx);
    if (!(o.side_max > 0) || !std::isfinite(o.side_max) || !(o.offset_max >= 0) ||
        !std::isfinite(o.offset_max)) {
      throw Error(ctx + ": fields 'side_max' (> 0) and 'offset_max' (>= 0) must be finite (got " +
                  FormatExact(o.side_max) + ", " + FormatExact(o.offset_max) + ")");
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
      SetNumberField(L, "ours_ns", t.sat_distance_ns);
      SetNumberField(L, "fcl_ns", t.fcl_distance_ns);
      SetNumberField(L, "sat_overlap_ns", t.sat_overlap_ns);
      SetNumberField(L, "fcl_collide_ns", t.fcl_collide_ns);
      SetNumberField(L, "d_max_exact_ns", t.corner_d_max_ns);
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

int IntegerField(lua_State* L, int table, const char* key, double fallback, double lo, double hi,
                 const std::string& ctx) {
  const double v = OptNumberField(L, table, key, fallback, ctx);
  if (!(v >= lo && v <= hi) || v != std::floor(v))
    throw Error(ctx + ": field '" + key + "' must be an integer in [" + FormatExact(lo) + ", " +
                FormatExact(hi) + "] (got " + FormatExact(v) + ")");
  return static_cast<int>(v);
}

// The mesh of obb_tree's table: a file (`mesh`), or a primitive as in environment parts (`box`,
// `sphere`, `cylinder`, `capsule`, centred, along z), meshed finely enough for 2 mm sampling.
geometry::TriangleMesh MeshFromSpec(lua_State* L, const std::string& ctx, std::string* name) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  if (HasField(L, 1, "mesh")) {
    *name = OptStringField(L, 1, "mesh", "", ctx);
    return geometry::LoadMesh(ResolvePath(L, *name));
  }
  if (HasField(L, 1, "box")) {
    const Eigen::Vector3d half = 0.5 * OptVectorField(L, 1, "box", 3, Eigen::Vector3d::Zero(), ctx);
    if (!(half.minCoeff() > 0.0)) throw Error(ctx + ": field 'box' needs sides > 0 m");
    *name = "box";
    return geometry::MakeBox(2 * half);
  }
  if (HasField(L, 1, "sphere")) {
    const double r = OptNumberField(L, 1, "sphere", 0.0, ctx);
    if (!(r > 0.0)) throw Error(ctx + ": field 'sphere' needs a radius > 0 m");
    *name = "sphere";
    return geometry::MakeCapsule(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), r, 48, 12);
  }
  for (const char* key : {"cylinder", "capsule"}) {
    if (!HasField(L, 1, key)) continue;
    const Eigen::Vector2d rl = OptVectorField(L, 1, key, 2, Eigen::Vector2d::Zero(), ctx);
    if (!(rl.minCoeff() > 0.0)) throw Error(ctx + ": field '" + key + "' needs {r, length} > 0");
    *name = key;
    const Eigen::Vector3d p0 = -0.5 * rl[1] * z, p1 = 0.5 * rl[1] * z;
    return std::string(key) == "capsule" ? geometry::MakeCapsule(p0, p1, rl[0], 48, 12)
                                         : geometry::MakeRoundedCylinder(p0, p1, rl[0], 0.0, 48, 1);
  }
  throw Error(ctx + ": field 'mesh' (a mesh file) or a primitive (box, sphere, cylinder, "
                    "capsule) is required");
}

// The fields obb_tree and obb_forest share: the mesh, the build parameters, the cache folder
// and whether to compare with a simplification.
struct TreeRequest {
  std::string file;
  geometry::TriangleMesh mesh;
  clamp::ObbTreeParams params;
  std::string cache_dir;
  bool hausdorff = false;
};

TreeRequest ReadTreeRequest(lua_State* L, const std::string& ctx) {
  TreeRequest q;
  q.mesh = MeshFromSpec(L, ctx, &q.file);
  clamp::ObbTreeParams& p = q.params;
  p.depth = IntegerField(L, 1, "depth", p.depth, 1, 32, ctx);
  p.r_fine = OptNumberField(L, 1, "r_fine", p.r_fine, ctx);
  p.r_coarse = OptNumberField(L, 1, "r_coarse", p.r_coarse, ctx);
  p.importance = OptNumberField(L, 1, "importance", p.importance, ctx);
  p.normal_gain = OptNumberField(L, 1, "normal_gain", p.normal_gain, ctx);
  if (OptBoolField(L, 1, "location_only", false, ctx)) p.importance = 0.0;
  p.codebook_size = IntegerField(L, 1, "codebook_size", p.codebook_size, 1, clamp::kMaxCodes, ctx);
  p.kmeans_iterations = IntegerField(L, 1, "iterations", p.kmeans_iterations, 1, 1000, ctx);
  p.seed = static_cast<std::uint64_t>(IntegerField(L, 1, "seed", 1, 0, 2147483647, ctx));
  // cache = true (default: $CLAMPSIM_CACHE_DIR or .cache/clampsim/obbtrees), false, or a folder.
  q.cache_dir = CacheDirField(L, 1, clamp::DefaultObbTreeCacheDir(), ctx);
  q.hausdorff = OptBoolField(L, 1, "hausdorff", false, ctx);
  return q;
}

// Sets depth, samples, levels, leaf_points and error of one tree in the table on top.
void SetTreeStats(lua_State* L, const clamp::ObbTree& tree) {
  const clamp::ObbTreeStats stats = clamp::CalcObbTreeStats(tree);
  lua_createtable(L, tree.depth(), 0);
  for (int i = 0; i < tree.depth(); ++i) {
    lua_createtable(L, 0, 2);
    lua_pushinteger(L, stats.nodes_per_level[i]);
    lua_setfield(L, -2, "nodes");
    SetNumberField(L, "branching_mean", i + 1 < tree.depth() ? stats.branching_mean[i] : 0.0);
    lua_rawseti(L, -2, i + 1);
  }
  lua_setfield(L, -2, "levels");
  lua_pushinteger(L, tree.depth());
  lua_setfield(L, -2, "depth");
  lua_pushinteger(L, stats.samples);
  lua_setfield(L, -2, "samples");
  lua_newtable(L);
  lua_pushinteger(L, stats.leaf_points_min);
  lua_setfield(L, -2, "min");
  SetNumberField(L, "mean", stats.leaf_points_mean);
  lua_pushinteger(L, stats.leaf_points_max);
  lua_setfield(L, -2, "max");
  lua_setfield(L, -2, "leaf_points");
  lua_newtable(L);
  SetNumberField(L, "mean", stats.error_mean);
  SetNumberField(L, "max", stats.error_max);
  lua_setfield(L, -2, "error");
}

// Sets build_ms, cached, cache_status, cache_file, cache_reason in the table on top.
void SetCacheInfo(lua_State* L, const clamp::ObbTreeCacheInfo& info) {
  SetNumberField(L, "build_ms", 1e3 * info.build_s);
  lua_pushboolean(L, info.status == "loaded");
  lua_setfield(L, -2, "cached");
  lua_pushstring(L, info.status.c_str());
  lua_setfield(L, -2, "cache_status");
  lua_pushstring(L, info.path.c_str());
  lua_setfield(L, -2, "cache_file");
  lua_pushstring(L, info.reason.c_str());
  lua_setfield(L, -2, "cache_reason");
}

// Sets `hausdorff`: the FCL-ready alternative, a 1000-face simplification, compared on the
// same samples (`samples`, the tree's or forest's fine samples, cover the whole mesh).
void SetHausdorff(lua_State* L, const TreeRequest& q,
                  const std::vector<clamp::SurfaceSample>& samples) {
  const geometry::TriangleMesh simple = clamp::SimplifyMesh(q.mesh, 1000);
  // A mesh within the face budget comes back unchanged; its r_fine sampling with the tree's
  // seed is then the tree's own samples (in another order), so they are reused rather than
  // drawn again (tens of millions of darts for the table top).
  const bool unchanged = simple.vertices == q.mesh.vertices && simple.triangles == q.mesh.triangles;
  const std::vector<clamp::SurfaceSample> simple_points =
      unchanged ? samples
                : clamp::SamplePoissonDisc(simple, q.params.r_fine, q.params.seed,
                                           q.file + " (simplified)");
  const clamp::HausdorffEstimate h = clamp::EstimateHausdorff(q.mesh, samples, simple, simple_points);
  lua_newtable(L);
  lua_pushinteger(L, static_cast<lua_Integer>(simple.triangles.size()));
  lua_setfield(L, -2, "faces");
  lua_pushinteger(L, static_cast<lua_Integer>(q.mesh.triangles.size()));
  lua_setfield(L, -2, "mesh_faces");
  SetNumberField(L, "mean", h.a_to_b_mean);
  SetNumberField(L, "max", h.max());
  SetNumberField(L, "mesh_to_simplified_max", h.a_to_b_max);
  SetNumberField(L, "simplified_to_mesh_max", h.b_to_a_max);
  lua_setfield(L, -2, "hausdorff");
}

const std::vector<std::string> kTreeKeys = {
    "mesh",        "box",           "sphere",     "cylinder", "capsule", "depth",
    "r_fine",      "r_coarse",      "importance", "normal_gain",
    "location_only", "codebook_size", "iterations", "seed",   "cache",   "hausdorff"};

// clampsim.obb_tree{mesh, depth, r_fine, r_coarse, importance, normal_gain, location_only,
// codebook_size, iterations, seed, cache, hausdorff}: builds (or loads) a mesh's OBB tree and
// returns its inspection figures (thesis Sec. 2.2.3, Figs. 3.18-3.19).
int l_obb_tree(lua_State* L) {
  return Guard(L, [L] {
    const std::string ctx = "clampsim.obb_tree";
    luaL_checktype(L, 1, LUA_TTABLE);
    CheckKeys(L, 1, kTreeKeys, ctx);
    const TreeRequest q = ReadTreeRequest(L, ctx);
    clamp::ObbTreeCacheInfo info;
    const clamp::ObbTree tree =
        clamp::LoadOrBuildObbTree(q.mesh, q.params, q.file, q.cache_dir, &info);
    lua_newtable(L);
    SetTreeStats(L, tree);
    SetCacheInfo(L, info);
    if (q.hausdorff) SetHausdorff(L, q, tree.samples);
    return 1;
  });
}

// clampsim.obb_forest{max_samples, <obb_tree's fields>}: the pre-partition of a large part into
// trees of at most max_samples fine samples each (thesis Sec. 2.2.3), cached as one file.
// Returns {trees = {<obb_tree's figures per tree>}, count, samples, leaves, depth,
// error = {mean, max} over all samples, build_ms, cached, cache_status, cache_file,
// cache_reason, hausdorff}.
int l_obb_forest(lua_State* L) {
  return Guard(L, [L] {
    const std::string ctx = "clampsim.obb_forest";
    luaL_checktype(L, 1, LUA_TTABLE);
    std::vector<std::string> keys = kTreeKeys;
    keys.push_back("max_samples");
    CheckKeys(L, 1, keys, ctx);
    if (!HasField(L, 1, "max_samples")) throw Error(ctx + ": field 'max_samples' is required");
    const int max_samples = IntegerField(L, 1, "max_samples", 0, 1, 2147483647, ctx);
    const TreeRequest q = ReadTreeRequest(L, ctx);
    clamp::ObbTreeCacheInfo info;
    const std::vector<clamp::ObbTree> trees =
        clamp::LoadOrBuildObbForest(q.mesh, q.params, max_samples, q.file, q.cache_dir, &info);
    lua_newtable(L);
    lua_createtable(L, static_cast<int>(trees.size()), 0);
    std::vector<clamp::SurfaceSample> all;
    double error_sum = 0, error_max = 0;
    int leaves = 0;
    for (std::size_t k = 0; k < trees.size(); ++k) {
      lua_newtable(L);
      SetTreeStats(L, trees[k]);
      lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
      const clamp::ObbTreeStats stats = clamp::CalcObbTreeStats(trees[k]);
      error_sum += stats.error_mean * stats.samples;
      error_max = std::max(error_max, stats.error_max);
      leaves += stats.nodes_per_level.back();
      all.insert(all.end(), trees[k].samples.begin(), trees[k].samples.end());
    }
    lua_setfield(L, -2, "trees");
    lua_pushinteger(L, static_cast<lua_Integer>(trees.size()));
    lua_setfield(L, -2, "count");
    lua_pushinteger(L, static_cast<lua_Integer>(all.size()));
    lua_setfield(L, -2, "samples");
    lua_pushinteger(L, leaves);
    lua_setfield(L, -2, "leaves");
    lua_pushinteger(L, q.params.depth);
    lua_setfield(L, -2, "depth");
    lua_newtable(L);
    SetNumberField(L, "mean", error_sum / static_cast<double>(all.size()));
    SetNumberField(L, "max", error_max);
    lua_setfield(L, -2, "error");
    SetCacheInfo(L, info);
    if (q.hausdorff) SetHausdorff(L, q, all);
    return 1;
  });
}

}  // namespace

void RegisterClamp(lua_State* L) {
  static const luaL_Reg functions[] = {{"obb_distance", l_obb_distance},
                                       {"obb_distance_exact", l_obb_distance_exact},
                                       {"obb_overlap", l_obb_overlap},
                                       {"obb_random_pairs", l_obb_random_pairs},
                                       {"obb_tree", l_obb_tree},
                                       {"obb_forest", l_obb_forest},
                                       {nullptr, nullptr}};
  luaL_setfuncs(L, functions, 0);
}

}  // namespace clampsim::lua
