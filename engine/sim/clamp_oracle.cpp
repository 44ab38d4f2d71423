#include "sim/clamp_oracle.h"

#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "common/error.h"
#include "common/interrupt.h"

namespace clampsim::sim {
namespace {

// Surface samples in W with their normals and velocities, bucketed in a uniform grid of cubes
// of side h: the environment's (at rest) or one link's at a configuration.
class SampleGrid {
 public:
  explicit SampleGrid(double h) : h_(h) {}
  void Add(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& v) {
    cells_[Key(Cell(p))].push_back(static_cast<int>(p_W_.size()));
    p_W_.push_back(p);
    n_W_.push_back(n);
    v_W_.push_back(v);
  }
  double h() const { return h_; }
  // Calls f(index) for every sample in the cells within `radius` of p (all with radius < 0).
  template <typename F>
  bool AnyNear(const Eigen::Vector3d& p, double radius, F f) const {
    if (radius < 0) {
      for (size_t i = 0; i < p_W_.size(); ++i)
        if (f(static_cast<int>(i))) return true;
      return false;
    }
    const Eigen::Vector3i lo = Cell(p - Eigen::Vector3d::Constant(radius));
    const Eigen::Vector3i hi = Cell(p + Eigen::Vector3d::Constant(radius));
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) {
          const auto it = cells_.find(Key({x, y, z}));
          if (it == cells_.end()) continue;
          for (int i : it->second)
            if (f(i)) return true;
        }
    return false;
  }
  const Eigen::Vector3d& p(int i) const { return p_W_[i]; }
  const Eigen::Vector3d& n(int i) const { return n_W_[i]; }
  const Eigen::Vector3d& v(int i) const { return v_W_[i]; }

 private:
  Eigen::Vector3i Cell(const Eigen::Vector3d& p) const {
    return (p / h_).array().floor().cast<int>();
  }
  static std::int64_t Key(const Eigen::Vector3i& c) {
    return ((std::int64_t(c.x()) + (1 << 20)) << 42) | ((std::int64_t(c.y()) + (1 << 20)) << 21) |
           (std::int64_t(c.z()) + (1 << 20));
  }
  double h_;
  std::vector<Eigen::Vector3d> p_W_, n_W_, v_W_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

std::unique_ptr<SampleGrid> EnvironmentGrid(const std::vector<ClampMonitor::EnvTree>& trees,
                                            double h) {
  auto grid = std::make_unique<SampleGrid>(h);
  for (const ClampMonitor::EnvTree& t : trees)
    for (const clamp::SurfaceSample& s : t.tree->samples)
      grid->Add(t.X_WE * s.p_MS, t.X_WE.linear() * s.n_M, Eigen::Vector3d::Zero());
  return grid;
}

// A link's samples at its pose and twist: point, normal, velocity v_WLo + w_WL x (p - o).
struct LinkSamples {
  const clamp::ObbTree* tree;
  const Eigen::Isometry3d& X_WL;
  const Eigen::Matrix<double, 6, 1>& V_WL;
  template <typename F>
  void ForEach(F f) const {
    const Eigen::Vector3d o = X_WL.translation(), v_o = V_WL.head<3>(), w = V_WL.tail<3>();
    for (const clamp::SurfaceSample& s : tree->samples) {
      const Eigen::Vector3d p = X_WL * s.p_MS;
      if (f(p, Eigen::Vector3d(X_WL.linear() * s.n_M), Eigen::Vector3d(v_o + w.cross(p - o))))
        return;
    }
  }
};

// Whether a link sample (p, n_p, v_p) and a partner sample, with the velocity of the first
// relative to the second, pass every condition of the early-outs switched on: the distance
// within [s_min, s_max], the partner not behind along the motion, the link's normal not facing
// away from it, the partner's normal not facing along it. `near` is set when the distance
// condition alone holds.
bool DangerousPair(const clamp::EarlyOutSwitches& eo, const ZoneLimits& limits,
                   const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& n_q,
                   const Eigen::Vector3d& v, bool* near) {
  const Eigen::Vector3d d = q - p;
  if (eo.distance) {
    const double dist = d.norm();
    if (dist > limits.size_max || dist < limits.size_min) return false;
    *near = true;
  }
  if (eo.direction && d.dot(v) < 0) return false;
  if (eo.env_normals && n_q.dot(v) > 0) return false;
  return true;
}

std::string Describe(std::int64_t c, const std::string& what, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& qdot, const Eigen::Vector3d& p) {
  std::ostringstream m;
  m.precision(17);
  m << "configuration " << c << ", " << what << ", q = (" << q.transpose() << "), qdot = ("
    << qdot.transpose() << "), sample at (" << p.transpose() << ")";
  return m.str();
}

}  // namespace

ClampOracleResult RunClampOracle(ClampMonitor* monitor, const robot::RigidModel& model,
                                 const ClampOracleOptions& options) {
  const std::string ctx = "clamp oracle";
  if (options.configurations < 0) throw Error(ctx + ": configurations must be >= 0");
  if (!(options.qdot_max >= 0) || !std::isfinite(options.qdot_max))
    throw Error(ctx + ": qdot_max must be a finite number >= 0 rad/s");
  const robot::RobotDescription& robot = model.description();
  const int n = robot.num_dofs();
  for (int i = 0; i < n; ++i) {
    const robot::JointDescription& j = robot.movable_joint(i);
    if (!(j.q_max > j.q_min) || !std::isfinite(j.q_max - j.q_min))
      throw Error(ctx + ": joint '" + j.name + "' has no finite limits");
  }
  const clamp::EarlyOutSwitches& eo = monitor->options().identification.early_outs;
  const int num_links = static_cast<int>(monitor->links().size());
  // Grid side: the largest size_max any link sees, found at the first check.
  std::unique_ptr<SampleGrid> env_grid;
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Eigen::Isometry3d> X_WL;
  std::vector<Eigen::Matrix<double, 6, 1>> V_WL;
  ClampOracleResult result;
  constexpr double kDt = 1e-3;
  for (std::int64_t c = 0; c < options.configurations; ++c) {
    ThrowIfInterrupted();  // 1e8 configurations take hours: a signal ends them at once
    Eigen::VectorXd q(n), qdot(n);
    for (int i = 0; i < n; ++i) {
      const robot::JointDescription& j = robot.movable_joint(i);
      q(i) = j.q_min + (j.q_max - j.q_min) * unit(rng);
      qdot(i) = options.qdot_max * (2 * unit(rng) - 1);
    }
    monitor->Reset();
    monitor->Evaluate(model, q - kDt * qdot, qdot);
    monitor->Evaluate(model, q, qdot);
    model.CalcLinkMotions(q, qdot, &X_WL, &V_WL);
    ++result.configurations;
    auto miss = [&](std::int64_t* count, const std::string& what, const Eigen::Vector3d& p) {
      ++*count;
      ++result.misses;
      if (result.first_miss.empty()) result.first_miss = Describe(c, what, q, qdot, p);
    };
    // Every link called safe against the environment's samples.
    for (int l = 0; l < num_links; ++l) {
      const LinkClampState& s = monitor->links()[l];
      const clamp::ObbTree* tree = monitor->link_tree(l);
      if (!s.monitored || !tree || s.limits.empty()) continue;
      ++result.link_checks;
      if (s.danger) {
        ++result.flagged;
        continue;
      }
      if (!env_grid || s.limits.size_max > env_grid->h())
        env_grid = EnvironmentGrid(monitor->env_trees(), s.limits.size_max);
      const double radius = eo.distance ? s.limits.size_max : -1;
      bool near = false;
      LinkSamples{tree, X_WL[l], V_WL[l]}.ForEach(
          [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n_p, const Eigen::Vector3d& v) {
            if (eo.link_normals && n_p.dot(v) < 0) return false;
            const bool hit = env_grid->AnyNear(p, radius, [&](int i) {
              return DangerousPair(eo, s.limits, p, env_grid->p(i), env_grid->n(i), v, &near);
            });
            if (hit) miss(&result.env_misses, "link " + robot.links[l].name, p);
            return hit;
          });
      result.near_safe += near;
    }
    // Every link pair the monitor evaluated and called safe: the samples of the first against
    // those of the second, with relative velocities.
    std::vector<std::unique_ptr<SampleGrid>> link_grids(num_links);
    const std::vector<int> pair_danger = monitor->pair_danger();
    for (size_t k = 0; k < pair_danger.size(); ++k) {
      const auto [a, b] = monitor->link_pairs()[k];
      const ZoneLimits limits =
          CombineZoneLimits(monitor->links()[a].limits, monitor->links()[b].limits);
      if (limits.empty() || pair_danger[k] != 0) continue;
      ++result.pair_checks;
      std::unique_ptr<SampleGrid>& grid = link_grids[b];
      if (!grid || grid->h() < limits.size_max) {
        grid = std::make_unique<SampleGrid>(limits.size_max);
        LinkSamples{monitor->link_tree(b), X_WL[b], V_WL[b]}.ForEach(
            [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n_p, const Eigen::Vector3d& v) {
              grid->Add(p, n_p, v);
              return false;
            });
      }
      const double radius = eo.distance ? limits.size_max : -1;
      bool near = false;
      LinkSamples{monitor->link_tree(a), X_WL[a], V_WL[a]}.ForEach(
          [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n_p, const Eigen::Vector3d& v_p) {
            const bool hit = grid->AnyNear(p, radius, [&](int i) {
              const Eigen::Vector3d v = v_p - grid->v(i);
              if (eo.link_normals && n_p.dot(v) < 0) return false;
              return DangerousPair(eo, limits, p, grid->p(i), grid->n(i), v, &near);
            });
            if (hit)
              miss(&result.pair_misses,
                   "link pair " + robot.links[a].name + " - " + robot.links[b].name, p);
            return hit;
          });
      result.pair_near_safe += near;
    }
  }
  return result;
}

}  // namespace clampsim::sim
