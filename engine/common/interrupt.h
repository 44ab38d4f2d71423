#pragma once
// Interrupt signals (SIGINT, SIGTERM, SIGHUP, SIGQUIT) as a request to stop, never as a loss.
//
// The handler only records the signal. Long loops (the control loop, Lua code, the clamp
// oracle, OBB-tree builds, video frames, sweeps) poll InterruptRequested() and end in whole
// outputs: a summary that says "interrupted" and names the signal. Further signals (GNU timeout
// and Slurm signal the process and then its group) change nothing.
//
// A loop that does not poll in time is covered by a watchdog thread: if the process is still
// alive a grace period after the first signal, it runs the registered abandon actions (a
// run's "interrupted" summary from its last snapshot, the removal of partial files) and ends
// the process with 128 + signal. So every catchable signal ends the process within the grace
// period plus the actions' time.
#include <functional>
#include <string>

#include "common/error.h"

namespace clampsim {

// Installs the handlers and starts the watchdog (idempotent). `grace_s` is how long the
// process may take to stop on its own after the first signal.
// A parent that stops children (batch, suite) gives itself longer than they have.
inline constexpr double kDefaultInterruptGrace = 0.5;
inline constexpr double kParentInterruptGrace = 0.85;
void InstallInterruptHandlers(double grace_s = kDefaultInterruptGrace);
double InterruptGrace();  // s

int PendingSignal();            // the first signal received, or 0
bool InterruptRequested();      // PendingSignal() != 0
void ClearPendingSignal();      // for tests
std::string SignalName(int signal);  // "SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT", "signal N"
int SignalExitCode(int signal);      // 128 + signal, as a shell reports it

// Thrown by loops that poll the request: "interrupted by SIGTERM".
class Interrupted : public Error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};
void ThrowIfInterrupted();  // throws Interrupted when a signal is pending

// What the watchdog does for an output that a stuck loop would leave untrue. The action runs
// on the watchdog's thread, with the signal, while the main thread may still be running: it
// must only use data it owns (copies made at registration or by Update). Registration is
// scoped: the destructor removes the action (and waits while the watchdog runs one).
class AbandonAction {
 public:
  AbandonAction() = default;
  explicit AbandonAction(std::function<void(int signal)> action);
  ~AbandonAction();
  AbandonAction(const AbandonAction&) = delete;
  AbandonAction& operator=(const AbandonAction&) = delete;
  AbandonAction(AbandonAction&& other) noexcept;
  AbandonAction& operator=(AbandonAction&& other) noexcept;

  void Replace(std::function<void(int signal)> action);  // e.g. with a newer snapshot
  void Reset();

 private:
  long id_ = 0;
};

// Held while writing an output that an abandon action also writes (summary.json): the two
// never interleave, and once the watchdog has started its actions the holder waits for the end.
class OutputWriteLock {
 public:
  OutputWriteLock();
  ~OutputWriteLock();
  OutputWriteLock(const OutputWriteLock&) = delete;
  OutputWriteLock& operator=(const OutputWriteLock&) = delete;
};

}  // namespace clampsim
