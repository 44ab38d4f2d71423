// The clamp truth in the simulation: made over the scene's names, updated in the samples stage
// from the step's contact report and the monitor's flags, and its log signals
// truth.<part>.clamped (0/1) and truth.<part>.force (N).
#include <algorithm>
#include <memory>
#include <set>
#include <string>

#include "common/error.h"
#include "common/format.h"
#include "sim/clamp_truth.h"
#include "sim/signals.h"
#include "sim/simulation.h"

namespace clampsim::sim {
namespace {

// The segment whose body `seg` is part of: itself, or its nearest ancestor across fixed joints
// (the trunk, parent -1, when every joint up to it is fixed).
const human::Segment& MovingAncestor(const std::vector<human::Segment>& segments,
                                     const human::Segment& seg) {
  const human::Segment* body = &seg;
  while (body->fixed && body->parent >= 0) body = &segments[body->parent];
  return *body;
}

}  // namespace

std::unique_ptr<ClampTruth> MakeClampTruth(const Simulation& sim,
                                           const ClampTruthOptions& options) {
  std::set<std::string> links, environment;
  for (const robot::LinkDescription& l : sim.robot().description().links) links.insert(l.name);
  for (const contact::EnvironmentPart& e : sim.environment()) environment.insert(e.name);
  std::map<std::string, std::string> regions;
  for (const BodyPartSpec& b : sim.body_parts()) regions[b.name] = b.region.name;
  // A human segment is one rigid body with several geometries (the palm and the fingers of a
  // hand): it is clamped when a link presses one of them while another bears on the wall, so
  // the truth judges segments, under the segment's name. A segment beyond a fixed joint is part
  // of its parent's body (engine/human/README.md, fixed_joints): its geometries count as the
  // nearest moving ancestor's (an upper arm held to the trunk pressed while the thorax bears on
  // the wall is a clamp of the trunk).
  ClampTruth::NameMap segment_of;
  if (const HumanSpec* h = sim.human()) {
    const std::vector<human::Segment>& segments = h->model.segments;
    for (const human::Segment& seg : segments) {
      const human::Segment* body = &MovingAncestor(segments, seg);
      for (const human::SegmentGeometry& g : seg.geometries) {
        if (body == &seg) regions[seg.name] = g.region;
        segment_of[g.name] = body->name;
      }
    }
  }
  return std::make_unique<ClampTruth>(
      options, sim.options().dt, [links](const std::string& n) { return links.count(n) > 0; },
      [environment](const std::string& n) { return environment.count(n) > 0; },
      std::move(regions), std::move(segment_of));
}

void UpdateClampTruth(const Simulation& sim, ClampTruth* truth) {
  const ClampMonitor* monitor = sim.clamp_monitor();
  std::vector<std::string> flagged;
  if (monitor) {
    const auto& names = sim.robot().description().links;
    for (size_t l = 0; l < monitor->links().size(); ++l)
      if (monitor->links()[l].danger) flagged.push_back(names[l].name);
  }
  // A segment pressed past a joint's range bears on its parent through the joint.
  truth->Update(sim.step_count(), sim.Contacts(), sim.HumanJointLimitSupports(),
                monitor ? &flagged : nullptr);
}

std::set<std::string> HeldBaseGeometries(const Simulation& sim) {
  std::set<std::string> held;
  const HumanSpec* h = sim.human();
  if (!h || !h->model.base_fixed) return held;
  const std::vector<human::Segment>& segments = h->model.segments;
  for (const human::Segment& seg : segments) {
    if (MovingAncestor(segments, seg).parent >= 0) continue;  // a free joint on its way: moves
    for (const human::SegmentGeometry& g : seg.geometries) held.insert(g.name);
  }
  return held;
}

std::string HeldBasePressWarning(const Simulation& sim, const std::set<std::string>& held,
                                 double min_force) {
  if (held.empty()) return "";
  const std::vector<robot::LinkDescription>& links = sim.robot().description().links;
  for (const contact::PairReport& r : sim.Contacts()) {
    if (!(r.normal_force >= min_force) || !held.count(r.part)) continue;
    if (std::none_of(links.begin(), links.end(),
                     [&](const robot::LinkDescription& l) { return l.name == r.link; }))
      continue;
    return "sim:human: " + r.link + " presses '" + r.part + "' with " +
           FormatExact(r.normal_force) + " N at t = " + FormatExact(sim.time()) +
           " s, a segment of the held base (fixed_joints \"base\"): it cannot be pushed away, "
           "and its contacts with the scene exert no force and are not reported, so the clamp "
           "truth does not judge it; stand the person on the compliant base (leave \"base\" out "
           "of fixed_joints) where the robot presses the trunk";
  }
  return "";
}

SignalProvider TruthSignals() {
  SignalProvider p;
  p.patterns = {"truth.<part>.<clamped|force>"};
  p.bases = {"truth"};
  p.resolve = [](const Simulation& sim, const std::string& name) {
    const size_t dot = name.find('.');
    const size_t last = name.rfind('.');
    const std::string part = dot == last ? "" : name.substr(dot + 1, last - dot - 1);
    const std::string field = dot == last ? "" : name.substr(last + 1);
    std::string known;
    bool found = false;
    for (const BodyPartSpec& b : sim.body_parts()) {
      found = found || b.name == part;
      known += (known.empty() ? "" : ", ") + b.name;
    }
    if (const HumanSpec* h = sim.human())
      for (const human::Segment& seg : h->model.segments) {  // the truth judges segments
        found = found || seg.name == part;
        known += (known.empty() ? "" : ", ") + seg.name;
      }
    if (!found)
      throw Error("sim:log: '" + name + "': no body part named '" + part + "' (body parts: " +
                  (known.empty() ? "none" : known) + "; add body parts before sim:log)");
    if (field != "clamped" && field != "force")
      throw Error("sim:log: '" + name + "': unknown truth field '" + field +
                  "' (known: clamped, force)");
    Signal s;
    s.columns = {name};
    const bool clamped = field == "clamped";
    s.fill = [part, clamped](const Simulation& at, double* o) {
      const ClampTruth* t = at.clamp_truth();
      o[0] = !t ? 0.0 : clamped ? (t->clamped(part) ? 1.0 : 0.0) : t->force(part);
    };
    return s;
  };
  return p;
}

}  // namespace clampsim::sim
