#include "sim/run_guard.h"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/atomic_file.h"

namespace clampsim::sim {
namespace {

volatile std::sig_atomic_t pending_signal = 0;

extern "C" void OnInterrupt(int signal) {
  if (pending_signal != 0) {  // the second one: do not wait for the step any longer
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  pending_signal = signal;
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int PendingSignal() { return pending_signal; }
void ClearPendingSignal() { pending_signal = 0; }

std::string SignalName(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

int SignalExitCode(int signal) { return 128 + signal; }

void AmendSummaryJson(nlohmann::ordered_json* summary, const RunEnd& end) {
  nlohmann::ordered_json& j = *summary;
  j["status"] = end.status;
  j["reason"] = end.reason;
  if (end.signal != 0) j["signal"] = SignalName(end.signal);
  if (end.exit_code >= 0) j["exit_code"] = end.exit_code;
  if (j.contains("iso_ts_15066")) {
    nlohmann::ordered_json& iso = j["iso_ts_15066"];
    iso["complete"] = false;
    iso["verdict"] = "incomplete (" + end.status + ")";
    iso["pass"] = false;
  }
}

void AmendSummary(const std::string& out_dir, const RunEnd& end) {
  if (out_dir.empty()) return;
  const std::string path = (std::filesystem::path(out_dir) / "summary.json").string();
  std::ifstream in(path);
  if (!in) return;
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(in, nullptr, false);
  in.close();
  if (j.is_discarded() || !j.is_object()) j = nlohmann::ordered_json::object();
  AmendSummaryJson(&j, end);
  WriteFileAtomically(path, j.dump(2) + "\n", "summary");
}

void RemoveStaleOutputs(const std::string& out_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (out_dir.empty() || !fs::is_directory(out_dir, ec)) return;
  for (const char* name : {"summary.json", "log.csv"}) fs::remove(fs::path(out_dir) / name, ec);
  // Temporary files of a run that was killed before it could rename them.
  for (const fs::directory_entry& e : fs::directory_iterator(out_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos)
      fs::remove(e.path(), ec);
  }
}

}  // namespace clampsim::sim
