#pragma once
// What keeps a run's outputs true when the run does not end normally: the interrupt signals
// (SIGINT, SIGTERM) become a request to stop at the next control step, and a summary already
// written can be amended with the run's true end (interrupted, exited, error after the run).
#include <string>

#include <nlohmann/json.hpp>

namespace clampsim::sim {

// Installs handlers for SIGINT and SIGTERM that only record the signal; the run stops at its
// next control step and writes its outputs. A second signal ends the process at once with the
// default action (for a step that itself does not end).
void InstallInterruptHandlers();
int PendingSignal();                 // the first signal received, or 0
void ClearPendingSignal();           // for tests
std::string SignalName(int signal);  // "SIGINT", "SIGTERM", "signal N"
int SignalExitCode(int signal);      // 128 + signal, as a shell reports it

// How a run really ended, when its summary says otherwise.
struct RunEnd {
  std::string status;  // interrupted, exited, error
  std::string reason;
  int signal = 0;      // interrupted: the signal
  int exit_code = -1;  // exited: the code given to os.exit
};

// Rewrites `out_dir`/summary.json (through a temporary file) with the run's true end: its
// status and reason, the signal or exit code, and an ISO/TS 15066 verdict marked incomplete.
// Does nothing when the folder has no summary.
void AmendSummary(const std::string& out_dir, const RunEnd& end);
// The same on a summary held in memory.
void AmendSummaryJson(nlohmann::ordered_json* summary, const RunEnd& end);

// The files a run writes in its folder (summary.json, log.csv, their temporary files) from an
// earlier run, removed before a new run writes there, so no stale file sits beside new ones.
void RemoveStaleOutputs(const std::string& out_dir);

}  // namespace clampsim::sim
