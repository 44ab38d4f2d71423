// `clampsim bench obbtree`: OBB-tree build from scratch (thesis Sec. 2.2.3, default 2 mm / 8 mm
// sampling, depth 9) for the Panda links and every part of environments/thesis_shapes.lua (the
// table top and the side wall as pre-partitioned forests), through LoadOrBuildSceneTrees, and
// the load of all of them from the disk cache, in a fresh temporary cache folder.
#include <time.h>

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
#include "clamp/scene_trees.h"
#include "common/data_path.h"
#include "common/error.h"
#include "geometry/mesh.h"
#include "geometry/panda_meshes.h"

namespace clampsim::cli {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// CPU time of this process, s: on a machine shared with other jobs it shows what the load
// costs when it has a core to itself.
double ProcessCpuSeconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

int RunObbTreeBenchmark() {
  // The scene of environments/thesis_shapes.lua: the links, the small parts as single trees,
  // the table top and the side wall as forests of at most kForestSamples samples per tree.
  constexpr int kForestSamples = 40000;
  std::vector<clamp::NamedMesh> scene;
  for (int i = 0; i < geometry::kPandaLinkCount; ++i)
    scene.push_back({geometry::PandaMeshFileName(i), geometry::MakePandaLinkMesh(i), 0});
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  scene.push_back({"wedge", geometry::LoadMesh(FindDataFile("environments/meshes/wedge.obj")), 0});
  scene.push_back({"box_a", geometry::MakeBox({0.15, 0.15, 0.3}), 0});
  scene.push_back({"box_b", geometry::MakeBox({0.3, 0.1, 0.12}), 0});
  scene.push_back(
      {"cylinder", geometry::MakeRoundedCylinder(-0.2 * z, 0.2 * z, 0.06, 0.0, 48, 1), 0});
  scene.push_back({"sphere", geometry::MakeCapsule(Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d::Zero(), 0.08, 48, 12), 0});
  scene.push_back({"table", geometry::MakeBox({0.8, 1.4, 0.04}), kForestSamples});
  scene.push_back({"side_wall", geometry::MakeBox({0.8, 0.05, 0.8}), kForestSamples});
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "clampsim_bench_obbtree";
  std::filesystem::remove_all(dir);
  const clamp::ObbTreeParams params;  // thesis defaults

  std::printf("benchmark obbtree: depth %d, r_fine %g m, r_coarse %g m, forests of <= %d "
              "samples per tree, cache in %s\n\n",
              params.depth, params.r_fine, params.r_coarse, kForestSamples, dir.string().c_str());
  std::vector<clamp::ObbTreeCacheInfo> info;
  const std::vector<clamp::SceneTree> trees =
      clamp::LoadOrBuildSceneTrees(scene, params, dir.string(), &info);
  std::printf("%-16s %6s %8s %8s %10s\n", "mesh", "trees", "samples", "leaves", "build s");
  double build_links = 0.0, build_all = 0.0;
  std::size_t next = 0;
  for (std::size_t m = 0; m < scene.size(); ++m) {
    if (info[m].status != "built") throw Error("bench obbtree: expected a fresh build");
    std::size_t count = 0, samples = 0, leaves = 0;
    for (; next < trees.size() && (trees[next].name == scene[m].name ||
                                   trees[next].name.rfind(scene[m].name + "#", 0) == 0);
         ++next, ++count) {
      samples += trees[next].tree.samples.size();
      leaves += trees[next].tree.levels.back().size();
    }
    std::printf("%-16s %6zu %8zu %8zu %10.3f\n", scene[m].name.c_str(), count, samples, leaves,
                info[m].build_s);
    build_all += info[m].build_s;
    const bool moving_link = m >= 1 && m < static_cast<std::size_t>(geometry::kPandaLinkCount);
    if (moving_link) build_links += info[m].build_s;
  }
  // Loading all trees again, median of 5 passes (the files are in the page cache after the
  // first, as they are on a second run).
  std::vector<double> loads, loads_cpu;
  for (int pass = 0; pass < 5; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ProcessCpuSeconds();
    clamp::LoadOrBuildSceneTrees(scene, params, dir.string(), &info);
    loads.push_back(Seconds(start));
    loads_cpu.push_back(ProcessCpuSeconds() - cpu_start);
    for (std::size_t m = 0; m < scene.size(); ++m)
      if (info[m].status != "loaded")
        throw Error("bench obbtree: cache miss for " + scene[m].name + ": " + info[m].reason);
  }
  std::sort(loads.begin(), loads.end());
  std::sort(loads_cpu.begin(), loads_cpu.end());
  const double load = loads[loads.size() / 2];
  std::filesystem::remove_all(dir);
  std::printf("\nbuild_panda_links_1_7_s: %.3f\n", build_links);
  std::printf("build_all_s: %.3f\n", build_all);
  std::printf("cache_load_all_ms: %.2f\n", 1e3 * load);
  std::printf("cache_load_all_cpu_ms: %.2f\n", 1e3 * loads_cpu[loads_cpu.size() / 2]);
  std::printf("meshes: %zu\n", scene.size());
  std::printf("trees: %zu\n", trees.size());
  std::printf("speedup_load_vs_build: %.0f\n", build_all / load);
  return 0;
}

}  // namespace clampsim::cli
