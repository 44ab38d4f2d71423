#pragma once
// Files a reader must never see half-written (summaries, tables, reports): the text goes to a
// temporary name beside the target, which is then renamed over it in one step.
#include <string>

namespace clampsim {

// Writes `text` to `path` through `path.tmp` and a rename; creates missing folders. Throws
// Error naming the path on failure, leaving any existing file at `path` as it was.
void WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace clampsim
