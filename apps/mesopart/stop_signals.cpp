#include "stop_signals.hpp"

#include <atomic>
#include <csignal>

namespace mesopart::cli {

namespace {
// Lock-free, so writing it is async-signal-safe; OpenMP worker threads may take the signal.
std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void record_stop_signal(int signal) { received.store(signal); }
}  // namespace

void install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = record_stop_signal;
  sigemptyset(&action.sa_mask);
  // SA_RESTART: a write or fsync the signal interrupts goes on rather than failing with EINTR.
  action.sa_flags = SA_RESTART | SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int stop_signal() { return received.load(); }

const char* stop_signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

int stopped_exit_status(int signal) { return 128 + signal; }

}  // namespace mesopart::cli
