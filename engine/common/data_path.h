#pragma once
// Where the project's data (robots/, environments/, bodyparts/, scripts/) is found: a path as
// given when it exists, else the same relative path inside the source tree the executable was
// built from, so commands work from any folder.
#include <string>

namespace clampsim {

// The source tree's root (the build's CLAMPSIM_DATA_DIR).
const std::string& DataDir();

// `path` itself if it is empty, absolute or exists; else DataDir()/path if that exists; else
// `path` unchanged (the caller's "not found" error then names what the user wrote).
std::string FindDataFile(const std::string& path);

}  // namespace clampsim
