#pragma once
// Spherical histograms of the contact network (paper Figs. 17-18) on bins of
// equal solid angle: `bands` latitude bands equally spaced in cos(theta)
// (Archimedes: equal heights, equal areas), each cut into `sectors` equal
// longitude sectors, so every bin subtends 4 pi / (bands sectors).
//
// A contact has no sense: each puts half its weight at n and half at -n, so
// every histogram is centrally symmetric. Per bin:
//   orientation  fraction of the contacts                           (sums to 1)
//   normal_force sum of f_n / (N <f_n>)                              (sums to 1)
//   shear_force  sum of |f_s| / (N <f_n>), binned by the normal n   (sums to <|f_s|>/<f_n>)
// i.e. the paper's "sum normalised by the average normal force", further
// divided by N so that the three are on the scale of the orientation fraction.

#include "dem/vec3.h"

#include <span>
#include <vector>

namespace cemdem::analysis {

struct SphericalBins {
  std::size_t bands = 10, sectors = 20;
  std::size_t size() const { return bands * sectors; }
  // Bin of a unit vector.
  std::size_t bin(const Vec3& n) const;
  // Bin corners: cos(theta) of its lower and upper edge, and its longitudes [rad].
  double cos_lo(std::size_t band) const;
  double cos_hi(std::size_t band) const { return cos_lo(band + 1); }
  double phi_lo(std::size_t sector) const;
  double phi_hi(std::size_t sector) const { return phi_lo(sector + 1); }
  // Direction at the middle of a bin (middle of its cos(theta) and phi range).
  Vec3 centre(std::size_t b) const;
  // Point of the unit sphere at cos(theta) = c, longitude phi.
  static Vec3 direction(double c, double phi);
};

struct SphericalHistogram {
  SphericalBins bins;
  std::vector<double> orientation, normal_force, shear_force; // per bin, see above
};

// Unit normals, normal forces f_n [N], shear force magnitudes |f_s| [N].
SphericalHistogram spherical_histogram(std::span<const Vec3> normals,
                                       std::span<const double> normal_force,
                                       std::span<const double> shear_force,
                                       SphericalBins bins = {});

} // namespace cemdem::analysis
