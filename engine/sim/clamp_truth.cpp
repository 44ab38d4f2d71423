#include "sim/clamp_truth.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/error.h"
#include "common/format.h"

namespace clampsim::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

void CheckField(double v, double lo, double hi, bool lo_open, const std::string& context,
                const char* field, const char* unit) {
  if (std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi) return;
  throw Error(context + ": field '" + field + "' = " + FormatExact(v) + " " + unit +
              " must be a finite number in " + (lo_open ? "(" : "[") + FormatExact(lo) + ", " +
              FormatExact(hi) + "]");
}

// A normal force on a body part: who pushes, the unit direction of the force on the part,
// its magnitude.
struct Push {
  std::string what;
  bool robot = false;
  Eigen::Vector3d d_W;
  double force = 0;
  const std::string* area = nullptr;  // a robot link's: the body area it presses
};

}  // namespace

void CheckClampTruthOptions(const ClampTruthOptions& o, const std::string& context) {
  CheckField(o.angle, kPi / 2, kPi, true, context, "angle", "rad");
  CheckField(o.min_force, 0, 1e6, false, context, "min_force", "N");
  CheckField(o.release_fraction, 0, 1, false, context, "release_fraction", "(of min_force)");
  CheckField(o.horizon, 0, 1e6, false, context, "horizon", "s");
}

const std::string& ClampTruth::JudgedAs(const std::string& name) const {
  const auto it = judged_as_.find(name);
  return it == judged_as_.end() ? name : it->second;
}

ClampTruth::ClampTruth(const ClampTruthOptions& options, double dt, NamePredicate is_robot_link,
                       NamePredicate is_environment, std::map<std::string, std::string> regions,
                       NameMap judged_as)
    : options_(options),
      dt_(dt),
      horizon_steps_(std::llround(options.horizon / dt)),
      is_robot_link_(std::move(is_robot_link)),
      is_environment_(std::move(is_environment)),
      regions_(std::move(regions)),
      judged_as_(std::move(judged_as)) {
  CheckClampTruthOptions(options, "clamp truth");
  Demand(dt > 0 && std::isfinite(dt), "clamp truth: dt = " + FormatExact(dt));
}

void ClampTruth::Update(std::int64_t step, const std::vector<contact::PairReport>& pairs,
                        const std::vector<PartSupport>& supports,
                        const std::vector<std::string>* flagged_links) {
  // (contact report, supports) => the normal forces on every body part, above the release
  // floor (a part not yet clamped needs min_force, below)
  std::map<std::string, std::vector<Push>> pushes;
  const double floor = options_.release_fraction * options_.min_force;
  for (const contact::PairReport& r : pairs) {
    if (!(r.normal_force >= floor) || r.normal_force <= 0) continue;
    const bool link_is_robot = is_robot_link_(r.link);
    if (link_is_robot && !is_environment_(r.part))  // robot link on body part `part`
      pushes[JudgedAs(r.part)].push_back({r.link, true, -r.n_W, r.normal_force, &r.body_area});
    else if (!link_is_robot && is_environment_(r.part))  // body part `link` on environment
      pushes[JudgedAs(r.link)].push_back({r.part, false, r.n_W, r.normal_force});
  }
  for (const PartSupport& s : supports)
    if (s.force >= floor && s.force > 0) pushes[s.part].push_back({s.what, false, s.d_W, s.force});
  for (auto& [name, state] : parts_) state = PartState{false, 0, nullptr, state.episode};

  // (pushes) => clamped parts, their force, links and counterparts; episodes opened, extended
  const double cos_max = std::cos(options_.angle);
  bool any_clamped = false;
  for (const auto& [part, list] : pushes) {
    PartState& state = parts_[part];
    // Hysteresis: an episode starts at min_force and lasts down to the release force.
    const double at_least = state.episode >= 0 ? floor : options_.min_force;
    std::set<std::string> links, against;
    for (const Push& a : list) {
      if (!a.robot || !(a.force >= at_least)) continue;
      for (const Push& b : list) {
        if (&a == &b || (b.robot && b.what == a.what) || !(b.force >= at_least)) continue;
        if (a.d_W.dot(b.d_W) > cos_max) continue;  // angle <= threshold: not opposing
        state.clamped = true;
        const double squeeze = std::min(a.force, b.force);
        if (squeeze > state.force) {  // pushes have positive forces: the first one sets it
          state.force = squeeze;
          state.area = a.area;
        }
        links.insert(a.what);
        if (b.robot) links.insert(b.what);  // squeezed between two links: each is the other's
        against.insert(b.what);
      }
    }
    if (!state.clamped) continue;
    any_clamped = true;
    if (state.episode < 0) {
      ClampEpisode e;
      e.part = part;
      const auto region = regions_.find(part);
      if (region != regions_.end()) e.region = region->second;
      e.start_step = step;
      e.peak_step = step;
      if (flagged_links) {  // the monitor's flags of the step before
        for (const std::string& l : links) {
          const auto f = flag_start_.find(l);
          if (f == flag_start_.end()) continue;
          if (!e.flagged_before || f->second < e.flag_start_step) e.flag_start_step = f->second;
          e.flagged_before = true;
        }
        ++record_.clamps;
        ++(e.flagged_before ? record_.flagged : record_.missed);
      }
      state.episode = static_cast<int>(episodes_.size());
      episodes_.push_back(e);
    }
    ClampEpisode& e = episodes_[state.episode];
    e.links.insert(links.begin(), links.end());
    e.against.insert(against.begin(), against.end());
    if (state.force > e.peak_force) {
      e.peak_force = state.force;
      e.peak_step = step;
      e.body_area = state.area ? *state.area : std::string();
    }
  }
  for (auto& [name, state] : parts_) {
    if (state.clamped || state.episode < 0) continue;
    episodes_[state.episode].end_step = step;
    state.episode = -1;
  }

  // (this step's flags, clamps) => flagged runs, false alarms
  if (!flagged_links) return;
  has_monitor_ = true;
  std::map<std::string, std::int64_t> starts;
  for (const std::string& l : *flagged_links) {
    const auto f = flag_start_.find(l);
    starts[l] = f == flag_start_.end() ? step : f->second;
  }
  flag_start_ = std::move(starts);
  while (!pending_.empty() && pending_.front() + horizon_steps_ < step) {
    ++record_.false_alarm_steps;
    pending_.pop_front();
  }
  if (any_clamped) pending_.clear();  // all within the horizon of this clamp
  if (!flagged_links->empty()) {
    ++record_.flagged_steps;
    if (!any_clamped) pending_.push_back(step);
  }
  record_.pending_steps = static_cast<std::int64_t>(pending_.size());
}

bool ClampTruth::clamped(const std::string& part) const {
  const auto it = parts_.find(part);
  return it != parts_.end() && it->second.clamped;
}

double ClampTruth::force(const std::string& part) const {
  const auto it = parts_.find(part);
  return it == parts_.end() ? 0.0 : it->second.force;
}

}  // namespace clampsim::sim
