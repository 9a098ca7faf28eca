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

// A run that stopped on request after writing its checkpoint (the program's
// --stop-after-steps): not a failure; the program exits with status 3.
class Interrupted : public Error {
public:
  using Error::Error;
};

} // namespace cemdem
