#include "analysis/local_maps.h"

#include "analysis/sphere_overlap.h"
#include "dem/random.h"

#include <cmath>
#include <numbers>

namespace cemdem::analysis {

LocalState measure(const SnapshotParticles& p, const std::vector<int>& counts,
                   const MeasurementSphere& s) {
  double solid = 0;
  long contacts = 0;
  LocalState out;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec3 d = p.position[k] - s.centre;
    const double reach = s.radius + p.radius[k];
    const double d2 = dot(d, d);
    if (d2 >= reach * reach)
      continue;
    const double dist = std::sqrt(d2);
    solid += sphere_intersection_volume(s.radius, p.radius[k], dist);
    if (d2 < s.radius * s.radius) {
      ++out.grains;
      contacts += counts[k];
    }
  }
  const double volume = 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
  out.porosity = 1.0 - solid / volume;
  out.coordination =
      out.grains ? static_cast<double>(contacts) / static_cast<double>(out.grains) : 0.0;
  return out;
}

std::vector<MeasurementSphere> xz_plane_spheres(const SpecimenGeometry& g, double diameter,
                                                std::size_t target) {
  const double r = 0.5 * diameter;
  const double half_w = g.radius - r;
  const double x0 = g.centre.x - half_w, z0 = g.z_min + r;
  const double w = 2 * half_w, h = g.height() - 2 * r;
  std::vector<MeasurementSphere> s;
  if (half_w < 0 || h < 0 || target == 0)
    return s;
  // Square cells of area w h / target, so that nx nz is close to target.
  const double cell = std::sqrt(std::max(w * h, 1e-300) / static_cast<double>(target));
  const auto nx = static_cast<std::size_t>(std::max(1.0, std::round(w / cell) + 1));
  const auto nz = static_cast<std::size_t>(std::max(1.0, std::round(h / cell) + 1));
  for (std::size_t b = 0; b < nz; ++b)
    for (std::size_t a = 0; a < nx; ++a) {
      const double x =
          nx > 1 ? x0 + w * static_cast<double>(a) / static_cast<double>(nx - 1) : g.centre.x;
      const double z = nz > 1 ? z0 + h * static_cast<double>(b) / static_cast<double>(nz - 1)
                              : 0.5 * (g.z_min + g.z_max);
      s.push_back({Vec3{x, g.centre.y, z}, r});
    }
  return s;
}

std::vector<MeasurementSphere> random_interior_spheres(const SpecimenGeometry& g, double diameter,
                                                       std::size_t count, std::uint64_t seed) {
  const double r = 0.5 * diameter;
  const double rho = g.radius - r, h = g.height() - 2 * r;
  std::vector<MeasurementSphere> s;
  if (rho <= 0 || h < 0)
    return s;
  Rng rng(seed);
  while (s.size() < count) {
    const double x = (2 * uniform01(rng) - 1) * rho, y = (2 * uniform01(rng) - 1) * rho;
    const double z = g.z_min + r + uniform01(rng) * h;
    if (x * x + y * y <= rho * rho)
      s.push_back({Vec3{g.centre.x + x, g.centre.y + y, z}, r});
  }
  return s;
}

} // namespace cemdem::analysis
