#include "clamp/obb_tree.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "clamp/obb_fit.h"
#include "common/error.h"
#include "common/interrupt.h"

namespace clampsim::clamp {
namespace {

using Feature = Eigen::Matrix<double, 6, 1>;

Feature MakeFeature(const Eigen::Vector3d& p, const Eigen::Vector3d& n, double weight) {
  Feature f;
  f << p, weight * n;
  return f;
}

// Lloyd's k-means from the given centres; returns each item's cluster. The location part of
// the distance is checked first, so most far centres cost three products.
std::vector<int> KMeans(const std::vector<Feature>& items, std::vector<Feature> centres,
                        int iterations) {
  const std::size_t k = centres.size();
  std::vector<int> assignment(items.size(), -1);
  std::vector<Feature> sums(k);
  std::vector<int> counts(k);
  for (int it = 0; it < iterations; ++it) {
    ThrowIfInterrupted();  // a fine tree's build takes minutes
    bool changed = false;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const Feature& x = items[i];
      double best = INFINITY;
      int best_c = 0;
      for (std::size_t c = 0; c < k; ++c) {
        const double dp = (x.head<3>() - centres[c].head<3>()).squaredNorm();
        if (dp >= best) continue;
        const double d = dp + (x.tail<3>() - centres[c].tail<3>()).squaredNorm();
        if (d < best) {
          best = d;
          best_c = static_cast<int>(c);
        }
      }
      if (assignment[i] != best_c) {
        assignment[i] = best_c;
        changed = true;
      }
    }
    if (!changed) break;
    std::fill(sums.begin(), sums.end(), Feature::Zero());
    std::fill(counts.begin(), counts.end(), 0);
    for (std::size_t i = 0; i < items.size(); ++i) {
      sums[assignment[i]] += items[i];
      ++counts[assignment[i]];
    }
    for (std::size_t c = 0; c < k; ++c)
      if (counts[c] > 0) centres[c] = sums[c] / counts[c];  // an empty cluster keeps its centre
  }
  return assignment;
}

// k-means++ seeding (D^2 weighting), seeded for determinism.
std::vector<Feature> SeedCentres(const std::vector<Feature>& items, int k, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng]() { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); };
  std::vector<Feature> centres;
  centres.push_back(items[static_cast<std::size_t>(uniform() * items.size()) % items.size()]);
  std::vector<double> d2(items.size(), INFINITY);
  while (static_cast<int>(centres.size()) < k) {
    ThrowIfInterrupted();
    double total = 0.0;
    for (std::size_t i = 0; i < items.size(); ++i) {
      d2[i] = std::min(d2[i], (items[i] - centres.back()).squaredNorm());
      total += d2[i];
    }
    std::size_t pick = 0;
    if (total > 0.0) {
      double r = uniform() * total;
      for (pick = 0; pick + 1 < items.size(); ++pick) {
        r -= d2[pick];
        if (r < 0.0) break;
      }
    } else {
      pick = static_cast<std::size_t>(uniform() * items.size()) % items.size();
    }
    centres.push_back(items[pick]);
  }
  return centres;
}

// Groups items by cluster, dropping empty clusters, in cluster order.
std::vector<std::vector<int>> Group(const std::vector<int>& assignment, int k) {
  std::vector<std::vector<int>> groups(k);
  for (std::size_t i = 0; i < assignment.size(); ++i)
    groups[assignment[i]].push_back(static_cast<int>(i));
  groups.erase(std::remove_if(groups.begin(), groups.end(),
                              [](const std::vector<int>& g) { return g.empty(); }),
               groups.end());
  return groups;
}

struct Aggregate {
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero(), sum_n = Eigen::Vector3d::Zero();
  int count = 0;
  Eigen::Vector3d centre() const { return sum_p / count; }
  Eigen::Vector3d normal() const {
    const double norm = sum_n.norm();
    return norm > 1e-12 ? Eigen::Vector3d(sum_n / norm) : Eigen::Vector3d::Zero();
  }
};

}  // namespace

void CheckObbTreeParams(const ObbTreeParams& p) {
  if (p.depth < 1 || p.depth > 32)
    throw Error("obb tree: depth must be in [1, 32], got " + std::to_string(p.depth));
  if (!(p.r_fine > 0.0) || !std::isfinite(p.r_fine))
    throw Error("obb tree: r_fine must be > 0 m, got " + std::to_string(p.r_fine));
  if (!(p.r_coarse >= p.r_fine) || !std::isfinite(p.r_coarse))
    throw Error("obb tree: r_coarse must be >= r_fine (" + std::to_string(p.r_fine) +
                " m), got " + std::to_string(p.r_coarse));
  if (!(p.importance >= 0.0) || !std::isfinite(p.importance))
    throw Error("obb tree: importance must be >= 0, got " + std::to_string(p.importance));
  if (!(p.normal_gain > 0.0) || !std::isfinite(p.normal_gain))
    throw Error("obb tree: normal_gain must be > 0, got " + std::to_string(p.normal_gain));
  if (p.codebook_size < 1 || p.codebook_size > kMaxCodes)
    throw Error("obb tree: codebook_size must be in [1, " + std::to_string(kMaxCodes) +
                "], got " + std::to_string(p.codebook_size));
  if (p.kmeans_iterations < 1 || p.kmeans_iterations > 1000)
    throw Error("obb tree: kmeans_iterations must be in [1, 1000], got " +
                std::to_string(p.kmeans_iterations));
}

ObbTree BuildObbTree(const geometry::TriangleMesh& mesh, const ObbTreeParams& params,
                     const std::string& context) {
  CheckObbTreeParams(params);
  return BuildObbTreeFromSamples(
      SamplePoissonDisc(mesh, params.r_fine, params.seed, context + " (r_fine)"),
      SamplePoissonDisc(mesh, params.r_coarse, params.seed + 1, context + " (r_coarse)"), params,
      context);
}

std::vector<ObbTree> BuildObbForest(const geometry::TriangleMesh& mesh, const ObbTreeParams& params,
                                    int max_samples, const std::string& context) {
  CheckObbTreeParams(params);
  if (max_samples < 1)
    throw Error(context + ": max_samples must be >= 1, got " + std::to_string(max_samples));
  struct Part {
    std::vector<SurfaceSample> fine, coarse;
  };
  std::vector<Part> todo(1), done;
  todo[0].fine = SamplePoissonDisc(mesh, params.r_fine, params.seed, context + " (r_fine)");
  todo[0].coarse =
      SamplePoissonDisc(mesh, params.r_coarse, params.seed + 1, context + " (r_coarse)");
  while (!todo.empty()) {
    Part part = std::move(todo.back());
    todo.pop_back();
    if (static_cast<int>(part.fine.size()) <= max_samples) {
      done.push_back(std::move(part));
      continue;
    }
    Eigen::Vector3d lo = part.fine[0].p_MS, hi = lo;
    for (const SurfaceSample& s : part.fine) {
      lo = lo.cwiseMin(s.p_MS);
      hi = hi.cwiseMax(s.p_MS);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    std::vector<double> values;
    for (const SurfaceSample& s : part.fine) values.push_back(s.p_MS[axis]);
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    const double split = values[values.size() / 2];
    Part below, above;
    for (const SurfaceSample& s : part.fine)
      (s.p_MS[axis] < split ? below : above).fine.push_back(s);
    for (const SurfaceSample& s : part.coarse)
      (s.p_MS[axis] < split ? below : above).coarse.push_back(s);
    if (below.fine.empty() || above.fine.empty()) {  // all on the plane: cannot split further
      done.push_back(std::move(part));
      continue;
    }
    todo.push_back(std::move(above));
    todo.push_back(std::move(below));
  }
  std::vector<ObbTree> trees;
  for (std::size_t k = 0; k < done.size(); ++k)
    trees.push_back(BuildObbTreeFromSamples(done[k].fine, done[k].coarse, params,
                                            context + " part " + std::to_string(k + 1)));
  return trees;
}

ObbTree BuildObbTreeFromSamples(const std::vector<SurfaceSample>& fine,
                                const std::vector<SurfaceSample>& seeds,
                                const ObbTreeParams& params, const std::string& context) {
  CheckObbTreeParams(params);
  if (fine.empty()) throw Error(context + ": no samples to build an OBB tree from");
  const std::vector<SurfaceSample> coarse =
      seeds.empty() ? std::vector<SurfaceSample>{fine[0]} : seeds;
  ObbTree tree;
  tree.params = params;

  // Bottom-up clustering; build[0] holds the leaves (members: sample indices), build[l] the
  // level l above them (members: indices into build[l - 1]).
  std::vector<std::vector<std::vector<int>>> build;
  std::vector<std::vector<Aggregate>> aggregates;
  if (params.depth == 1) {
    std::vector<int> all(fine.size());
    for (std::size_t i = 0; i < fine.size(); ++i) all[i] = static_cast<int>(i);
    build.push_back({all});
  } else {
    // Leaves: k-means over (p, importance n) from the coarse samples (thesis 2.2.3).
    std::vector<Feature> items, centres;
    for (const SurfaceSample& s : fine)
      items.push_back(MakeFeature(s.p_MS, s.n_M, params.importance));
    for (const SurfaceSample& s : coarse)
      centres.push_back(MakeFeature(s.p_MS, s.n_M, params.importance));
    const int k = static_cast<int>(centres.size());
    build.push_back(Group(KMeans(items, centres, params.kmeans_iterations), k));
  }
  auto aggregate_level = [&](std::size_t l) {
    std::vector<Aggregate> out(build[l].size());
    for (std::size_t c = 0; c < build[l].size(); ++c)
      for (int m : build[l][c]) {
        if (l == 0) {
          out[c].sum_p += fine[m].p_MS;
          out[c].sum_n += fine[m].n_M;
          out[c].count += 1;
        } else {
          const Aggregate& a = aggregates[l - 1][m];
          out[c].sum_p += a.sum_p;
          out[c].sum_n += a.sum_n;
          out[c].count += a.count;
        }
      }
    aggregates.push_back(out);
  };
  aggregate_level(0);

  // Adaptive branching: level i (0 = root) gets about L^(i / (depth - 1)) nodes, so every tree
  // reaches the requested depth whatever its number of leaves L.
  const int leaves = static_cast<int>(build[0].size());
  for (int l = 1; l < params.depth; ++l) {
    const int level_from_root = params.depth - 1 - l;
    const double exponent = static_cast<double>(level_from_root) / (params.depth - 1);
    const int below = static_cast<int>(build[l - 1].size());
    const int k = std::clamp(static_cast<int>(std::lround(std::pow(leaves, exponent))), 1, below);
    const double weight = params.importance * std::pow(params.normal_gain, l);
    std::vector<Feature> items;
    for (const Aggregate& a : aggregates[l - 1])
      items.push_back(MakeFeature(a.centre(), a.normal(), weight));
    std::vector<std::vector<int>> groups;
    if (k == 1) {
      std::vector<int> all(below);
      for (int i = 0; i < below; ++i) all[i] = i;
      groups.push_back(all);
    } else if (k == below) {
      for (int i = 0; i < below; ++i) groups.push_back({i});
    } else {
      const std::vector<Feature> centres = SeedCentres(items, k, params.seed + 100 + l);
      groups = Group(KMeans(items, centres, params.kmeans_iterations), k);
    }
    build.push_back(groups);
    aggregate_level(static_cast<std::size_t>(l));
  }

  // Root-first order: each level is its parents' children in parent order, and the samples
  // are the leaves' members in leaf order, so every range nests.
  const int depth = params.depth;
  tree.levels.resize(depth);
  std::vector<int> order = {0};  // build indices of the current level, in tree order
  for (int i = 0; i < depth; ++i) {
    const std::vector<std::vector<int>>& level = build[depth - 1 - i];
    std::vector<int> next;
    for (int b : order) {
      ObbTreeNode node;
      if (i + 1 < depth) {
        node.first_child = static_cast<int>(next.size());
        node.child_count = static_cast<int>(level[b].size());
        next.insert(next.end(), level[b].begin(), level[b].end());
      } else {
        node.first_sample = static_cast<int>(tree.samples.size());
        node.sample_count = static_cast<int>(level[b].size());
        for (int s : level[b]) tree.samples.push_back(fine[s]);
      }
      tree.levels[i].push_back(node);
    }
    order = next;
  }
  for (int i = depth - 2; i >= 0; --i)
    for (ObbTreeNode& node : tree.levels[i]) {
      const ObbTreeNode& first = tree.levels[i + 1][node.first_child];
      const ObbTreeNode& last = tree.levels[i + 1][node.first_child + node.child_count - 1];
      node.first_sample = first.first_sample;
      node.sample_count = last.first_sample + last.sample_count - first.first_sample;
    }

  // A tight box over each node's own samples (a parent's box over the union of its children's).
  std::vector<Eigen::Vector3d> points;
  for (std::vector<ObbTreeNode>& level : tree.levels)
    for (ObbTreeNode& node : level) {
      points.clear();
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int s = node.first_sample; s < node.first_sample + node.sample_count; ++s) {
        points.push_back(tree.samples[s].p_MS);
        sum += tree.samples[s].p_MS;
      }
      node.box = FitObb(points);
      node.p_MC = sum / node.sample_count;
    }
  const NormalCodebook codebook(params.codebook_size);
  for (const SurfaceSample& s : tree.samples)
    tree.sample_codes.push_back(static_cast<std::uint16_t>(codebook.Quantize(s.n_M)));
  ComputeHistograms(&tree);
  return tree;
}

void ComputeHistograms(ObbTree* tree) {
  const int codes = tree->params.codebook_size;
  // Leaves from their samples, every other level as the sum of its children (their samples
  // are the concatenation of the children's), so each sample is counted once. Counts gather in
  // a dense scratch array and leave it as the node's non-zero bins.
  std::vector<std::uint32_t> scratch(codes, 0);
  auto emit = [&](ObbTreeNode* node) {
    node->histogram.clear();
    for (int k = 0; k < codes; ++k)
      if (scratch[k] > 0) {
        node->histogram.push_back({static_cast<std::uint16_t>(k), scratch[k]});
        scratch[k] = 0;
      }
  };
  for (int l = tree->depth() - 1; l >= 0; --l)
    for (ObbTreeNode& node : tree->levels[l]) {
      node.codes = CodeSet{};
      if (l + 1 == tree->depth()) {
        for (int s = node.first_sample; s < node.first_sample + node.sample_count; ++s) {
          ++scratch[tree->sample_codes[s]];
          node.codes.Insert(tree->sample_codes[s]);
        }
      } else {
        for (int c = node.first_child; c < node.first_child + node.child_count; ++c) {
          const ObbTreeNode& child = tree->levels[l + 1][c];
          for (const CodeCount& bin : child.histogram) scratch[bin.code] += bin.count;
          for (std::size_t w = 0; w < node.codes.bits.size(); ++w)
            node.codes.bits[w] |= child.codes.bits[w];
        }
      }
      emit(&node);
    }
}

void CheckObbTreeStructure(const ObbTree& tree, const std::string& context) {
  auto fail = [&](const std::string& what) {
    throw Error(context + ": invalid OBB tree: " + what);
  };
  CheckObbTreeParams(tree.params);
  const int n = static_cast<int>(tree.samples.size());
  if (n == 0) fail("no samples");
  if (tree.sample_codes.size() != tree.samples.size()) fail("sample codes do not match samples");
  for (std::uint16_t c : tree.sample_codes)
    if (c >= tree.params.codebook_size) fail("normal code out of range");
  if (tree.depth() != tree.params.depth) fail("depth does not match its parameters");
  if (tree.levels[0].size() != 1) fail("more than one root");
  for (int i = 0; i < tree.depth(); ++i) {
    const std::vector<ObbTreeNode>& level = tree.levels[i];
    if (level.empty()) fail("empty level " + std::to_string(i));
    int next_sample = 0, next_child = 0;
    for (const ObbTreeNode& node : level) {
      if (node.sample_count < 1 || node.first_sample != next_sample)
        fail("sample ranges of level " + std::to_string(i) + " do not partition the samples");
      next_sample += node.sample_count;
      if (!node.box.p_WBo.allFinite() || !node.box.R_WB.allFinite() ||
          !node.box.half.allFinite() || (node.box.half.array() < 0.0).any())
        fail("non-finite or negative box in level " + std::to_string(i));
      if (i + 1 == tree.depth()) {
        if (node.child_count != 0) fail("a leaf has children");
        continue;
      }
      const int children = static_cast<int>(tree.levels[i + 1].size());
      if (node.child_count < 1 || node.first_child != next_child ||
          node.first_child + node.child_count > children)
        fail("child ranges of level " + std::to_string(i) + " do not partition the next level");
      next_child += node.child_count;
      const ObbTreeNode& a = tree.levels[i + 1][node.first_child];
      const ObbTreeNode& b = tree.levels[i + 1][node.first_child + node.child_count - 1];
      if (a.first_sample != node.first_sample ||
          b.first_sample + b.sample_count != node.first_sample + node.sample_count)
        fail("a node's samples are not its children's");
    }
    if (next_sample != n) fail("level " + std::to_string(i) + " does not cover all samples");
    if (i + 1 < tree.depth() && next_child != static_cast<int>(tree.levels[i + 1].size()))
      fail("level " + std::to_string(i + 1) + " has nodes without a parent");
  }
}

double DistanceToObbSurface(const Obb& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = (box.R_WB.transpose() * (p - box.p_WBo)).cwiseAbs();
  const Eigen::Vector3d outside = (q - box.half).cwiseMax(0.0);
  if (outside.squaredNorm() > 0.0) return outside.norm();
  return (box.half - q).minCoeff();
}

ObbTreeStats CalcObbTreeStats(const ObbTree& tree) {
  ObbTreeStats stats;
  stats.samples = static_cast<int>(tree.samples.size());
  for (int i = 0; i < tree.depth(); ++i) {
    const int nodes = static_cast<int>(tree.levels[i].size());
    stats.nodes_per_level.push_back(nodes);
    if (i + 1 < tree.depth())
      stats.branching_mean.push_back(static_cast<double>(tree.levels[i + 1].size()) / nodes);
  }
  const std::vector<ObbTreeNode>& leaves = tree.levels.back();
  stats.leaf_points_min = leaves[0].sample_count;
  stats.leaf_points_max = leaves[0].sample_count;
  double sum = 0.0;
  for (const ObbTreeNode& leaf : leaves) {
    stats.leaf_points_min = std::min(stats.leaf_points_min, leaf.sample_count);
    stats.leaf_points_max = std::max(stats.leaf_points_max, leaf.sample_count);
    for (int s = leaf.first_sample; s < leaf.first_sample + leaf.sample_count; ++s) {
      const double d = DistanceToObbSurface(leaf.box, tree.samples[s].p_MS);
      sum += d;
      stats.error_max = std::max(stats.error_max, d);
    }
  }
  stats.leaf_points_mean = static_cast<double>(stats.samples) / leaves.size();
  stats.error_mean = sum / stats.samples;
  return stats;
}

}  // namespace clampsim::clamp
