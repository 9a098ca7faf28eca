#include "dem/material.h"

#include <algorithm>

namespace cemdem {

PairMaterial mix(const Material& a, const Material& b) {
  const double ea = a.youngs_modulus(), eb = b.youngs_modulus();
  const double na = a.poisson_ratio, nb = b.poisson_ratio;
  PairMaterial p;
  p.e_star = 1.0 / ((1.0 - na * na) / ea + (1.0 - nb * nb) / eb);
  p.g_star = 1.0 / ((2.0 - na) / a.shear_modulus + (2.0 - nb) / b.shear_modulus);
  // The weaker surface decides sliding, as in PFC.
  p.friction = std::min(a.friction, b.friction);
  p.damping_normal = 0.5 * (a.damping_normal + b.damping_normal);
  p.damping_shear = 0.5 * (a.damping_shear + b.damping_shear);
  return p;
}

std::uint16_t MaterialTable::add(const Material& m) {
  materials_.push_back(m);
  rebuild_pairs();
  return static_cast<std::uint16_t>(materials_.size() - 1);
}

void MaterialTable::rebuild_pairs() {
  const std::size_t n = materials_.size();
  pairs_.assign(n * n, {});
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      pairs_[a * n + b] = mix(materials_[a], materials_[b]);
}

} // namespace cemdem
