#pragma once
// Grain-size distribution linear by mass between d_min and d_max: the
// cumulative mass fraction passing grows linearly with d (the paper's sand,
// D50 = 0.205 m and Cu = D60/D10 = 1.2 with d in [0.1697, 0.2403] m).
//
// By number the density is the mass density over the grain mass, ~ d^-3, so
// diameters are drawn by inverting the number CDF
//   F(d) = (d_min^-2 - d^-2) / (d_min^-2 - d_max^-2).

#include <cmath>
#include <numbers>

namespace cemdem {

struct LinearMassGsd {
  double d_min = 0.1697; // [m]
  double d_max = 0.2403; // [m]

  // Diameter at number-CDF value u in [0, 1) [m].
  double diameter(double u) const {
    const double a = 1.0 / (d_min * d_min), b = 1.0 / (d_max * d_max);
    return 1.0 / std::sqrt(a - u * (a - b));
  }
  // Diameter passing by mass fraction m in [0, 1] (D50 at m = 0.5) [m].
  double passing(double m) const { return d_min + m * (d_max - d_min); }
  // Mean grain volume by number, E[pi d^3 / 6] = (pi/6)(d_max-d_min)/((d_min^-2-d_max^-2)/2) [m^3].
  double mean_volume() const {
    if (d_max == d_min)
      return std::numbers::pi / 6.0 * d_min * d_min * d_min;
    const double a = 1.0 / (d_min * d_min), b = 1.0 / (d_max * d_max);
    return std::numbers::pi / 6.0 * (d_max - d_min) / (0.5 * (a - b));
  }
};

} // namespace cemdem
