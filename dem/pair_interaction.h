#pragma once
// The particle–particle force loop and the interface of the laws it runs.
//
// A law is chosen once per run (Hertz–Mindlin; Hertz–Mindlin with parallel
// bonds; named model extensions) and called once per step through a virtual
// function; inside, `for_each_pair` runs the law's kernel over the flat pair
// array in chunks, so the per-contact call is inlined and the loop itself is
// written once for every law.

#include "dem/boundary.h"
#include "dem/domain.h"
#include "dem/material.h"
#include "dem/pair_list.h"
#include "dem/parallel.h"
#include "dem/particles.h"
#include "dem/state_archive.h"

#include <memory>
#include <span>
#include <vector>

namespace cemdem {

class BondCarrier;
class BoundaryLaw;

// Geometry of one pair in the step, computed by the loop for the kernel.
struct PairGeometry {
  std::uint32_t i, j;
  Vec3 d;       // minimum-image vector from centre i to centre j [m]
  double dist2; // |d|^2 [m^2]
};

// Everything a kernel may read.
struct PairContext {
  const Particles& p;
  const MaterialTable& materials;
  double dt;
};

class PairInteraction {
public:
  virtual ~PairInteraction() = default;
  virtual std::string name() const = 0;

  // Computes every pair of the list into `out` (one entry per pair) and adds
  // the energy dissipated in this step to `dissipated`.
  virtual void compute(const Particles& p, const Domain& domain, const MaterialTable& materials,
                       PairList& pairs, double dt, std::span<PairOutput> out,
                       EnergyTally& dissipated) = 0;

  // compute(), then p.f and p.t set to the pair sums as assign_pair_forces()
  // sets them. The default does just that; a law may do both in one pass, bit
  // for bit.
  virtual void compute_and_assign(Particles& p, const Domain& domain,
                                  const MaterialTable& materials, PairList& pairs, double dt,
                                  std::span<PairOutput> out, EnergyTally& dissipated);

  // Elastic energy stored in all pairs of the list now, exactly summed
  // (dem/exact_sum.h) [J].
  virtual ExactSum strain_energy(const Particles& p, const Domain& domain,
                                 const MaterialTable& materials, const PairList& pairs) const = 0;
  // Elastic energy that left the pairs' strain energy without any force's
  // work, summed since the start: what a bond held when it broke [J].
  virtual double energy_released() const { return 0; }

  // Stiffest translational spring per unit mass over all pairs, for the time
  // step (bonds add their own) [1/s^2]; 0 when the law adds nothing beyond Hertz.
  virtual double max_stiffness_per_mass(const Particles&, const PairList&) const { return 0; }

  // The same law against a surface (walls, rings, the FE sleeve), which
  // Simulation gives to every boundary; null: the law has none, and a case
  // with boundaries is refused.
  virtual std::shared_ptr<const BoundaryLaw> boundary_law() const = 0;

  // The law's bonds, for a law that carries them (null: it carries none).
  virtual BondCarrier* bond_carrier() { return nullptr; }
  virtual const BondCarrier* bond_carrier() const { return nullptr; }

  // State the law carries beyond the pair list (e.g. the bond store), for a
  // checkpoint; the default is a law without any.
  virtual void save(StateArchive&) const {}
  virtual void load(const StateArchive&) {}
};

// Pairs per chunk of the force loops: energy sums are summed per chunk, then
// over the chunks in order, so they do not depend on the thread count.
inline constexpr std::size_t kPairChunk = 2048;

namespace detail {
// The loop of for_each_pair and for_each_pair_of: pairs idx[0 .. n) of the
// list, or 0 .. n) without idx, in chunks of kPairChunk; a subset's pairs are
// marked touching-unknown as they are computed.
template <typename Kernel>
void pair_loop(const Particles& p, const Domain& domain, PairList& pairs, const std::uint32_t* idx,
               std::size_t n, std::span<PairOutput> out, EnergyTally& dissipated, Kernel& kernel) {
  constexpr std::size_t chunk = kPairChunk;
  const std::size_t nchunks = (n + chunk - 1) / chunk;
  std::vector<EnergyTally> partial(nchunks);
  const bool periodic = domain.any_periodic();
  const Vec3* x = p.x.data();
  const std::uint32_t* pi = pairs.i.data();
  const std::uint32_t* pj = pairs.j.data();
  PairState* st = pairs.state.data();
  std::uint8_t* touching = pairs.touching.data();

#pragma omp parallel for schedule(static) if (nchunks >= parallel_min_chunks)
  for (std::size_t c = 0; c < nchunks; ++c) {
    EnergyTally local;
    const std::size_t end = std::min(n, (c + 1) * chunk);
    for (std::size_t k = c * chunk; k < end; ++k) {
      const std::size_t q = idx ? idx[k] : k;
      PairGeometry g;
      g.i = pi[q];
      g.j = pj[q];
      g.d = x[g.j] - x[g.i];
      if (periodic)
        g.d = domain.minimum_image(g.d);
      g.dist2 = norm2(g.d);
      out[q] = kernel(g, st[q], local);
      if (idx)
        touching[q] = 1;
    }
    partial[c] = local;
  }
  for (const EnergyTally& e : partial)
    dissipated += e;
}
} // namespace detail

// Runs `kernel(geometry, state, tally) -> PairOutput` over all pairs. Chunks of
// fixed size keep the energy sums independent of the thread count.
template <typename Kernel>
void for_each_pair(const Particles& p, const Domain& domain, PairList& pairs,
                   std::span<PairOutput> out, EnergyTally& dissipated, Kernel&& kernel) {
  detail::pair_loop(p, domain, pairs, nullptr, pairs.size(), out, dissipated, kernel);
  // Every output was written; whether a pair touched is the kernel's business.
  pairs.set_touching_unknown();
}

// The same over the pairs idx[0], idx[1], ... of the list (increasing), in
// chunks of kPairChunk entries of idx: a law that runs another kernel on the
// other pairs computes its part in place, without copying it out and back.
// The pairs computed are marked touching-unknown; the others keep their flag.
// The list's touching flags must be sized (PairList::set_touching_unknown()).
template <typename Kernel>
void for_each_pair_of(const Particles& p, const Domain& domain, PairList& pairs,
                      const std::vector<std::uint32_t>& idx, std::span<PairOutput> out,
                      EnergyTally& dissipated, Kernel&& kernel) {
  detail::pair_loop(p, domain, pairs, idx.data(), idx.size(), out, dissipated, kernel);
}

// Adds the pair forces to the particles in a fixed order per particle.
void gather_pair_forces(const PairList& pairs, std::span<const PairOutput> out, Particles& p);
// The same, but sets f and t to the pair sums (as zero_forces() then
// gather_pair_forces(), bit for bit, in one pass).
void assign_pair_forces(const PairList& pairs, std::span<const PairOutput> out, Particles& p);
// The same where pair q's output is here[from[q]], or there[from[q] &
// ~elsewhere] when from[q] has the bit `elsewhere` (a rank's own outputs and
// those it received: distributed/exchange.h), without laying them out in one
// array first.
void assign_pair_forces(const PairList& pairs, std::span<const std::uint32_t> from,
                        std::uint32_t elsewhere, std::span<const PairOutput> here,
                        std::span<const PairOutput> there, Particles& p);

} // namespace cemdem
