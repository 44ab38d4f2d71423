#include "common/json_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace clampsim {

void CheckReadableFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  const std::filesystem::file_status s = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(s)) throw Error(what + " '" + path + "' not found");
  if (std::filesystem::is_directory(s))
    throw Error(what + " '" + path + "' is a folder, not a file");
  if (!std::ifstream(path)) throw Error(what + " '" + path + "' is not readable");
}

void CheckJsonDepth(const std::string& text, const std::string& what) {
  int depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw Error(what + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                    " levels (at byte " + std::to_string(i) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

nlohmann::ordered_json ReadJsonObject(const std::string& path, const std::string& what) {
  CheckReadableFile(path, what);
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::string named = what + " '" + path + "'";
  CheckJsonDepth(text, named);
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(text, nullptr, false);
  if (j.is_discarded()) {
    // Parsed once more for the position of the error, in the library's words.
    try {
      (void)nlohmann::ordered_json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw Error(named + " is not valid JSON: " + e.what());
    }
    throw Error(named + " is not valid JSON");
  }
  if (!j.is_object())
    throw Error(named + ": expected a JSON object {...} at the top level, got " +
                std::string(j.type_name()));
  return j;
}

nlohmann::ordered_json TryReadJsonObject(const std::string& path) {
  try {
    return ReadJsonObject(path, "file");
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace clampsim
