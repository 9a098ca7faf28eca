#include "dem/pair_interaction.h"
#include "dem/parallel.h"

namespace cemdem {

namespace {
template <bool add>
void gather(const PairList& pairs, std::span<const PairOutput> out, Particles& p) {
  const std::size_t n = p.size();
  const std::uint32_t* __restrict begin = pairs.begin.data();
  const std::uint32_t* __restrict tbegin = pairs.tbegin.data();
  const std::uint32_t* __restrict tpair = pairs.tpair.data();
  const PairOutput* __restrict o = out.data();
  Vec3* __restrict pf = p.f.data();
  Vec3* __restrict pt = p.t.data();
#pragma omp parallel for schedule(static) if (n >= parallel_min_items)
  for (std::size_t k = 0; k < n; ++k) {
    Vec3 f, t;
    if constexpr (add) {
      f = pf[k];
      t = pt[k];
    }
    // In increasing pair order (pairs as j come before those as i): the order
    // a one-thread pair loop adds them in (HertzMindlinLaw::compute_and_assign).
    for (std::uint32_t s = tbegin[k]; s < tbegin[k + 1]; ++s) {
      const std::uint32_t q = tpair[s];
      f += o[q].force;
      t += o[q].torque_j;
    }
    for (std::uint32_t q = begin[k]; q < begin[k + 1]; ++q) {
      f -= o[q].force;
      t += o[q].torque_i;
    }
    pf[k] = f;
    pt[k] = t;
  }
}
} // namespace

void gather_pair_forces(const PairList& pairs, std::span<const PairOutput> out, Particles& p) {
  gather<true>(pairs, out, p);
}

void PairInteraction::compute_and_assign(Particles& p, const Domain& domain,
                                         const MaterialTable& materials, PairList& pairs, double dt,
                                         std::span<PairOutput> out, EnergyTally& dissipated) {
  compute(p, domain, materials, pairs, dt, out, dissipated);
  assign_pair_forces(pairs, out, p);
}

void assign_pair_forces(const PairList& pairs, std::span<const PairOutput> out, Particles& p) {
  gather<false>(pairs, out, p);
}

} // namespace cemdem
