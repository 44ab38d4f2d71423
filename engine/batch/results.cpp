#include "batch/results.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/json_file.h"
#include "common/format.h"

namespace clampsim::batch {
namespace {

namespace fs = std::filesystem;

std::string Number(double v) { return FormatExact(v); }

// RFC 4180: quote fields holding a comma, quote or line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string JsonCell(const nlohmann::ordered_json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return Number(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

// The per-run ISO columns from summary.json's iso_ts_15066.
void IsoCells(const nlohmann::ordered_json& iso, std::vector<std::string>* cells) {
  if (!iso.is_object()) {
    cells->insert(cells->end(), 4, "");
    return;
  }
  double peak = 0, ratio = 0;
  const auto& contacts = iso.value("contacts", nlohmann::ordered_json::array());
  for (const auto& c : contacts) {
    peak = std::max(peak, c.value("peak_force_N", 0.0));
    for (const char* phase : {"transient", "quasi_static"}) {
      const auto& p = c.value(phase, nlohmann::ordered_json::object());
      if (p.contains("peak_force_N") && p["peak_force_N"].is_number() &&
          p.value("limit_N", 0.0) > 0)
        ratio = std::max(ratio, p["peak_force_N"].get<double>() / p["limit_N"].get<double>());
    }
  }
  cells->push_back(iso.value("pass", false) ? "true" : "false");
  cells->push_back(std::to_string(contacts.size()));
  cells->push_back(Number(peak));
  cells->push_back(Number(ratio));
}

nlohmann::ordered_json HeaderToJson(const ResultsHeader& h) {
  nlohmann::ordered_json j;
  j["sweep"] = h.sweep;
  j["name"] = h.name;
  j["script"] = h.script;
  j["runs_total"] = h.runs_total;
  if (!h.shard.empty()) j["shard"] = h.shard;
  return j;
}

}  // namespace

nlohmann::ordered_json RowToJson(const ResultRow& row) {
  nlohmann::ordered_json j;
  j["id"] = row.id;
  j["status"] = row.status;
  j["run_status"] = row.run_status;
  j["exit_code"] = row.exit_code;
  j["message"] = row.message;
  j["wall_time_s"] = row.wall_time_s;
  j["parameters"] = row.parameters;
  j["results"] = row.results;
  j["iso_ts_15066"] = row.iso;
  return j;
}

ResultRow RowFromJson(const nlohmann::ordered_json& j) {
  ResultRow row;
  row.id = j.at("id").get<std::string>();
  row.status = j.value("status", "");
  row.run_status = j.value("run_status", "");
  row.exit_code = j.value("exit_code", 0);
  row.message = j.value("message", "");
  row.wall_time_s = j.value("wall_time_s", 0.0);
  row.parameters = j.value("parameters", std::map<std::string, std::string>{});
  row.results = j.value("results", nlohmann::ordered_json::object());
  row.iso = j.contains("iso_ts_15066") ? j["iso_ts_15066"] : nlohmann::ordered_json();
  return row;
}

void WriteResults(const std::string& dir, const std::string& stem, const ResultsHeader& header,
                  std::vector<ResultRow> rows) {
  fs::create_directories(dir);
  nlohmann::ordered_json j = HeaderToJson(header);
  j["rows"] = nlohmann::ordered_json::array();
  for (const ResultRow& row : rows) j["rows"].push_back(RowToJson(row));
  const fs::path json_path = fs::path(dir) / (stem + ".json");
  WriteFileAtomically(json_path.string(), j.dump(2) + "\n", "batch results");
  std::set<std::string> parameters, results;
  for (const ResultRow& row : rows) {
    for (const auto& [name, value] : row.parameters) parameters.insert(name);
    for (const auto& [key, value] : row.results.items()) results.insert(key);
  }
  std::vector<std::string> header_cells = {"id", "status", "run_status", "exit_code",
                                           "wall_time_s", "message"};
  header_cells.insert(header_cells.end(), parameters.begin(), parameters.end());
  for (const std::string& key : results)
    header_cells.push_back(parameters.count(key) ? "results." + key : key);
  for (const char* c : {"iso.pass", "iso.contacts", "iso.peak_force_N", "iso.max_ratio"})
    header_cells.push_back(c);
  const fs::path csv_path = fs::path(dir) / (stem + ".csv");
  std::ostringstream csv;  // written whole, through a temporary file
  auto write_line = [&csv](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) csv << (i ? "," : "") << CsvField(cells[i]);
    csv << "\n";
  };
  write_line(header_cells);
  for (const ResultRow& row : rows) {
    std::vector<std::string> cells = {row.id, row.status, row.run_status,
                                      std::to_string(row.exit_code), Number(row.wall_time_s),
                                      row.message};
    for (const std::string& p : parameters) {
      auto it = row.parameters.find(p);
      cells.push_back(it == row.parameters.end() ? "" : it->second);
    }
    for (const std::string& key : results)
      cells.push_back(row.results.contains(key) ? JsonCell(row.results[key]) : "");
    IsoCells(row.iso, &cells);
    write_line(cells);
  }
  WriteFileAtomically(csv_path.string(), csv.str(), "batch results");
}

ResultsFile ReadResults(const std::string& json_path) {
  const nlohmann::ordered_json j = ReadJsonObject(json_path, "sweep results");
  ResultsFile file;
  file.header.sweep = j.value("sweep", "");
  file.header.name = j.value("name", "");
  file.header.script = j.value("script", "");
  file.header.runs_total = j.value("runs_total", size_t{0});
  file.header.shard = j.value("shard", "");
  for (const auto& row : j.value("rows", nlohmann::ordered_json::array()))
    file.rows.push_back(RowFromJson(row));
  return file;
}

ResultsFile MergeResults(const std::vector<std::string>& dirs, std::vector<std::string>* missing) {
  static const std::regex shard_file(R"(results-([0-9]+)-of-([0-9]+)\.json)");
  std::vector<std::string> files;
  for (const std::string& dir : dirs) {
    if (!fs::is_directory(dir)) throw Error("merge: '" + dir + "' is not a folder");
    std::vector<std::string> found;
    for (const auto& entry : fs::directory_iterator(dir))
      if (std::regex_match(entry.path().filename().string(), shard_file))
        found.push_back(entry.path().string());
    std::sort(found.begin(), found.end());
    if (found.empty() && fs::exists(fs::path(dir) / "results.json"))
      found.push_back((fs::path(dir) / "results.json").string());
    if (found.empty())
      throw Error("merge: '" + dir + "' holds no results-K-of-N.json nor results.json");
    files.insert(files.end(), found.begin(), found.end());
  }
  ResultsFile merged;
  std::map<std::string, ResultRow> by_id;
  std::set<int> shards_seen;
  int shard_count = 0;
  for (size_t i = 0; i < files.size(); ++i) {
    ResultsFile f = ReadResults(files[i]);
    if (i == 0) {
      merged.header = f.header;
    } else if (f.header.sweep != merged.header.sweep || f.header.script != merged.header.script ||
               f.header.runs_total != merged.header.runs_total) {
      throw Error("merge: '" + files[i] + "' belongs to another sweep (" + f.header.sweep +
                  ", " + std::to_string(f.header.runs_total) + " runs) than '" + files[0] +
                  "' (" + merged.header.sweep + ", " +
                  std::to_string(merged.header.runs_total) + " runs)");
    }
    if (!f.header.shard.empty()) {
      const auto [k, n] = ParseShard(f.header.shard);
      if (shard_count != 0 && n != shard_count)
        throw Error("merge: '" + files[i] + "' is shard " + f.header.shard + " of a split into " +
                    std::to_string(n) + ", others of a split into " + std::to_string(shard_count));
      shard_count = n;
      shards_seen.insert(k);
    }
    for (ResultRow& row : f.rows) by_id[row.id] = std::move(row);  // a later file wins
  }
  merged.header.shard.clear();
  if (missing) {
    missing->clear();
    for (int k = 1; k <= shard_count; ++k)
      if (!shards_seen.count(k)) missing->push_back(std::to_string(k) + "/" + std::to_string(shard_count));
  }
  for (auto& [id, row] : by_id) merged.rows.push_back(std::move(row));  // ids sort as numbers
  return merged;
}

}  // namespace clampsim::batch
