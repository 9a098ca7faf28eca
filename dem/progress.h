#pragma once
// One progress line for long runs: percentage, simulated time and the
// estimated wall time left. On a terminal the line is redrawn in place; in a
// log (CI) a new line is written every 10 %.

#include <chrono>
#include <string>

namespace cemdem {

class Progress {
public:
  explicit Progress(std::string label, bool enabled = true);
  // `fraction` of the run done, in [0, 1].
  void update(double fraction, const std::string& detail = "");
  void finish();

private:
  std::string label_;
  bool enabled_, tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

} // namespace cemdem
