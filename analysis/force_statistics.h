#pragma once
// Statistics of the normal contact forces (paper Table 3, Fig. 11): mean,
// maximum, coefficient of variation, and a histogram next to the normal
// distribution of the same mean and standard deviation.

#include <span>
#include <vector>

namespace cemdem::analysis {

struct ForceStatistics {
  std::size_t contacts = 0;
  double mean = 0, max = 0, min = 0; // [N]
  double std_dev = 0;                // population standard deviation [N]
  double cov() const { return mean != 0 ? std_dev / mean : 0.0; } // [-]
};

ForceStatistics force_statistics(std::span<const double> f);

struct ForceHistogram {
  std::vector<double> lower, upper; // bin edges [N]
  std::vector<std::size_t> count;
  // Contacts per bin a normal distribution N(mean, std_dev) would put there.
  std::vector<double> normal_fit;
};

// `bins` equal bins over [min(0, fmin), fmax].
ForceHistogram force_histogram(std::span<const double> f, const ForceStatistics& s,
                               std::size_t bins);

} // namespace cemdem::analysis
