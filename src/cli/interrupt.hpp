#pragma once
// Ctrl-C (SIGINT) and SIGTERM during a run: the first one sets a flag that the run loop checks at
// every output sample, so the run stops with its log whole up to there (exit code 3); a second
// one ends the program at once (the default action is back after the first).
#include <signal.h>  // struct sigaction (POSIX)

#include <atomic>
#include <csignal>

namespace bipedsim {

/// Installs the handlers for its lifetime and restores the previous ones after. One at a time.
class InterruptFlag {
 public:
  InterruptFlag();
  ~InterruptFlag();
  InterruptFlag(const InterruptFlag&) = delete;
  InterruptFlag& operator=(const InterruptFlag&) = delete;

  /// The flag to hand to run_scenario / simulate.
  const std::atomic<bool>* flag() const;
  /// The signal that set it ("SIGINT", "SIGTERM"), or "" when none came.
  const char* signal_name() const;

 private:
  struct sigaction old_int_{}, old_term_{};
};

}  // namespace bipedsim
