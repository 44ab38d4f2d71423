#include "report/iso_ts_15066.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "common/error.h"

namespace clampsim::report {

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "pass";
    case Verdict::kFail: return "fail";
    case Verdict::kNotApplicable: return "n/a";
  }
  return "n/a";
}

ContactEpisode EvaluateEpisode(const std::string& body_part, const IsoLimits& limits,
                               const std::vector<ContactSample>& samples,
                               const std::vector<std::string>& links, double t_end,
                               bool ongoing) {
  if (samples.empty()) throw Error("ISO/TS 15066 episode of '" + body_part + "' has no samples");
  if (!(limits.F_qs > 0))
    throw Error("ISO/TS 15066: body part '" + body_part + "' (region '" + limits.region +
                "') has no F_qs > 0");
  ContactEpisode e;
  e.body_part = body_part;
  e.limits = limits;
  e.links = links;
  std::sort(e.links.begin(), e.links.end());
  e.links.erase(std::unique(e.links.begin(), e.links.end()), e.links.end());
  e.t_start = samples.front().t;
  e.t_end = std::max(t_end, samples.back().t);
  e.duration = e.t_end - e.t_start;
  e.ongoing = ongoing;
  // The phase boundary, with a tolerance so that t_start + 0.5 s on the sample grid is
  // quasi-static whatever the round-off of the sample times.
  const double t_qs = e.t_start + kTransientWindow - 1e-9;
  double qs_sum = 0, pressure_sum = 0;
  int qs_count = 0, pressure_count = 0;
  for (const ContactSample& s : samples) {
    if (s.force > e.peak_force) {
      e.peak_force = s.force;
      e.t_peak = s.t;
    }
    if (s.t < t_qs) {
      e.transient_peak_force = std::max(e.transient_peak_force, s.force);
    } else {
      e.quasi_static_peak_force = std::max(e.quasi_static_peak_force, s.force);
      qs_sum += s.force;
      ++qs_count;
    }
    if (s.area >= kMinPressureArea) {
      const double p = s.normal_force / s.area;
      pressure_sum += p;
      ++pressure_count;
      e.peak_pressure = std::max(e.peak_pressure, p);
    }
  }
  if (e.peak_force == 0) e.t_peak = e.t_start;
  e.transient = e.transient_peak_force <= kTransientFactor * limits.F_qs ? Verdict::kPass
                                                                         : Verdict::kFail;
  if (qs_count > 0) {
    e.quasi_static_mean_force = qs_sum / qs_count;
    e.quasi_static = e.quasi_static_peak_force <= limits.F_qs ? Verdict::kPass : Verdict::kFail;
  }
  if (pressure_count > 0) {
    e.has_pressure = true;
    e.mean_pressure = pressure_sum / pressure_count;
    if (limits.pressure_limit > 0)
      e.pressure = e.mean_pressure <= limits.pressure_limit ? Verdict::kPass : Verdict::kFail;
  }
  e.pass = e.transient != Verdict::kFail && e.quasi_static != Verdict::kFail &&
           e.pressure != Verdict::kFail;
  return e;
}

void IsoMonitor::AddBodyPart(const std::string& name, const IsoLimits& limits) {
  for (const Part& p : parts_)
    if (p.name == name) throw Error("ISO/TS 15066 monitor: two body parts are named '" + name + "'");
  Part p;
  p.name = name;
  p.limits = limits;
  parts_.push_back(std::move(p));
}

void IsoMonitor::Sample(const std::string& part, const ContactSample& sample,
                        const std::vector<std::string>& links) {
  auto it = std::find_if(parts_.begin(), parts_.end(),
                         [&](const Part& p) { return p.name == part; });
  if (it == parts_.end()) throw Error("ISO/TS 15066 monitor: no body part named '" + part + "'");
  if (!links.empty()) {
    it->open.push_back(sample);
    it->open_links.insert(it->open_links.end(), links.begin(), links.end());
    return;
  }
  if (it->open.empty()) return;
  it->closed.push_back(
      EvaluateEpisode(it->name, it->limits, it->open, it->open_links, sample.t, false));
  it->open.clear();
  it->open_links.clear();
}

IsoReport IsoMonitor::Report(double t_end) const {
  IsoReport report;
  for (const Part& p : parts_) {
    report.contacts.insert(report.contacts.end(), p.closed.begin(), p.closed.end());
    if (!p.open.empty())
      report.contacts.push_back(
          EvaluateEpisode(p.name, p.limits, p.open, p.open_links, t_end, true));
  }
  std::stable_sort(report.contacts.begin(), report.contacts.end(),
                   [](const ContactEpisode& a, const ContactEpisode& b) {
                     return a.t_start < b.t_start;
                   });
  for (const ContactEpisode& e : report.contacts) report.pass = report.pass && e.pass;
  return report;
}

std::string OverallVerdict(const IsoReport& report) {
  if (!report.complete) return "incomplete (" + report.incomplete_reason + ")";
  if (report.contacts.empty()) return "no contact";
  return report.pass ? "pass" : "fail";
}

nlohmann::ordered_json ToJson(const IsoReport& report) {
  nlohmann::ordered_json j;
  j["standard"] = "ISO/TS 15066:2016, clause 5.5.5 and Annex A";
  j["transient_window_s"] = kTransientWindow;
  j["transient_factor"] = kTransientFactor;
  // A run without contact, or one that did not finish, proves nothing: no "pass" for them.
  j["verdict"] = OverallVerdict(report);
  j["complete"] = report.complete;
  j["pass"] = report.pass && report.complete && !report.contacts.empty();
  nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
  for (const ContactEpisode& e : report.contacts) {
    nlohmann::ordered_json c;
    c["body_part"] = e.body_part;
    c["region"] = e.limits.region;
    c["links"] = e.links;
    c["t_start"] = e.t_start;
    c["t_end"] = e.t_end;
    c["duration_s"] = e.duration;
    c["ongoing"] = e.ongoing;
    c["peak_force_N"] = e.peak_force;
    c["t_peak"] = e.t_peak;
    c["transient"] = {{"peak_force_N", e.transient_peak_force},
                      {"limit_N", kTransientFactor * e.limits.F_qs},
                      {"verdict", VerdictName(e.transient)}};
    nlohmann::ordered_json qs;
    if (e.quasi_static == Verdict::kNotApplicable) {
      qs["peak_force_N"] = nullptr;
      qs["mean_force_N"] = nullptr;
    } else {
      qs["peak_force_N"] = e.quasi_static_peak_force;
      qs["mean_force_N"] = e.quasi_static_mean_force;
    }
    qs["limit_N"] = e.limits.F_qs;
    qs["verdict"] = VerdictName(e.quasi_static);
    c["quasi_static"] = qs;
    nlohmann::ordered_json p;
    p["mean_Pa"] = e.has_pressure ? nlohmann::ordered_json(e.mean_pressure) : nullptr;
    p["peak_Pa"] = e.has_pressure ? nlohmann::ordered_json(e.peak_pressure) : nullptr;
    p["limit_Pa"] = e.limits.pressure_limit > 0 ? nlohmann::ordered_json(e.limits.pressure_limit)
                                                : nullptr;
    p["verdict"] = VerdictName(e.pressure);
    c["pressure"] = p;
    c["pass"] = e.pass;
    contacts.push_back(c);
  }
  j["contacts"] = contacts;
  return j;
}

std::string FormatTable(const IsoReport& report, size_t max_rows) {
  std::ostringstream out;
  char line[512];
  out << "ISO/TS 15066 (clause 5.5.5, Annex A): " << report.contacts.size()
      << (report.contacts.size() == 1 ? " contact, " : " contacts, ")
      << (report.contacts.empty() || !report.complete ? OverallVerdict(report)
                                                      : report.pass ? "PASS" : "FAIL")
      << "\n";
  if (report.contacts.empty()) return out.str();
  std::snprintf(line, sizeof line, "  %-12s %-22s %8s %8s  %8s %-21s %-21s %-14s %s\n", "part",
                "region", "t_start", "dur s", "peak N", "transient N/limit", "quasi-st. N/limit",
                "mean pres.", "verdict");
  out << line;
  for (size_t i = 0; i < report.contacts.size() && i < max_rows; ++i) {
    const ContactEpisode& e = report.contacts[i];
    char transient[64], qs[64], pressure[32];
    std::snprintf(transient, sizeof transient, "%.1f/%.0f %s", e.transient_peak_force,
                  kTransientFactor * e.limits.F_qs, VerdictName(e.transient));
    if (e.quasi_static == Verdict::kNotApplicable)
      std::snprintf(qs, sizeof qs, "n/a");
    else
      std::snprintf(qs, sizeof qs, "%.1f/%.0f %s", e.quasi_static_peak_force, e.limits.F_qs,
                    VerdictName(e.quasi_static));
    if (!e.has_pressure)
      std::snprintf(pressure, sizeof pressure, "n/a");
    else
      std::snprintf(pressure, sizeof pressure, "%.1f N/cm2 %s", e.mean_pressure * 1e-4,
                    VerdictName(e.pressure));
    std::snprintf(line, sizeof line, "  %-12s %-22s %8.3f %8.3f%s %8.1f %-21s %-21s %-14s %s\n",
                  e.body_part.c_str(), e.limits.region.c_str(), e.t_start, e.duration,
                  e.ongoing ? "+" : " ", e.peak_force, transient, qs, pressure,
                  e.pass ? "PASS" : "FAIL");
    out << line;
  }
  if (report.contacts.size() > max_rows)
    out << "  ... " << report.contacts.size() - max_rows << " more in summary.json\n";
  return out.str();
}

}  // namespace clampsim::report
