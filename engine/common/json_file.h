#pragma once
// JSON data files (goldens, summaries, sweep results and markers, the suite's spec), read so
// that no library text reaches the user unnamed: a missing file, a folder, invalid JSON, a
// nesting deeper than kMaxJsonDepth (nlohmann's parser recurses once per level, so a deep file
// would overflow the stack) and a top level that is not an object are errors naming the file.
#include <string>

#include <nlohmann/json.hpp>

namespace clampsim {

inline constexpr int kMaxJsonDepth = 256;

// A readable regular file, or an Error "<what> '<path>' not found" / "... is a folder".
void CheckReadableFile(const std::string& path, const std::string& what);

// The file's JSON object; Error naming `what`, the file and the problem otherwise.
nlohmann::ordered_json ReadJsonObject(const std::string& path, const std::string& what);
// The same, or null for any problem (a marker of a run killed while writing it).
nlohmann::ordered_json TryReadJsonObject(const std::string& path);

// Error when `text` nests arrays and objects deeper than kMaxJsonDepth.
void CheckJsonDepth(const std::string& text, const std::string& what);

}  // namespace clampsim
