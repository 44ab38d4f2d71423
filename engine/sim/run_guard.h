#pragma once
// What keeps a run's outputs true when the run does not end normally. Interrupt signals are
// common/interrupt.h's, the folder lock common/folder_lock.h's; here: no stale output of an
// earlier run sits beside a new one.
#include <string>

#include "common/interrupt.h"

namespace clampsim::sim {

// The files a run writes in its folder (summary.json, log.csv, their temporary files) from an
// earlier run, removed before a new run writes there, so no stale file sits beside new ones.
void RemoveStaleOutputs(const std::string& out_dir);

}  // namespace clampsim::sim
