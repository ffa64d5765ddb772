// SIGINT / SIGTERM during `mesopart run`: the handler only records the signal; the run's loop
// polls stop_signal() after every step (event-driven: every sample), stops there, flushes its
// outputs, writes a checkpoint of that moment and the command exits with
// stopped_exit_status(). The first signal of each kind is caught; its handler is then reset
// (SA_RESETHAND), so a second Ctrl-C kills at once, as kill -9 would (the outputs are then
// those of the last checkpoint, docs/outputs.md).
#pragma once

namespace mesopart::cli {

/// Installs the handlers (the command calls it once, before the run).
void install_stop_signals();
/// The signal received since install_stop_signals(), 0 if none.
int stop_signal();
/// "SIGINT", "SIGTERM" (any other: "a signal").
const char* stop_signal_name(int signal);
/// 128 + the signal (130 for SIGINT, 143 for SIGTERM): the status a shell reports for a
/// process the signal ended, which is what a stopped run is, only cleanly.
int stopped_exit_status(int signal);

}  // namespace mesopart::cli
