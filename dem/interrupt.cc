#include "dem/interrupt.h"

#include <atomic>
#include <csignal>
#include <unistd.h>

namespace cemdem {

namespace {

// Lock-free, so that the handler may touch it; an atomic rather than a
// volatile sig_atomic_t because any thread (an OpenMP worker) may take the
// signal while the main thread reads it.
std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free);

struct sigaction previous_int, previous_term, previous_usr1;

extern "C" void on_signal(int sig) {
  // Only async-signal-safe calls here: write and _exit.
  if (received.exchange(sig) != 0) {
    constexpr char msg[] =
        "\ncemdem: second signal: exiting at once (the last complete checkpoint is kept)\n";
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(128 + sig);
  }
  constexpr char msg[] = "\ncemdem: signal received: finishing the step and writing a checkpoint "
                         "(a second signal exits at once)\n";
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
}

} // namespace

InterruptGuard::InterruptGuard() {
  received = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  // Restarted system calls: a signal must not fail a write in progress.
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &previous_int);
  sigaction(SIGTERM, &sa, &previous_term);
  sigaction(SIGUSR1, &sa, &previous_usr1);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  sigaction(SIGUSR1, &previous_usr1, nullptr);
}

int interrupt_signal() {
  return received.load(std::memory_order_relaxed);
}

std::string signal_name(int signal) {
  switch (signal) {
  case SIGINT:
    return "SIGINT";
  case SIGTERM:
    return "SIGTERM";
  case SIGUSR1:
    return "SIGUSR1";
  default:
    return "signal " + std::to_string(signal);
  }
}

} // namespace cemdem
