#include "sim/summary.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"
#include "sim/csv_log.h"
#include "sim/run_guard.h"
#include "sim/simulation.h"

namespace clampsim::sim {
namespace {

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

nlohmann::ordered_json ClampMonitorJson(const Simulation& sim) {
  const ClampMonitor& m = *sim.clamp_monitor();
  nlohmann::ordered_json links = nlohmann::ordered_json::object();
  const robot::RobotDescription& d = sim.robot().description();
  for (size_t l = 0; l < m.links().size(); ++l)
    if (m.links()[l].monitored) links[d.links[l].name] = m.danger_steps()[l];
  return {{"distance", m.options().distance},
          {"depth", m.options().tree.depth},
          {"steps", m.steps()},
          {"time_us_mean", m.time_us_mean()},
          {"time_us_max", m.time_us_max()},
          {"checks_mean", m.checks_mean()},
          {"trees", m.num_trees()},
          {"trees_from_cache", m.trees_from_cache()},
          {"tree_load_s", m.tree_load_s()},
          {"danger_steps", links}};
}

// The clamp truth's episodes (times in s, null for an end that never came) and, with a
// monitor, its record against them (clamp_truth.h has the definitions).
nlohmann::ordered_json ClampTruthJson(const ClampTruth& truth) {
  const double dt = truth.dt();
  const bool scored = truth.has_monitor();
  nlohmann::ordered_json episodes = nlohmann::ordered_json::array();
  for (const ClampEpisode& e : truth.episodes()) {
    const double start = static_cast<double>(e.start_step) * dt;
    nlohmann::ordered_json j = {{"part", e.part},
                                {"region", e.region},
                                {"body_area", e.body_area},
                                {"links", e.links},
                                {"against", e.against},
                                {"start", start},
                                {"end", nullptr},
                                {"peak_force", e.peak_force},
                                {"t_peak", static_cast<double>(e.peak_step) * dt}};
    if (e.end_step) j["end"] = static_cast<double>(*e.end_step) * dt;
    if (scored) {
      j["flagged_before"] = e.flagged_before;
      j["flag_start"] = nullptr;
      j["lead_s"] = nullptr;
      if (e.flagged_before) {
        j["flag_start"] = static_cast<double>(e.flag_start_step) * dt;
        j["lead_s"] = static_cast<double>(e.start_step - e.flag_start_step) * dt;
      }
    }
    episodes.push_back(j);
  }
  const ClampTruthOptions& o = truth.options();
  nlohmann::ordered_json j = {{"angle", o.angle},
                              {"min_force", o.min_force},
                              {"release_fraction", o.release_fraction},
                              {"horizon", o.horizon},
                              {"episodes", episodes}};
  if (scored) {
    const MonitorRecord& r = truth.monitor_record();
    j["monitor"] = {{"clamps", r.clamps},
                    {"flagged_before", r.flagged},
                    {"missed", r.missed},
                    {"flagged_steps", r.flagged_steps},
                    {"false_alarm_steps", r.false_alarm_steps},
                    {"false_alarm_s", static_cast<double>(r.false_alarm_steps) * dt},
                    {"pending_steps", r.pending_steps}};
  }
  return j;
}

}  // namespace

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kNotRun: return "not_run";
    case RunStatus::kRunning: return "running";
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kStopped: return "stopped";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kError: return "error";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kExited: return "exited";
  }
  return "unknown";
}

void WriteSummary(const Simulation& sim) {
  const SimulationOptions& o = sim.options();
  if (o.out_dir.empty()) return;
  WriteFileAtomically((std::filesystem::path(o.out_dir) / "summary.json").string(),
                      SummaryText(sim), "summary");
}

void WriteAbandonedSummary(const std::string& out_dir, const std::string& snapshot, int signal,
                           double grace_s) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(snapshot);
  const double t = j.value("t_end", 0.0);
  j["status"] = RunStatusName(RunStatus::kInterrupted);
  j["reason"] = "interrupted by " + SignalName(signal) + "; the step in progress did not end within " +
                FormatExact(grace_s) + " s, so this summary is the run's state at t = " +
                FormatExact(t) + " s and log.csv holds its rows up to its last flush";
  j["signal"] = SignalName(signal);
  WriteFileAtomically((std::filesystem::path(out_dir) / "summary.json").string(), j.dump(2) + "\n",
                      "summary");
}

std::string SummaryText(const Simulation& sim) {
  const SimulationOptions& o = sim.options();
  nlohmann::ordered_json j;
  j["script"] = o.script;
  j["status"] = RunStatusName(sim.status());
  j["reason"] = sim.stop_reason();
  if (sim.end_signal() != 0) j["signal"] = SignalName(sim.end_signal());
  if (sim.exit_code() >= 0) j["exit_code"] = sim.exit_code();
  j["parameters"] = o.parameters;
  j["seed"] = o.seed;
  j["dt"] = o.dt;
  j["duration"] = o.duration;
  j["t_end"] = sim.time();
  j["steps"] = sim.step_count();
  j["wall_time_s"] = sim.wall_time();
  j["rtf"] = sim.wall_time() > 0 ? sim.time() / sim.wall_time() : 0.0;
  j["render_s"] = sim.render_seconds();
  const Simulation::IntegratorWork work = sim.integrator_work();
  j["integrator"] = {{"method", o.integrator},
                     {"accuracy", o.accuracy},
                     {"max_step", o.max_step > 0 ? o.max_step : o.dt},
                     {"steps", sim.integrator_steps()},
                     {"attempted", work.attempted},
                     {"error_test_failures", work.error_test_failures},
                     {"realizations", work.realizations}};
  if (o.integrator == "fixed") j["integrator"]["substeps"] = static_cast<int64_t>(o.substeps);
  if (sim.has_robot()) {
    const robot::Robot& r = sim.robot();
    j["robot"] = {{"name", r.description().name},
                  {"urdf", r.description().urdf_path},
                  {"joints", r.flexible() ? "flexible" : "rigid"},
                  {"friction", r.options().friction}};
    if (sim.started()) {
      j["final"] = {{"q", ToJson(sim.q())},
                    {"qdot", ToJson(sim.qdot())},
                    {"theta", ToJson(sim.theta())},
                    {"tau_J", ToJson(sim.tau_J())}};
    }
  }
  j["results"] = sim.results();
  if (sim.clamp_monitor()) j["clamp_monitor"] = ClampMonitorJson(sim);
  if (sim.clamp_truth()) j["clamp_truth"] = ClampTruthJson(*sim.clamp_truth());
  if (!sim.body_parts().empty() || sim.human()) j["iso_ts_15066"] = report::ToJson(sim.iso_report());
  if (!sim.log_path().empty()) j["log"] = sim.log_path();
  j["warnings"] = sim.warnings();
  return j.dump(2) + "\n";
}

std::string WriteTable(const std::string& out_dir, const std::string& name,
                       const std::vector<std::string>& columns,
                       const std::vector<std::vector<double>>& rows) {
  if (name.empty() || name.find('/') != std::string::npos || name.find("..") != std::string::npos)
    throw Error("sim:write_csv: '" + name + "' must be a plain file name inside the output folder");
  if (out_dir.empty()) throw Error("sim:write_csv: the simulation has no output folder");
  for (size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != columns.size())
      throw Error("sim:write_csv '" + name + "': row " + std::to_string(r + 1) + " has " +
                  std::to_string(rows[r].size()) + " values for " +
                  std::to_string(columns.size()) + " columns");
  }
  std::filesystem::create_directories(out_dir);
  const std::string path = (std::filesystem::path(out_dir) / name).string();
  // Written beside the target and renamed, so a reader never sees half a table.
  const std::string tmp = TemporaryPathFor(path);
  {
    CsvLog table;
    table.Open(tmp, columns);
    for (const auto& row : rows) table.Row(row);
    table.Close();
  }
  CommitTemporary(tmp, path, "sim:write_csv");
  return path;
}

}  // namespace clampsim::sim
