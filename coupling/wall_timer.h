#pragma once
// What a lateral boundary costs: its share of the step's wall time is reported
// per stage (summary.json), so that the two membranes can be compared in cost
// as well as in response.

#include <chrono>

namespace cemdem {

// Adds the wall-clock time of its scope to `total` [s].
struct WallTimer {
  double& total;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  ~WallTimer() {
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};

} // namespace cemdem
