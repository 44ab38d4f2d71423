#include "cli/obbtree_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "clamp/obb_tree_cache.h"
#include "common/data_path.h"
#include "common/error.h"
#include "geometry/mesh.h"

namespace clampsim::cli {
namespace {

geometry::TriangleMesh LoadInspectedMesh(const std::string& spec) {
  if (spec.rfind("box:", 0) == 0) {
    std::stringstream in(spec.substr(4));
    Eigen::Vector3d size;
    char comma1 = 0, comma2 = 0;
    in >> size.x() >> comma1 >> size.y() >> comma2 >> size.z();
    if (!in || comma1 != ',' || comma2 != ',' || !in.eof() || !(size.minCoeff() > 0))
      throw Error("obbtree: '" + spec + "': expected box:LX,LY,LZ with sides > 0 m");
    return geometry::MakeBox(size);
  }
  const std::filesystem::path path(FindDataFile(spec));
  if (!std::filesystem::exists(path)) throw Error("obbtree: mesh '" + spec + "' not found");
  return geometry::LoadMesh(path.string());
}

nlohmann::json TreeJson(const clamp::ObbTreeStats& s) {
  nlohmann::json levels = nlohmann::json::array();
  for (std::size_t i = 0; i < s.nodes_per_level.size(); ++i)
    levels.push_back({{"nodes", s.nodes_per_level[i]},
                      {"branching_mean", i < s.branching_mean.size() ? s.branching_mean[i] : 0.0}});
  return {{"depth", s.nodes_per_level.size()},
          {"samples", s.samples},
          {"levels", levels},
          {"leaf_points",
           {{"min", s.leaf_points_min}, {"mean", s.leaf_points_mean}, {"max", s.leaf_points_max}}},
          {"error", {{"mean", s.error_mean}, {"max", s.error_max}}}};
}

void PrintTree(const std::string& title, const clamp::ObbTreeStats& s) {
  std::printf("%s: %d samples, %zu levels\n", title.c_str(), s.samples, s.nodes_per_level.size());
  std::printf("  %5s %8s %10s\n", "level", "nodes", "branching");
  for (std::size_t i = 0; i < s.nodes_per_level.size(); ++i) {
    if (i < s.branching_mean.size())
      std::printf("  %5zu %8d %10.2f\n", i + 1, s.nodes_per_level[i], s.branching_mean[i]);
    else
      std::printf("  %5zu %8d %10s\n", i + 1, s.nodes_per_level[i], "(leaves)");
  }
  std::printf("  points per leaf: min %d, mean %.1f, max %d\n", s.leaf_points_min,
              s.leaf_points_mean, s.leaf_points_max);
  std::printf("  sample to leaf OBB surface: mean %.4f mm, max %.4f mm\n", 1e3 * s.error_mean,
              1e3 * s.error_max);
}

}  // namespace

int RunObbTreeCommand(const ObbTreeCommandOptions& options) {
  if (options.max_samples < 0)
    throw Error("obbtree: --max-samples must be >= 0 (0: one tree), got " +
                std::to_string(options.max_samples));
  const geometry::TriangleMesh mesh = LoadInspectedMesh(options.mesh);
  clamp::ObbTreeCacheInfo info;
  std::vector<clamp::ObbTree> trees;
  if (options.max_samples == 0)
    trees.push_back(clamp::LoadOrBuildObbTree(mesh, options.params, options.mesh,
                                              options.cache_dir, &info));
  else
    trees = clamp::LoadOrBuildObbForest(mesh, options.params, options.max_samples, options.mesh,
                                        options.cache_dir, &info);
  std::vector<clamp::ObbTreeStats> stats;
  int samples = 0;
  double error_sum = 0, error_max = 0;
  for (const clamp::ObbTree& tree : trees) {
    stats.push_back(clamp::CalcObbTreeStats(tree));
    samples += stats.back().samples;
    error_sum += stats.back().error_mean * stats.back().samples;
    error_max = std::max(error_max, stats.back().error_max);
  }
  const clamp::ObbTreeParams& p = options.params;
  if (options.json) {
    nlohmann::json out = {
        {"mesh", options.mesh},
        {"params", {{"depth", p.depth}, {"r_fine", p.r_fine}, {"r_coarse", p.r_coarse},
                    {"importance", p.importance}, {"normal_gain", p.normal_gain},
                    {"codebook_size", p.codebook_size}, {"iterations", p.kmeans_iterations},
                    {"seed", p.seed}, {"max_samples", options.max_samples}}},
        {"samples", samples},
        {"error", {{"mean", error_sum / samples}, {"max", error_max}}},
        {"cache", {{"status", info.status}, {"file", info.path}, {"reason", info.reason},
                   {"ms", 1e3 * info.build_s}}}};
    if (options.max_samples == 0) {
      out["tree"] = TreeJson(stats[0]);
    } else {
      out["trees"] = nlohmann::json::array();
      for (const clamp::ObbTreeStats& s : stats) out["trees"].push_back(TreeJson(s));
    }
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("OBB %s of %s: depth %d, r_fine %g m, r_coarse %g m, importance %g m%s\n",
              options.max_samples == 0 ? "tree" : "forest", options.mesh.c_str(), p.depth,
              p.r_fine, p.r_coarse, p.importance, p.importance == 0 ? " (location only)" : "");
  if (options.max_samples == 0) {
    PrintTree("tree", stats[0]);
  } else {
    std::printf("%zu trees of at most %d samples, %d samples in all; sample to leaf OBB surface "
                "mean %.4f mm, max %.4f mm\n",
                trees.size(), options.max_samples, samples, 1e3 * error_sum / samples,
                1e3 * error_max);
    for (std::size_t k = 0; k < stats.size(); ++k)
      PrintTree("tree " + std::to_string(k + 1), stats[k]);
  }
  std::printf("cache: %s%s%s (%.1f ms)%s%s\n", info.status.c_str(),
              info.path.empty() ? "" : " ", info.path.c_str(), 1e3 * info.build_s,
              info.reason.empty() ? "" : ", rejected file: ", info.reason.c_str());
  return 0;
}

}  // namespace clampsim::cli
