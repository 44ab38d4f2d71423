// Tests of the OBB-tree build (thesis Sec. 2.2.3): sampling, the normal codebook, the OBB fit,
// the tree's invariants, determinism, the disk cache and its rejection of bad files, and the
// errors for bad input.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "clamp/normal_codebook.h"
#include "clamp/obb_fit.h"
#include "clamp/obb_tree.h"
#include "clamp/obb_tree_cache.h"
#include "clamp/surface_sampling.h"
#include "common/error.h"
#include "geometry/mesh.h"
#include "geometry/panda_meshes.h"

namespace clampsim::clamp {
namespace {

using geometry::TriangleMesh;

// An axis-aligned closed box mesh of the given half extents, outward normals.
TriangleMesh BoxMesh(const Eigen::Vector3d& half) { return geometry::MakeBox(2 * half); }

ObbTreeParams SmallParams() {
  ObbTreeParams p;
  p.depth = 4;
  p.r_fine = 0.01;
  p.r_coarse = 0.03;
  return p;
}

bool Inside(const Obb& box, const Eigen::Vector3d& p, double tol) {
  const Eigen::Vector3d q = (box.R_WB.transpose() * (p - box.p_WBo)).cwiseAbs();
  return ((q - box.half).array() <= tol).all();
}

std::string TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("clampsim_obbtree_test_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

// Tests that the mesh's closedness check sees the box mesh helper as closed and outward.
TEST(ObbTreeTest, BoxMeshIsClosed) {
  EXPECT_TRUE(geometry::CheckMesh(BoxMesh({0.1, 0.2, 0.3})).outward());
}

// Tests that Poisson-disc samples lie on the surface, keep the minimum spacing, carry outward
// normals and repeat exactly for the same seed.
TEST(ObbTreeTest, PoissonDiscSamplesAreSpacedOnTheSurface) {
  const Eigen::Vector3d half(0.1, 0.05, 0.02);
  const double r = 0.01;
  const std::vector<SurfaceSample> a = SamplePoissonDisc(BoxMesh(half), r, 7, "box");
  ASSERT_GT(a.size(), 50u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d q = a[i].p_MS.cwiseAbs();
    EXPECT_NEAR((half - q).minCoeff(), 0.0, 1e-12);  // on one face
    EXPECT_NEAR(a[i].n_M.norm(), 1.0, 1e-12);
    EXPECT_GT(a[i].n_M.dot(a[i].p_MS), 0.0);  // outward for a centred box
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((a[i].p_MS - a[j].p_MS).norm(), r);
  }
  // Area per point is between the densest packing and a loose one.
  const double area = 8.0 * (half.x() * half.y() + half.y() * half.z() + half.x() * half.z());
  EXPECT_GT(a.size(), area / (4.0 * r * r));
  EXPECT_LT(a.size(), area / (0.8 * r * r));
  const std::vector<SurfaceSample> b = SamplePoissonDisc(BoxMesh(half), r, 7, "box");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].p_MS, b[i].p_MS);
}

// Tests that a sampling of thousands of points (the cell grid grows many times) keeps the
// spacing between every pair, checked by brute force, and leaves no hole: independent random
// points of the plate's top face each have a sample within 2 r.
TEST(ObbTreeTest, LargePoissonDiscSamplingIsSpacedAndCovers) {
  const Eigen::Vector3d half(0.2, 0.15, 0.01);
  const double r = 0.005;
  const std::vector<SurfaceSample> a = SamplePoissonDisc(BoxMesh(half), r, 3, "plate");
  ASSERT_GT(a.size(), 5000u);
  double closest = INFINITY;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) closest = std::min(closest, (a[i].p_MS - a[j].p_MS).squaredNorm());
  EXPECT_GE(std::sqrt(closest), r);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-half.x(), half.x()), uy(-half.y(), half.y());
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d p(ux(rng), uy(rng), half.z());
    double nearest = INFINITY;
    for (const SurfaceSample& s : a) nearest = std::min(nearest, (s.p_MS - p).norm());
    EXPECT_LT(nearest, 2 * r) << "hole at " << p.transpose();
  }
}

// Tests that samples of one shell inside another closed shell of the same mesh are discarded,
// as the Panda links' overlapping shells need.
TEST(ObbTreeTest, SamplesInsideAnotherShellAreDiscarded) {
  TriangleMesh mesh = BoxMesh({0.1, 0.1, 0.1});
  TriangleMesh other = BoxMesh({0.1, 0.1, 0.1});
  for (Eigen::Vector3d& v : other.vertices) v.x() += 0.1;
  geometry::Append(&mesh, other);
  ASSERT_EQ(SplitShells(mesh).size(), 2u);
  for (const SurfaceSample& s : SamplePoissonDisc(mesh, 0.01, 3, "two boxes")) {
    const bool in_first = (s.p_MS.cwiseAbs().array() < 0.1 - 1e-9).all();
    const Eigen::Vector3d q = s.p_MS - Eigen::Vector3d(0.1, 0, 0);
    const bool in_second = (q.cwiseAbs().array() < 0.1 - 1e-9).all();
    EXPECT_FALSE(in_first || in_second) << s.p_MS.transpose();
  }
}

// Tests that the codebook is near-uniform unit vectors, quantizes a code to itself and that
// the half-sphere sets of eq. 2.86 split the other codes by the sign of the dot product.
TEST(ObbTreeTest, CodebookHalfSpheres) {
  const NormalCodebook book(100);
  ASSERT_EQ(book.size(), 100);
  double worst = 0.0;  // largest angle from any direction to its code
  for (int i = 0; i < book.size(); ++i) {
    EXPECT_NEAR(book.code(i).norm(), 1.0, 1e-12);
    EXPECT_EQ(book.Quantize(book.code(i)), i);
    for (int j = 0; j < book.size(); ++j) {
      const double c = book.code(i).dot(book.code(j));
      EXPECT_EQ(book.same_half(i).Contains(j), c > 0.0);
      EXPECT_EQ(book.opposite_half(i).Contains(j), c < 0.0);
    }
  }
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  for (int t = 0; t < 2000; ++t) {
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    worst = std::max(worst, std::acos(std::min(1.0, n.dot(book.code(book.Quantize(n))))));
  }
  EXPECT_LT(worst, 0.25);  // 100 codes: cells of about 0.2 rad radius
  EXPECT_THROW(NormalCodebook(0), Error);
  EXPECT_THROW(NormalCodebook(kMaxCodes + 1), Error);
}

// Tests that the fit recovers a rotated box's own OBB (PCA plus rotation search) and always
// contains its points.
TEST(ObbTreeTest, FitIsTightOnARotatedBox) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d half(0.3, 0.2, 0.05), center(1, -2, 0.5);
  std::vector<Eigen::Vector3d> points;
  for (const SurfaceSample& s : SamplePoissonDisc(BoxMesh(half), 0.02, 1, "box"))
    points.push_back(center + R * s.p_MS);
  const Obb box = FitObb(points);
  for (const Eigen::Vector3d& p : points) EXPECT_TRUE(Inside(box, p, 1e-12));
  EXPECT_LT(ObbVolume(box), 1.02 * 8.0 * half.prod());
  EXPECT_THROW(FitObb({}), Error);
}

// Tests the tree invariants: samples inside their leaf OBB, every node's box holding its
// samples, parents' samples the union of their children's, histogram totals equal to point
// counts, and the requested depth.
TEST(ObbTreeTest, TreeInvariants) {
  const TriangleMesh mesh = geometry::MakePandaLinkMesh(4);
  const ObbTree tree = BuildObbTree(mesh, SmallParams(), "panda_link4");
  ASSERT_EQ(tree.depth(), 4);
  EXPECT_NO_THROW(CheckObbTreeStructure(tree, "tree"));
  EXPECT_EQ(tree.levels[0].size(), 1u);
  for (int i = 0; i < tree.depth(); ++i) {
    for (const ObbTreeNode& node : tree.levels[i]) {
      std::uint32_t total = 0;
      int previous = -1;
      for (const CodeCount& bin : node.histogram) {
        total += bin.count;
        EXPECT_GT(bin.count, 0u);
        EXPECT_GT(static_cast<int>(bin.code), previous);  // ascending, no repeats
        EXPECT_TRUE(node.codes.Contains(bin.code));
        previous = bin.code;
      }
      EXPECT_EQ(total, static_cast<std::uint32_t>(node.sample_count));
      for (int s = node.first_sample; s < node.first_sample + node.sample_count; ++s) {
        EXPECT_TRUE(Inside(node.box, tree.samples[s].p_MS, 1e-12));
        EXPECT_TRUE(node.codes.Contains(tree.sample_codes[s]));
      }
      if (i + 1 < tree.depth()) {
        int sum = 0;
        for (int c = node.first_child; c < node.first_child + node.child_count; ++c) {
          const ObbTreeNode& child = tree.levels[i + 1][c];
          EXPECT_EQ(child.first_sample, node.first_sample + sum);
          sum += child.sample_count;
        }
        EXPECT_EQ(sum, node.sample_count);
      }
    }
    if (i > 0) {
      EXPECT_GE(tree.levels[i].size(), tree.levels[i - 1].size());
    }
  }
  const ObbTreeStats stats = CalcObbTreeStats(tree);
  EXPECT_GT(stats.error_mean, 0.0);
  EXPECT_LE(stats.error_mean, stats.error_max);
  EXPECT_LT(stats.error_max, 0.03);  // below the coarse seed spacing
}

// Tests that all trees of a scene, large and small meshes alike, get the same depth (the
// branching adapts), including depth 1 (a single root).
TEST(ObbTreeTest, EqualDepthAcrossMeshes) {
  for (int depth : {1, 3, 5}) {
    ObbTreeParams p = SmallParams();
    p.depth = depth;
    for (int link : {0, 7}) {
      const ObbTree tree = BuildObbTree(geometry::MakePandaLinkMesh(link), p, "link");
      EXPECT_EQ(tree.depth(), depth);
      EXPECT_NO_THROW(CheckObbTreeStructure(tree, "tree"));
    }
    const ObbTree small = BuildObbTree(BoxMesh({0.02, 0.02, 0.02}), p, "small box");
    EXPECT_EQ(small.depth(), depth);
  }
}

// Tests that a large part is pre-partitioned into several trees of the same depth that
// together hold every sample once, none above the sample limit.
TEST(ObbTreeTest, LargePartIsPrePartitioned) {
  const TriangleMesh plate = BoxMesh({0.3, 0.2, 0.01});
  ObbTreeParams p = SmallParams();
  const std::vector<SurfaceSample> all = SamplePoissonDisc(plate, p.r_fine, p.seed, "plate");
  const std::vector<ObbTree> trees = BuildObbForest(plate, p, 500, "plate");
  EXPECT_GE(trees.size(), all.size() / 500);
  std::size_t total = 0;
  for (const ObbTree& tree : trees) {
    EXPECT_EQ(tree.depth(), p.depth);
    EXPECT_LE(tree.samples.size(), 500u);
    EXPECT_NO_THROW(CheckObbTreeStructure(tree, "part"));
    total += tree.samples.size();
  }
  EXPECT_EQ(total, all.size());
  EXPECT_THROW(BuildObbForest(plate, p, 0, "plate"), Error);
}

// Tests that the same seed gives an identical tree and another seed a different one.
TEST(ObbTreeTest, DeterministicForASeed) {
  const TriangleMesh mesh = geometry::MakePandaLinkMesh(6);
  const ObbTree a = BuildObbTree(mesh, SmallParams(), "a");
  const ObbTree b = BuildObbTree(mesh, SmallParams(), "b");
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    EXPECT_EQ(a.samples[i].p_MS, b.samples[i].p_MS);
  for (int i = 0; i < a.depth(); ++i) {
    ASSERT_EQ(a.levels[i].size(), b.levels[i].size());
    for (std::size_t j = 0; j < a.levels[i].size(); ++j) {
      EXPECT_EQ(a.levels[i][j].box.p_WBo, b.levels[i][j].box.p_WBo);
      EXPECT_EQ(a.levels[i][j].box.R_WB, b.levels[i][j].box.R_WB);
      EXPECT_EQ(a.levels[i][j].sample_count, b.levels[i][j].sample_count);
    }
  }
  ObbTreeParams other = SmallParams();
  other.seed = 2;
  EXPECT_NE(BuildObbTree(mesh, other, "c").samples[0].p_MS, a.samples[0].p_MS);
}

// Tests that weighing normals groups the leaves of a thin plate by side: with a high
// importance no leaf mixes top and bottom samples; location-only clustering (importance 0)
// does mix them, since both sides lie 2 mm apart.
TEST(ObbTreeTest, NormalImportanceSeparatesSides) {
  const TriangleMesh plate = BoxMesh({0.1, 0.1, 0.001});
  auto mixed_leaves = [&](double importance) {
    ObbTreeParams p = SmallParams();
    p.depth = 2;
    p.importance = importance;
    const ObbTree tree = BuildObbTree(plate, p, "plate");
    int mixed = 0;
    for (const ObbTreeNode& leaf : tree.levels.back()) {
      bool up = false, down = false;
      for (int s = leaf.first_sample; s < leaf.first_sample + leaf.sample_count; ++s) {
        up = up || tree.samples[s].n_M.z() > 0.9;
        down = down || tree.samples[s].n_M.z() < -0.9;
      }
      mixed += up && down;
    }
    return mixed;
  };
  EXPECT_EQ(mixed_leaves(0.1), 0);
  EXPECT_GT(mixed_leaves(0.0), 0);
}

// Tests that a cached tree reads back equal to the built one, that a second request loads
// it, and that a different parameter set gets its own file.
TEST(ObbTreeTest, CacheRoundTrip) {
  const std::string dir = TempDir("roundtrip");
  const TriangleMesh mesh = geometry::MakePandaLinkMesh(7);
  ObbTreeCacheInfo first, second;
  const ObbTree built = LoadOrBuildObbTree(mesh, SmallParams(), "link7", dir, &first);
  EXPECT_EQ(first.status, "built");
  const ObbTree loaded = LoadOrBuildObbTree(mesh, SmallParams(), "link7", dir, &second);
  EXPECT_EQ(second.status, "loaded") << second.reason;
  EXPECT_EQ(first.path, second.path);
  ASSERT_EQ(built.samples.size(), loaded.samples.size());
  EXPECT_EQ(built.sample_codes, loaded.sample_codes);
  for (std::size_t i = 0; i < built.samples.size(); ++i) {
    EXPECT_EQ(built.samples[i].p_MS, loaded.samples[i].p_MS);
    EXPECT_EQ(built.samples[i].n_M, loaded.samples[i].n_M);
  }
  ASSERT_EQ(built.depth(), loaded.depth());
  for (int i = 0; i < built.depth(); ++i) {
    ASSERT_EQ(built.levels[i].size(), loaded.levels[i].size());
    for (std::size_t j = 0; j < built.levels[i].size(); ++j) {
      const ObbTreeNode& a = built.levels[i][j];
      const ObbTreeNode& b = loaded.levels[i][j];
      EXPECT_EQ(a.box.p_WBo, b.box.p_WBo);
      EXPECT_EQ(a.box.R_WB, b.box.R_WB);
      EXPECT_EQ(a.box.half, b.box.half);
      EXPECT_EQ(a.p_MC, b.p_MC);
      EXPECT_EQ(a.histogram, b.histogram);
      EXPECT_EQ(a.codes, b.codes);
      EXPECT_EQ(a.first_child, b.first_child);
      EXPECT_EQ(a.child_count, b.child_count);
    }
  }
  ObbTreeParams other = SmallParams();
  other.importance = 0.0;
  ObbTreeCacheInfo third;
  LoadOrBuildObbTree(mesh, other, "link7", dir, &third);
  EXPECT_EQ(third.status, "built");
  EXPECT_NE(third.path, first.path);
  std::filesystem::remove_all(dir);
}

// Tests that a corrupt, truncated, foreign or stale cache file is rejected and rebuilt.
TEST(ObbTreeTest, BadCacheFilesAreRebuilt) {
  const std::string dir = TempDir("corrupt");
  const TriangleMesh mesh = geometry::MakePandaLinkMesh(7);
  ObbTreeCacheInfo info;
  const ObbTree built = LoadOrBuildObbTree(mesh, SmallParams(), "link7", dir, &info);
  const std::string path = info.path;
  const auto size = std::filesystem::file_size(path);
  auto corrupt = [&](auto edit) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    edit(f);
  };
  auto expect_rebuilt = [&](const std::string& what) {
    ObbTreeCacheInfo again;
    const ObbTree tree = LoadOrBuildObbTree(mesh, SmallParams(), "link7", dir, &again);
    EXPECT_EQ(again.status, "rebuilt") << what;
    EXPECT_FALSE(again.reason.empty()) << what;
    EXPECT_EQ(tree.samples.size(), built.samples.size()) << what;
    ObbTreeCacheInfo third;
    LoadOrBuildObbTree(mesh, SmallParams(), "link7", dir, &third);
    EXPECT_EQ(third.status, "loaded") << what;  // the rebuilt file is good again
  };
  corrupt([&](std::fstream& f) {  // one flipped byte in the middle of the body
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put('\x5a');
  });
  expect_rebuilt("flipped byte");
  std::filesystem::resize_file(path, size / 3);
  expect_rebuilt("truncated");
  corrupt([](std::fstream& f) { f.write("NOTATREE", 8); });
  expect_rebuilt("bad magic");
  { std::ofstream(path, std::ios::binary | std::ios::trunc); }
  expect_rebuilt("empty file");
  // A file of another key (another mesh or parameter set) under this name: stale.
  ObbTreeParams other = SmallParams();
  other.seed = 9;
  WriteObbTreeFile(BuildObbTree(mesh, other, "link7"), CalcObbTreeKey(mesh, other), path);
  expect_rebuilt("stale key");
  std::string reason;
  ObbTree unused;
  EXPECT_FALSE(ReadObbTreeFile(dir + "/missing.obbtree", 1, &unused, &reason));
  std::filesystem::remove_all(dir);
}

// Field-by-field equality of two trees (samples, codes, every node).
void ExpectSameTree(const ObbTree& a, const ObbTree& b, const std::string& what) {
  ASSERT_EQ(a.samples.size(), b.samples.size()) << what;
  EXPECT_EQ(a.sample_codes, b.sample_codes) << what;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].p_MS, b.samples[i].p_MS) << what;
    EXPECT_EQ(a.samples[i].n_M, b.samples[i].n_M) << what;
  }
  ASSERT_EQ(a.depth(), b.depth()) << what;
  for (int i = 0; i < a.depth(); ++i) {
    ASSERT_EQ(a.levels[i].size(), b.levels[i].size()) << what;
    for (std::size_t j = 0; j < a.levels[i].size(); ++j) {
      const ObbTreeNode& x = a.levels[i][j];
      const ObbTreeNode& y = b.levels[i][j];
      EXPECT_EQ(x.box.p_WBo, y.box.p_WBo) << what;
      EXPECT_EQ(x.box.R_WB, y.box.R_WB) << what;
      EXPECT_EQ(x.box.half, y.box.half) << what;
      EXPECT_EQ(x.p_MC, y.p_MC) << what;
      EXPECT_EQ(x.histogram, y.histogram) << what;
      EXPECT_EQ(x.codes, y.codes) << what;
      EXPECT_EQ(x.first_sample, y.first_sample) << what;
      EXPECT_EQ(x.sample_count, y.sample_count) << what;
      EXPECT_EQ(x.first_child, y.first_child) << what;
      EXPECT_EQ(x.child_count, y.child_count) << what;
    }
  }
}

// Tests that a cached forest loads equal to an uncached build, tree by tree, that its file is
// keyed by max_samples too, and that single trees and forests of one mesh never share a file.
TEST(ObbTreeTest, ForestCacheRoundTrip) {
  const std::string dir = TempDir("forest");
  const TriangleMesh plate = BoxMesh({0.3, 0.2, 0.01});
  const ObbTreeParams p = SmallParams();
  const std::vector<ObbTree> reference = BuildObbForest(plate, p, 500, "plate");
  ASSERT_GT(reference.size(), 1u);
  ObbTreeCacheInfo first, second;
  const std::vector<ObbTree> built = LoadOrBuildObbForest(plate, p, 500, "plate", dir, &first);
  EXPECT_EQ(first.status, "built");
  const std::vector<ObbTree> loaded = LoadOrBuildObbForest(plate, p, 500, "plate", dir, &second);
  EXPECT_EQ(second.status, "loaded") << second.reason;
  EXPECT_EQ(first.path, second.path);
  ASSERT_EQ(built.size(), reference.size());
  ASSERT_EQ(loaded.size(), reference.size());
  for (std::size_t k = 0; k < reference.size(); ++k) {
    ExpectSameTree(reference[k], built[k], "built tree " + std::to_string(k + 1));
    ExpectSameTree(reference[k], loaded[k], "loaded tree " + std::to_string(k + 1));
  }
  ObbTreeCacheInfo other_limit, single;
  const std::vector<ObbTree> coarser = LoadOrBuildObbForest(plate, p, 2000, "plate", dir,
                                                            &other_limit);
  EXPECT_EQ(other_limit.status, "built");
  EXPECT_NE(other_limit.path, first.path);
  EXPECT_LT(coarser.size(), reference.size());
  LoadOrBuildObbTree(plate, p, "plate", dir, &single);
  EXPECT_EQ(single.status, "built");
  EXPECT_NE(single.path, first.path);
  ObbTreeCacheInfo uncached;
  EXPECT_EQ(LoadOrBuildObbForest(plate, p, 500, "plate", "", &uncached).size(), reference.size());
  EXPECT_EQ(uncached.status, "uncached");
  EXPECT_THROW(LoadOrBuildObbForest(plate, p, 0, "plate", dir, nullptr), Error);
  std::filesystem::remove_all(dir);
}

// Tests that a corrupt, truncated, stale or single-tree file in a forest's place is rejected
// and the forest rebuilt, equal to the first build.
TEST(ObbTreeTest, BadForestFilesAreRebuilt) {
  const std::string dir = TempDir("forest_corrupt");
  const TriangleMesh plate = BoxMesh({0.3, 0.2, 0.01});
  const ObbTreeParams p = SmallParams();
  ObbTreeCacheInfo info;
  const std::vector<ObbTree> built = LoadOrBuildObbForest(plate, p, 500, "plate", dir, &info);
  const std::string path = info.path;
  const auto size = std::filesystem::file_size(path);
  auto expect_rebuilt = [&](const std::string& what) {
    ObbTreeCacheInfo again;
    const std::vector<ObbTree> trees = LoadOrBuildObbForest(plate, p, 500, "plate", dir, &again);
    EXPECT_EQ(again.status, "rebuilt") << what;
    EXPECT_FALSE(again.reason.empty()) << what;
    ASSERT_EQ(trees.size(), built.size()) << what;
    for (std::size_t k = 0; k < trees.size(); ++k) ExpectSameTree(built[k], trees[k], what);
    ObbTreeCacheInfo third;
    LoadOrBuildObbForest(plate, p, 500, "plate", dir, &third);
    EXPECT_EQ(third.status, "loaded") << what;
  };
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put('\x5a');
  }
  expect_rebuilt("flipped byte");
  std::filesystem::resize_file(path, size - 1);
  expect_rebuilt("truncated");
  ObbTreeParams other = p;
  other.seed = 5;
  WriteObbForestFile(BuildObbForest(plate, other, 500, "plate"),
                     CalcObbForestKey(plate, other, 500), path);
  expect_rebuilt("stale key");
  WriteObbTreeFile(built[0], CalcObbForestKey(plate, p, 500), path);
  expect_rebuilt("a single tree's file");
  std::filesystem::remove_all(dir);
}

// Tests that the key changes with the mesh content and with every build parameter.
TEST(ObbTreeTest, KeyCoversMeshAndParams) {
  const TriangleMesh mesh = BoxMesh({0.1, 0.1, 0.1});
  const std::uint64_t key = CalcObbTreeKey(mesh, SmallParams());
  TriangleMesh moved = mesh;
  moved.vertices[0].x() += 1e-9;
  EXPECT_NE(CalcObbTreeKey(moved, SmallParams()), key);
  std::vector<ObbTreeParams> variants(8, SmallParams());
  variants[0].depth = 5;
  variants[1].r_fine = 0.011;
  variants[2].r_coarse = 0.031;
  variants[3].importance = 0.02;
  variants[4].normal_gain = 3;
  variants[5].codebook_size = 50;
  variants[6].kmeans_iterations = 3;
  variants[7].seed = 2;
  for (const ObbTreeParams& p : variants) EXPECT_NE(CalcObbTreeKey(mesh, p), key);
}

// Tests the errors for bad input: a mesh without area, bad depth, radii <= 0, larger than
// the mesh or out of order; an open mesh is sampled as a surface (it has no inside to discard
// against) and builds a valid tree.
TEST(ObbTreeTest, BadInputErrors) {
  auto message = [](auto fn) {
    try {
      fn();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const TriangleMesh box = BoxMesh({0.1, 0.1, 0.1});
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_NE(message([&] { BuildObbTree(flat, SmallParams(), "flat.stl"); }).find("no surface area"),
            std::string::npos);
  EXPECT_NE(message([&] { BuildObbTree(TriangleMesh{}, SmallParams(), "empty.stl"); })
                .find("empty.stl"),
            std::string::npos);
  ObbTreeParams p = SmallParams();
  p.depth = 0;
  EXPECT_NE(message([&] { BuildObbTree(box, p, "box"); }).find("depth"), std::string::npos);
  p = SmallParams();
  p.r_fine = 0.0;
  EXPECT_NE(message([&] { BuildObbTree(box, p, "box"); }).find("r_fine"), std::string::npos);
  p = SmallParams();
  p.r_fine = -1.0;
  EXPECT_NE(message([&] { BuildObbTree(box, p, "box"); }).find("r_fine"), std::string::npos);
  p = SmallParams();
  p.r_coarse = 5.0;
  EXPECT_NE(message([&] { BuildObbTree(box, p, "box"); }).find("larger than the mesh"),
            std::string::npos);
  p = SmallParams();
  p.r_coarse = 0.5 * p.r_fine;
  EXPECT_NE(message([&] { BuildObbTree(box, p, "box"); }).find("r_coarse"), std::string::npos);
  p = SmallParams();
  p.importance = -1;
  EXPECT_NE(message([&] { BuildObbTree(box, p, "box"); }).find("importance"), std::string::npos);

  TriangleMesh open = box;
  open.triangles.pop_back();
  open.triangles.pop_back();  // one face missing
  ASSERT_FALSE(geometry::CheckMesh(open).closed());
  const ObbTree tree = BuildObbTree(open, SmallParams(), "open box");
  EXPECT_NO_THROW(CheckObbTreeStructure(tree, "open box"));
}

}  // namespace
}  // namespace clampsim::clamp
