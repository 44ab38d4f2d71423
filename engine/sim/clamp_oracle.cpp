#include "sim/clamp_oracle.h"

#include <cmath>
#include <memory>
#include <random>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "common/error.h"

namespace clampsim::sim {
namespace {

// The environment's samples in W, bucketed in a uniform grid of cubes of side h.
class SampleGrid {
 public:
  SampleGrid(const std::vector<ClampMonitor::EnvTree>& trees, double h) : h_(h) {
    for (const ClampMonitor::EnvTree& t : trees)
      for (const clamp::SurfaceSample& s : t.tree->samples) {
        const Eigen::Vector3d p = t.X_WE * s.p_MS;
        cells_[Key(Cell(p))].push_back(static_cast<int>(p_W_.size()));
        p_W_.push_back(p);
        n_W_.push_back(t.X_WE.linear() * s.n_M);
      }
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

 private:
  Eigen::Vector3i Cell(const Eigen::Vector3d& p) const {
    return (p / h_).array().floor().cast<int>();
  }
  static std::int64_t Key(const Eigen::Vector3i& c) {
    return ((std::int64_t(c.x()) + (1 << 20)) << 42) | ((std::int64_t(c.y()) + (1 << 20)) << 21) |
           (std::int64_t(c.z()) + (1 << 20));
  }
  double h_;
  std::vector<Eigen::Vector3d> p_W_, n_W_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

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
  double h = 0;  // grid side: the largest size_max any link sees, found at the first check
  std::unique_ptr<SampleGrid> grid;
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Eigen::Isometry3d> X_WL;
  std::vector<Eigen::Matrix<double, 6, 1>> V_WL;
  ClampOracleResult result;
  constexpr double kDt = 1e-3;
  for (std::int64_t c = 0; c < options.configurations; ++c) {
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
    for (int l = 0; l < num_links; ++l) {
      const LinkClampState& s = monitor->links()[l];
      const clamp::ObbTree* tree = monitor->link_tree(l);
      if (!s.monitored || !tree || s.limits.empty()) continue;
      ++result.link_checks;
      if (s.danger) {
        ++result.flagged;
        continue;
      }
      const double s_min = s.limits.size_min, s_max = s.limits.size_max;
      if (!grid || s_max > h) {
        h = s_max;
        grid = std::make_unique<SampleGrid>(monitor->env_trees(), h);
      }
      const Eigen::Vector3d o = X_WL[l].translation(), v_o = V_WL[l].head<3>(),
                            w = V_WL[l].tail<3>();
      bool near = false;
      for (const clamp::SurfaceSample& sample : tree->samples) {
        const Eigen::Vector3d p = X_WL[l] * sample.p_MS;
        const Eigen::Vector3d n_p = X_WL[l].linear() * sample.n_M;
        const Eigen::Vector3d v = v_o + w.cross(p - o);
        if (eo.link_normals && n_p.dot(v) < 0) continue;
        const bool hit = grid->AnyNear(p, eo.distance ? s_max : -1, [&](int i) {
          const Eigen::Vector3d d = grid->p(i) - p;
          if (eo.distance) {
            const double dist = d.norm();
            if (dist > s_max || dist < s_min) return false;
            near = true;
          }
          if (eo.direction && d.dot(v) < 0) return false;
          if (eo.env_normals && grid->n(i).dot(v) > 0) return false;
          return true;
        });
        if (hit) {
          ++result.misses;
          if (result.first_miss.empty()) {
            std::ostringstream m;
            m.precision(17);
            m << "configuration " << c << ", link " << robot.links[l].name << ", q = ("
              << q.transpose() << "), qdot = (" << qdot.transpose() << "), sample at ("
              << p.transpose() << ")";
            result.first_miss = m.str();
          }
          break;
        }
      }
      result.near_safe += near;
    }
  }
  return result;
}

}  // namespace clampsim::sim
