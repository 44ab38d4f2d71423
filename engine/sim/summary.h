#pragma once
// The outputs of a run besides its log: summary.json (status, settings, final state, the
// script's results, the clamp monitor's, the clamp truth's and the ISO/TS 15066 blocks) and the
// tables a script writes. Both are written atomically (common/atomic_file.h).
#include <string>
#include <vector>

namespace clampsim::sim {

class Simulation;

// summary.json of `sim` as it is now, into its output folder (nothing without one).
void WriteSummary(const Simulation& sim);
// Its text, for WriteAbandonedSummary.
std::string SummaryText(const Simulation& sim);
// The summary of a run whose process ends on `signal` before the run could write its own
// (common/interrupt.h's watchdog): `snapshot` (SummaryText of a moment of the run) with status
// "interrupted", the signal and the reason. Only its own arguments are used.
void WriteAbandonedSummary(const std::string& out_dir, const std::string& snapshot, int signal,
                           double grace_s);

// A CSV table `name` (a plain file name) in `out_dir`; returns its path.
std::string WriteTable(const std::string& out_dir, const std::string& name,
                       const std::vector<std::string>& columns,
                       const std::vector<std::vector<double>>& rows);

}  // namespace clampsim::sim
