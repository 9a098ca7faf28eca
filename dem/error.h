#pragma once
// The one exception type cemdem throws for user-facing problems: bad input,
// impossible parameters, a run that went unstable. Its message is complete and
// fit to print as it is; the program prints it on one line and exits non-zero.

#include <stdexcept>
#include <string>

namespace cemdem {

class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// A run that stopped on request after writing its checkpoint: not a failure.
// The program exits with `exit_status()`: 3 for --stop-after-steps, 4 for a
// signal (SIGINT, SIGTERM), so that a script can tell the two apart.
class Interrupted : public Error {
public:
  explicit Interrupted(const std::string& what, int exit_status = 3)
      : Error(what), exit_status_(exit_status) {}
  int exit_status() const { return exit_status_; }

private:
  int exit_status_;
};

} // namespace cemdem
