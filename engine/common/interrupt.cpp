#include "common/interrupt.h"

#include <semaphore.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "common/format.h"

namespace clampsim {
namespace {

volatile std::sig_atomic_t pending_signal = 0;
sem_t wake;  // posted by the handler (sem_post is async-signal-safe)
std::atomic<bool> installed{false};
std::atomic<double> grace{kDefaultInterruptGrace};

// Never destroyed: the watchdog may use it while the main thread runs static destructors.
struct Registry {
  std::recursive_mutex mutex;
  std::map<long, std::function<void(int)>> actions;
  long next_id = 1;
};
Registry& TheRegistry() {
  static Registry* registry = new Registry;
  return *registry;
}

extern "C" void OnInterrupt(int signal) {
  if (pending_signal == 0) {
    pending_signal = signal;
    sem_post(&wake);
  }
}

void Watchdog() {
  while (sem_wait(&wake) != 0) {
  }
  const int signal = pending_signal;
  std::this_thread::sleep_for(std::chrono::duration<double>(grace.load()));
  Registry& r = TheRegistry();
  r.mutex.lock();  // held until _exit: no output is written after the actions
  for (auto it = r.actions.rbegin(); it != r.actions.rend(); ++it) {
    try {
      it->second(signal);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "clampsim: error while ending on %s: %s\n", SignalName(signal).c_str(),
                   e.what());
    }
  }
  std::fprintf(stderr,
               "clampsim: interrupted by %s; the step in progress did not end within %s s, so "
               "the process ends with the outputs written so far\n",
               SignalName(signal).c_str(), FormatExact(grace.load()).c_str());
  std::fflush(stderr);
  std::fflush(stdout);
  _exit(SignalExitCode(signal));
}

}  // namespace

void InstallInterruptHandlers(double grace_s) {
  grace = grace_s;
  if (installed.exchange(true)) return;
  sem_init(&wake, 0, 0);
  std::thread(Watchdog).detach();
  struct sigaction action = {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaction(s, &action, nullptr);
}

double InterruptGrace() { return grace.load(); }

int PendingSignal() { return pending_signal; }
bool InterruptRequested() { return pending_signal != 0; }
void ClearPendingSignal() { pending_signal = 0; }

std::string SignalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    case SIGKILL: return "SIGKILL";
    case SIGPIPE: return "SIGPIPE";
    default: return "signal " + std::to_string(signal);
  }
}

int SignalExitCode(int signal) { return 128 + signal; }

Interrupted::Interrupted(int signal)
    : Error("interrupted by " + SignalName(signal)), signal_(signal) {}

void ThrowIfInterrupted() {
  if (const int s = pending_signal) throw Interrupted(s);
}

AbandonAction::AbandonAction(std::function<void(int)> action) { Replace(std::move(action)); }
AbandonAction::~AbandonAction() { Reset(); }
AbandonAction::AbandonAction(AbandonAction&& other) noexcept : id_(other.id_) { other.id_ = 0; }
AbandonAction& AbandonAction::operator=(AbandonAction&& other) noexcept {
  if (this != &other) {
    Reset();
    id_ = other.id_;
    other.id_ = 0;
  }
  return *this;
}

void AbandonAction::Replace(std::function<void(int)> action) {
  Registry& r = TheRegistry();
  std::lock_guard<std::recursive_mutex> lock(r.mutex);
  if (id_ == 0) id_ = r.next_id++;
  r.actions[id_] = std::move(action);
}

void AbandonAction::Reset() {
  if (id_ == 0) return;
  Registry& r = TheRegistry();
  std::lock_guard<std::recursive_mutex> lock(r.mutex);
  r.actions.erase(id_);
  id_ = 0;
}

OutputWriteLock::OutputWriteLock() { TheRegistry().mutex.lock(); }
OutputWriteLock::~OutputWriteLock() { TheRegistry().mutex.unlock(); }

}  // namespace clampsim
