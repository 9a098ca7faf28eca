#include "dem/pair_interaction.h"

namespace cemdem {

void gather_pair_forces(const PairList& pairs, std::span<const PairOutput> out, Particles& p) {
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 f = p.f[k], t = p.t[k];
    for (std::uint32_t q = pairs.begin[k]; q < pairs.begin[k + 1]; ++q) {
      f -= out[q].force;
      t += out[q].torque_i;
    }
    for (std::uint32_t s = pairs.tbegin[k]; s < pairs.tbegin[k + 1]; ++s) {
      const std::uint32_t q = pairs.tpair[s];
      f += out[q].force;
      t += out[q].torque_j;
    }
    p.f[k] = f;
    p.t[k] = t;
  }
}

} // namespace cemdem
