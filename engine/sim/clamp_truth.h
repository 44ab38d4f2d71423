#pragma once
// Ground truth for clamping, from the step's contact report (Simulation::Contacts()): a body
// part is clamped when a robot link presses it while it also bears on something that pushes
// back: an environment part, another robot link, or a support named by the caller (a human
// segment pressed past its joint's range bears on its parent through the joint). Consecutive clamped steps form
// one episode. With a clamp monitor in the run, the truth also scores the monitor: for each
// true clamp whether its links were flagged before it began and how long before (lead time),
// and the steps flagged with no clamp following within a horizon.
//
// Conventions (engine/contact/contact_model.h): in a PairReport, n_W points from `part` into
// `link` and the normal force on `link` is +normal_force n_W. So on a body part P the normal
// force of a robot link (P is `part`) points along -n_W, and that of an environment part (P is
// `link`) along +n_W.
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "contact/contact_model.h"

namespace clampsim::sim {

struct ClampTruthOptions {
  // Two normal forces on a part oppose when the angle between their directions exceeds this,
  // rad. 135 deg: the robot's force then has at least as much component against the other
  // force (squeezing the part) as along the other contact's surface (pushing the part along
  // it); a part pushed sideways while resting on the floor (90 deg) is not clamped.
  double angle = 0.75 * 3.14159265358979323846;
  // Each of the two normal forces must reach this, N, so that grazing contact does not count.
  // 1 N: far below the smallest ISO/TS 15066 force limit (65 N, face), far above the
  // contact law's force at a grazing touch.
  double min_force = 1.0;
  // Hysteresis: once a part is clamped, its episode lasts while the opposing forces stay at
  // or above release_fraction x min_force (0.5 N by default), so a steady press near
  // min_force whose force ripples across it is one episode, not many. 1: no hysteresis.
  double release_fraction = 0.5;
  // A step the monitor flags is a false alarm when no clamp is under way at it or begins
  // within this time after it, s.
  double horizon = 1.0;
};
// Throws Error naming `context`, the field and its value unless angle in (pi/2, pi],
// min_force in [0, 1e6] N, release_fraction in [0, 1] and horizon in [0, 1e6] s (all finite).
void CheckClampTruthOptions(const ClampTruthOptions& o, const std::string& context);

// Something a body part bears on besides the contact report's pairs: `what` pushes on `part`
// with `force` N along the unit direction `d_W` (the force on the part): a segment pressed
// past its joint's range, the joint's stop on it (Simulation::HumanJointLimitSupports).
struct PartSupport {
  std::string part, what;
  Eigen::Vector3d d_W = Eigen::Vector3d::UnitZ();
  double force = 0;
};

// One clamp of one body part: its consecutive clamped steps.
struct ClampEpisode {
  std::string part;
  std::string region;               // the part's ISO/TS 15066 region, as placed
  // The ISO/TS 15066 body area (PairReport::body_area) the squeezing link pressed at the
  // episode's peak; "" for a part without areas.
  std::string body_area;
  std::set<std::string> links;      // robot links pressing the part (any step of the episode)
  std::set<std::string> against;    // environment parts, other links or supports it bore on
  std::int64_t start_step = 0;
  // The first step no longer clamped (a force below the release force or no opposing pair);
  // none while it lasts.
  std::optional<std::int64_t> end_step;
  // Peak clamping force, N: at each step, over the opposing pairs, the smaller of the two
  // normal forces (the force both sides squeeze with; the excess of the larger one goes into
  // the part's mount or its motion); its largest value over the episode, and when.
  double peak_force = 0;
  std::int64_t peak_step = 0;
  // The monitor's record (only with a monitor): an involved link was flagged at the step
  // before the clamp began; the flagged interval is that link's run of consecutive flagged
  // steps reaching that step, and the lead time is start - flag_start.
  bool flagged_before = false;
  std::int64_t flag_start_step = 0;  // valid when flagged_before
};

// The monitor against the truth so far.
struct MonitorRecord {
  std::int64_t flagged_steps = 0;      // steps with any link flagged
  std::int64_t false_alarm_steps = 0;  // flagged, no clamp under way or beginning within horizon
  std::int64_t pending_steps = 0;      // flagged, horizon not yet over and no clamp since
  int clamps = 0, flagged = 0, missed = 0;  // true clamps; flagged before; not flagged before
};

class ClampTruth {
 public:
  // `is_robot_link` and `is_environment` tell which names in a PairReport are robot links
  // and environment parts; every other name is a body part (a box part or a human segment).
  // `regions` gives a body part's region by name (parts without an entry get "").
  // dt: the control period, s. `judged_as` maps a body-part name of the report to the part
  // that is judged (a human's geometries to their segment, one rigid body); empty: as named.
  using NamePredicate = std::function<bool(const std::string&)>;
  using NameMap = std::map<std::string, std::string>;
  ClampTruth(const ClampTruthOptions& options, double dt, NamePredicate is_robot_link,
             NamePredicate is_environment, std::map<std::string, std::string> regions,
             NameMap judged_as = {});

  const ClampTruthOptions& options() const { return options_; }
  // One control step: the contact report on the state of `step`, extra supports, and the
  // links the monitor flags at this step (nullptr: no monitor in the run).
  void Update(std::int64_t step, const std::vector<contact::PairReport>& pairs,
              const std::vector<PartSupport>& supports,
              const std::vector<std::string>* flagged_links);

  // This step's verdict on a part (not clamped, 0 N when the part was never reported).
  bool clamped(const std::string& part) const;
  double force(const std::string& part) const;
  const std::vector<ClampEpisode>& episodes() const { return episodes_; }
  bool has_monitor() const { return has_monitor_; }
  const MonitorRecord& monitor_record() const { return record_; }
  double dt() const { return dt_; }

 private:
  struct PartState {
    bool clamped = false;
    double force = 0;
    const std::string* area = nullptr;  // the body area of the push giving `force`
    int episode = -1;  // index into episodes_ while clamped
  };
  ClampTruthOptions options_;
  double dt_;
  std::int64_t horizon_steps_;
  NamePredicate is_robot_link_, is_environment_;
  std::map<std::string, std::string> regions_;
  NameMap judged_as_;
  const std::string& JudgedAs(const std::string& name) const;
  std::map<std::string, PartState> parts_;
  std::vector<ClampEpisode> episodes_;
  bool has_monitor_ = false;
  std::map<std::string, std::int64_t> flag_start_;  // links flagged last step: their run's start
  std::deque<std::int64_t> pending_;                // flagged steps not yet followed by a clamp
  MonitorRecord record_;
};

// --- In a simulation (truth_signals.cpp) ---
class Simulation;
// The truth over `sim`'s robot links, environment parts and body parts (their regions).
std::unique_ptr<ClampTruth> MakeClampTruth(const Simulation& sim, const ClampTruthOptions& options);
// One step from sim.Contacts(), the human's joints pressed past their range
// (Simulation::HumanJointLimitSupports) and, with a clamp monitor, the links it flags now.
void UpdateClampTruth(const Simulation& sim, ClampTruth* truth);
// The geometries of a held base (fixed_joints "base": the trunk and the segments fixed to it,
// part of Ground), empty without one. The truth cannot judge them: they cannot be pushed away,
// and their own contacts with the scene exert no force and are not in the contact report.
std::set<std::string> HeldBaseGeometries(const Simulation& sim);
// The warning for the step's first robot link pressing one of `held` with at least `min_force`
// (N), or "" when none does: it names the link, the geometry, the force and the time, and
// says why the clamp truth does not judge it and what to use instead.
std::string HeldBasePressWarning(const Simulation& sim, const std::set<std::string>& held,
                                 double min_force);

}  // namespace clampsim::sim
