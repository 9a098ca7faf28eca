#include "analysis/force_statistics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cemdem::analysis {

ForceStatistics force_statistics(std::span<const double> f) {
  ForceStatistics s;
  s.contacts = f.size();
  if (f.empty())
    return s;
  double sum = 0;
  s.max = s.min = f[0];
  for (double v : f) {
    sum += v;
    s.max = std::max(s.max, v);
    s.min = std::min(s.min, v);
  }
  s.mean = sum / static_cast<double>(f.size());
  double var = 0;
  for (double v : f)
    var += (v - s.mean) * (v - s.mean);
  s.std_dev = std::sqrt(var / static_cast<double>(f.size()));
  return s;
}

ForceHistogram force_histogram(std::span<const double> f, const ForceStatistics& s,
                               std::size_t bins) {
  ForceHistogram h;
  if (f.empty() || bins == 0)
    return h;
  const double lo = std::min(0.0, s.min), hi = s.max > lo ? s.max : lo + 1.0;
  const double w = (hi - lo) / static_cast<double>(bins);
  h.count.assign(bins, 0);
  for (double v : f) {
    auto b = static_cast<std::size_t>((v - lo) / w);
    ++h.count[std::min(b, bins - 1)];
  }
  // Probability of each bin under N(mean, sd), from the error function.
  auto cdf = [&](double x) {
    return s.std_dev > 0 ? 0.5 * std::erfc(-(x - s.mean) / (s.std_dev * std::numbers::sqrt2))
                         : (x >= s.mean ? 1.0 : 0.0);
  };
  for (std::size_t b = 0; b < bins; ++b) {
    h.lower.push_back(lo + w * static_cast<double>(b));
    h.upper.push_back(lo + w * static_cast<double>(b + 1));
    h.normal_fit.push_back(static_cast<double>(f.size()) * (cdf(h.upper[b]) - cdf(h.lower[b])));
  }
  return h;
}

} // namespace cemdem::analysis
