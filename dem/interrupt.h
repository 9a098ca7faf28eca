#pragma once
// SIGINT and SIGTERM (Ctrl-C, a batch system's end of allocation) and SIGUSR1
// as a request to stop a run cleanly. SIGUSR1 is the one for mpirun: Open MPI
// forwards it to every rank and lets the job go on, where SIGINT and SIGTERM
// to mpirun kill the ranks a second after passing them on (its MCA parameter
// odls_base_sigkill_timeout), before a checkpoint of any size is written.
// The handler only records the signal; the run looks at it once per step and
// stops at a step boundary, where its state is whole and a checkpoint can be
// written. A second signal while the first is being handled ends the process
// at once (status 128 + signal, the shell's convention); files written
// atomically keep their previous version.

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
// "SIGINT", "SIGTERM", "SIGUSR1", or "signal N".
std::string signal_name(int signal);

} // namespace cemdem
