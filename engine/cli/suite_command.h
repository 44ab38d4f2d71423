#pragma once
// `clampsim suite`: runs every thesis script (scripts/thesis/*.lua), each as its own
// `clampsim run SCRIPT --out DIR/<name>` process so that one failing script does not stop the
// others, draws the figures the report spec names from the scripts' CSVs, and writes
// DIR/REPORT.md: per thesis table and figure the thesis' value next to ours, with a comment.
// With jobs > 1 up to that many runs go at once, the longest expected first (the wall times of
// the previous run's DIR/<name>/suite_run.json); output and report keep the spec's order.
// The spec (scripts/thesis/report_spec.json) lists per script its section, its quick-mode
// `--set`s, its plots and its rows {quantity, thesis, source, key, unit, comment}.
#include <string>
#include <vector>

namespace clampsim::cli {

struct SuiteOptions {
  std::string exe;                  // the clampsim executable the runs start
  std::string out_dir = "out/thesis";
  std::string scripts_dir;          // default: scripts/thesis (as given, else in the source tree)
  std::string spec;                 // default: <scripts_dir>/report_spec.json
  bool quick = false;               // each script's short version (the spec's "quick" sets)
  bool report_only = false;         // no runs: REPORT.md from the folders' suite_run.json
  std::vector<std::string> only;    // script names (file names without .lua); empty: all
  int jobs = 1;                     // runs at a time (>= 1); 1: one after another in spec order
};

// The default of --jobs: the number of cores (std::thread::hardware_concurrency), at least 1.
int DefaultSuiteJobs();

// --jobs N: an integer from 1 to 9999, else clampsim::Error naming the option and the text.
int ParseSuiteJobs(const std::string& text);

// Returns the process exit code: 0 when every script ran and every figure was drawn. Per-script
// and total wall times go to stdout. Throws clampsim::Error for a bad spec or an unknown name.
int RunSuite(const SuiteOptions& options);

}  // namespace clampsim::cli
