// `clampsim bench obbtree`: OBB-tree build from scratch (thesis Sec. 2.2.3, default 2 mm / 8 mm
// sampling, depth 9) for the Panda links and the environment parts of
// environments/thesis_shapes.lua that fit one tree, and the load of all of them from the disk
// cache, in a fresh temporary cache folder.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cli/bench.h"
#include "clamp/obb_tree.h"
#include "clamp/obb_tree_cache.h"
#include "common/error.h"
#include "geometry/mesh.h"
#include "geometry/panda_meshes.h"

namespace clampsim::cli {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int RunObbTreeBenchmark() {
  std::vector<std::pair<std::string, geometry::TriangleMesh>> meshes;
  for (int i = 0; i < geometry::kPandaLinkCount; ++i)
    meshes.emplace_back(geometry::PandaMeshFileName(i), geometry::MakePandaLinkMesh(i));
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  meshes.emplace_back("box_a", geometry::MakeBox({0.15, 0.15, 0.3}));
  meshes.emplace_back("box_b", geometry::MakeBox({0.3, 0.1, 0.12}));
  meshes.emplace_back("cylinder",
                      geometry::MakeRoundedCylinder(-0.2 * z, 0.2 * z, 0.06, 0.0, 48, 1));
  meshes.emplace_back("sphere", geometry::MakeCapsule(Eigen::Vector3d::Zero(),
                                                      Eigen::Vector3d::Zero(), 0.08, 48, 12));
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "clampsim_bench_obbtree";
  std::filesystem::remove_all(dir);
  const clamp::ObbTreeParams params;  // thesis defaults

  std::printf("benchmark obbtree: depth %d, r_fine %g m, r_coarse %g m, cache in %s\n\n",
              params.depth, params.r_fine, params.r_coarse, dir.string().c_str());
  std::printf("%-16s %8s %8s %10s\n", "mesh", "samples", "leaves", "build s");
  double build_links = 0.0, build_all = 0.0;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    clamp::ObbTreeCacheInfo info;
    const clamp::ObbTree tree = clamp::LoadOrBuildObbTree(meshes[m].second, params,
                                                          meshes[m].first, dir.string(), &info);
    if (info.status != "built") throw Error("bench obbtree: expected a fresh build");
    std::printf("%-16s %8zu %8zu %10.3f\n", meshes[m].first.c_str(), tree.samples.size(),
                tree.levels.back().size(), info.build_s);
    build_all += info.build_s;
    const bool moving_link = m >= 1 && m < static_cast<std::size_t>(geometry::kPandaLinkCount);
    if (moving_link) build_links += info.build_s;
  }
  // Loading all trees again, median of 5 passes (the files are in the page cache after the
  // first, as they are on a second run).
  std::vector<double> loads;
  for (int pass = 0; pass < 5; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    for (const auto& mesh : meshes) {
      clamp::ObbTreeCacheInfo info;
      clamp::LoadOrBuildObbTree(mesh.second, params, mesh.first, dir.string(), &info);
      if (info.status != "loaded") throw Error("bench obbtree: cache miss for " + mesh.first);
    }
    loads.push_back(Seconds(start));
  }
  std::sort(loads.begin(), loads.end());
  const double load = loads[loads.size() / 2];
  std::filesystem::remove_all(dir);
  std::printf("\nbuild_panda_links_1_7_s: %.3f\n", build_links);
  std::printf("build_all_s: %.3f\n", build_all);
  std::printf("cache_load_all_ms: %.2f\n", 1e3 * load);
  std::printf("trees: %zu\n", meshes.size());
  std::printf("speedup_load_vs_build: %.0f\n", build_all / load);
  return 0;
}

}  // namespace clampsim::cli
