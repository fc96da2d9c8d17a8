#pragma once
// SIGINT/SIGTERM handling for mains: block the signals in every thread (call
// before any thread, including DDS's, starts), then wait for one.

namespace mqa {

// Blocks SIGINT and SIGTERM in the calling thread and every thread it starts later.
void BlockTerminationSignals();
// Waits until SIGINT or SIGTERM arrives (or timeout_s passes, when >= 0) and
// returns the signal number, or 0 on timeout.
int WaitForTerminationSignal(double timeout_s = -1.0);

}  // namespace mqa
