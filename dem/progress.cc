#include "dem/progress.h"

#include <cstdio>
#include <unistd.h>

namespace cemdem {

namespace {
std::string hms(double s) {
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}
} // namespace

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

void Progress::update(double fraction, const std::string& detail) {
  if (!enabled_)
    return;
  const auto now = std::chrono::steady_clock::now();
  const int decile = static_cast<int>(fraction * 10.0);
  // Runs of a few seconds need no progress report.
  if (now - start_ < std::chrono::seconds(2))
    return;
  if (tty_ ? now - last_draw_ < std::chrono::milliseconds(250) : decile <= last_decile_)
    return;
  last_draw_ = now;
  last_decile_ = decile;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "%s%s %5.1f %%  %s  elapsed %s  ETA %s%s", tty_ ? "\r" : "",
               label_.c_str(), 100.0 * fraction, detail.c_str(), hms(elapsed).c_str(),
               hms(eta).c_str(), tty_ ? "   " : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_ || last_decile_ < 0)
    return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s done in %s%s\n", tty_ ? "\r" : "", label_.c_str(),
               hms(elapsed).c_str(), tty_ ? "                              " : "");
}

} // namespace cemdem
