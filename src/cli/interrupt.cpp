#include "cli/interrupt.hpp"

namespace bipedsim {
namespace {

// A signal handler can reach nothing but a global; these two are the CLI's only ones.
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");
std::atomic<bool> g_interrupted{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int signal_number) {
  g_signal = signal_number;
  g_interrupted.store(true);
  std::signal(signal_number, SIG_DFL);  // async-signal-safe; the next one ends the program
}

}  // namespace

InterruptFlag::InterruptFlag() {
  g_interrupted.store(false);
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

InterruptFlag::~InterruptFlag() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

const std::atomic<bool>* InterruptFlag::flag() const { return &g_interrupted; }

const char* InterruptFlag::signal_name() const {
  if (g_signal == SIGINT) return "SIGINT";
  if (g_signal == SIGTERM) return "SIGTERM";
  return "";
}

}  // namespace bipedsim
