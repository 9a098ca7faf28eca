#include "analysis/spherical_histogram.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cemdem::analysis {

std::size_t SphericalBins::bin(const Vec3& n) const {
  const double c = std::clamp(n.z, -1.0, 1.0);
  const auto band =
      std::min(bands - 1, static_cast<std::size_t>((c + 1.0) * 0.5 * static_cast<double>(bands)));
  double phi = std::atan2(n.y, n.x);
  if (phi < 0)
    phi += 2 * std::numbers::pi;
  const auto sector = std::min(sectors - 1, static_cast<std::size_t>(phi / (2 * std::numbers::pi) *
                                                                     static_cast<double>(sectors)));
  return band * sectors + sector;
}

double SphericalBins::cos_lo(std::size_t band) const {
  return -1.0 + 2.0 * static_cast<double>(band) / static_cast<double>(bands);
}

double SphericalBins::phi_lo(std::size_t sector) const {
  return 2 * std::numbers::pi * static_cast<double>(sector) / static_cast<double>(sectors);
}

Vec3 SphericalBins::direction(double c, double phi) {
  const double s = std::sqrt(std::max(0.0, 1.0 - c * c));
  return Vec3{s * std::cos(phi), s * std::sin(phi), c};
}

Vec3 SphericalBins::centre(std::size_t b) const {
  const std::size_t band = b / sectors, sector = b % sectors;
  return direction(0.5 * (cos_lo(band) + cos_hi(band)), 0.5 * (phi_lo(sector) + phi_hi(sector)));
}

SphericalHistogram spherical_histogram(std::span<const Vec3> normals,
                                       std::span<const double> normal_force,
                                       std::span<const double> shear_force, SphericalBins bins) {
  SphericalHistogram h;
  h.bins = bins;
  h.orientation.assign(bins.size(), 0.0);
  h.normal_force.assign(bins.size(), 0.0);
  h.shear_force.assign(bins.size(), 0.0);
  const std::size_t n = normals.size();
  if (n == 0)
    return h;
  double sum_fn = 0;
  for (double f : normal_force)
    sum_fn += f;
  // N <f_n> is the sum of the normal forces.
  const double scale = sum_fn != 0 ? 1.0 / sum_fn : 0.0;
  for (std::size_t c = 0; c < n; ++c)
    for (const Vec3& d : {normals[c], -1.0 * normals[c]}) {
      const std::size_t b = bins.bin(d);
      h.orientation[b] += 0.5 / static_cast<double>(n);
      h.normal_force[b] += 0.5 * normal_force[c] * scale;
      h.shear_force[b] += 0.5 * shear_force[c] * scale;
    }
  return h;
}

} // namespace cemdem::analysis
