#include "analysis/sphere_overlap.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cemdem::analysis {

double sphere_intersection_volume(double r1, double r2, double d) {
  if (d >= r1 + r2)
    return 0.0;
  if (d <= std::abs(r1 - r2)) {
    const double r = std::min(r1, r2);
    return 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  const double s = r1 + r2 - d;
  return std::numbers::pi * s * s * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) /
         (12.0 * d);
}

} // namespace cemdem::analysis
