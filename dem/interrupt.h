#pragma once
// SIGINT and SIGTERM (Ctrl-C, a batch system's end of allocation) as a
// request to stop a run cleanly: the handler only records the signal; the run
// looks at it once per step and stops at a step boundary, where its state is
// whole and a checkpoint can be written. A second signal while the first is
// being handled ends the process at once (status 128 + signal, the shell's
// convention); files written atomically keep their previous version.

#include <string>

namespace cemdem {

// Installs the handlers for its lifetime (the previous ones come back after),
// and forgets any earlier signal. One at a time in a process.
class InterruptGuard {
public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

// The signal received since the guard was installed (0: none).
int interrupt_signal();
// "SIGINT", "SIGTERM", or "signal N".
std::string signal_name(int signal);

} // namespace cemdem
