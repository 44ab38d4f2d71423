#pragma once
// Runs a sweep: every run a separate `clampsim run SCRIPT --set ... --out DIR/runs/<id>`
// process, up to `jobs` at a time. A failing or crashing run does not stop the others; its
// message (summary.json's reason, else the last error line of its stderr) is recorded. A run
// folder holds batch_run.json once its process has ended; a rerun skips the runs whose file
// says "ok" with the same key (script bytes and parameters).
#include <string>
#include <vector>

#include "batch/results.h"
#include "batch/sweep.h"

namespace clampsim::batch {

struct BatchOptions {
  std::string exe;          // the clampsim executable the runs use
  std::string out_dir;      // the sweep's folder: runs/<id>/, results.csv, results.json
  int jobs = 1;
  int shard_k = 1, shard_n = 1;
  bool progress_bar = false;  // one redrawn bar (a terminal); else one line per finished run
  // A grid or list parameter the script never names fails the sweep before any run (a typo
  // would run every case alike); true accepts it.
  bool allow_unused = false;
};

struct BatchOutcome {
  std::vector<ResultRow> rows;  // in run order
  int ran = 0, skipped = 0, failed = 0;
  std::string results_stem;  // "results" or "results-K-of-N"
  int signal = 0;  // SIGINT/SIGTERM that stopped the sweep (no results file then), or 0
};

// Progress and the final account go to stderr. Each run is its own process group, and dies
// with the sweep: SIGINT/SIGTERM of the sweep reach each run once (its summary then says
// "interrupted"), and a run whose sweep is killed gets SIGTERM from the kernel
// (PR_SET_PDEATHSIG), so no run outlives its sweep.
BatchOutcome RunBatch(const Sweep& sweep, const BatchOptions& options);

}  // namespace clampsim::batch
