#include "dem/pair_interaction.h"
#include "dem/parallel.h"

namespace cemdem {

namespace {
// `output(q)`: the output of pair q.
template <bool add, typename Output>
void gather(const PairList& pairs, const Output& output, Particles& p) {
  const std::size_t n = p.size();
  const std::uint32_t* __restrict begin = pairs.begin.data();
  const std::uint32_t* __restrict tbegin = pairs.tbegin.data();
  const std::uint32_t* __restrict tpair = pairs.tpair.data();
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
      const PairOutput& o = output(tpair[s]);
      f += o.force;
      t += o.torque_j;
    }
    for (std::uint32_t q = begin[k]; q < begin[k + 1]; ++q) {
      const PairOutput& o = output(q);
      f -= o.force;
      t += o.torque_i;
    }
    pf[k] = f;
    pt[k] = t;
  }
}
// The outputs of a list in one array.
struct InOrder {
  const PairOutput* __restrict o;
  const PairOutput& operator()(std::uint32_t q) const { return o[q]; }
};
} // namespace

void gather_pair_forces(const PairList& pairs, std::span<const PairOutput> out, Particles& p) {
  gather<true>(pairs, InOrder{out.data()}, p);
}

void PairInteraction::compute_and_assign(Particles& p, const Domain& domain,
                                         const MaterialTable& materials, PairList& pairs, double dt,
                                         std::span<PairOutput> out, EnergyTally& dissipated) {
  compute(p, domain, materials, pairs, dt, out, dissipated);
  assign_pair_forces(pairs, out, p);
}

void assign_pair_forces(const PairList& pairs, std::span<const PairOutput> out, Particles& p) {
  gather<false>(pairs, InOrder{out.data()}, p);
}

void assign_pair_forces(const PairList& pairs, std::span<const std::uint32_t> from,
                        std::uint32_t elsewhere, std::span<const PairOutput> here,
                        std::span<const PairOutput> there, Particles& p) {
  const std::uint32_t* __restrict f = from.data();
  const PairOutput* __restrict h = here.data();
  const PairOutput* __restrict t = there.data();
  gather<false>(
      pairs,
      [=](std::uint32_t q) -> const PairOutput& {
        const std::uint32_t k = f[q];
        return k & elsewhere ? t[k & ~elsewhere] : h[k];
      },
      p);
}

} // namespace cemdem
