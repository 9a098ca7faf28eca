#include "dem/hertz_mindlin_law.h"

#include <cmath>
#include <vector>

namespace cemdem {

void HertzMindlinLaw::compute(const Particles& p, const Domain& domain,
                              const MaterialTable& materials, PairList& pairs, double dt,
                              std::span<PairOutput> out, EnergyTally& dissipated) {
  // The pair loop of for_each_pair (pair_interaction.h), written out for the
  // law that every run uses: the same chunks (so the same energy sums), with
  // the material constants derived once and the kinematics of
  // touching_pair() computed in place.
  const std::size_t nm = materials.size();
  std::vector<hertz::Constants> constants(nm * nm);
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b)
      constants[a * nm + b] = hertz::Constants(
          materials.pair(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b)));
  const hertz::Constants* const cst = constants.data();
  const bool one_material = nm == 1;

  double len[3], inv_len[3];
  bool per[3];
  for (int k = 0; k < 3; ++k) {
    per[k] = domain.periodic[k];
    len[k] = domain.hi[k] - domain.lo[k];
    inv_len[k] = per[k] ? 1.0 / len[k] : 0.0;
  }
  const bool periodic = per[0] || per[1] || per[2];

  constexpr std::size_t chunk = kPairChunk;
  const std::size_t np = pairs.size();
  const std::size_t nchunks = (np + chunk - 1) / chunk;
  partial_.assign(nchunks, EnergyTally{});
  EnergyTally* const partial = partial_.data();

  const Vec3* __restrict x = p.x.data();
  const Vec3* __restrict v = p.v.data();
  const Vec3* __restrict w = p.w.data();
  const double* __restrict rad = p.radius.data();
  const double* __restrict mass = p.mass.data();
  const std::uint16_t* __restrict mat = p.material.data();
  const std::uint32_t* __restrict pi = pairs.i.data();
  const std::uint32_t* __restrict pj = pairs.j.data();
  PairState* __restrict st = pairs.state.data();
  PairOutput* __restrict o = out.data();

#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < nchunks; ++c) {
    EnergyTally local;
    const std::size_t end = std::min(np, (c + 1) * chunk);
    for (std::size_t q = c * chunk; q < end; ++q) {
      const std::uint32_t i = pi[q], j = pj[q];
      Vec3 d = x[j] - x[i];
      if (periodic) {
        // Domain::minimum_image with the reciprocal edge precomputed.
        if (per[0])
          d.x -= len[0] * std::nearbyint(d.x * inv_len[0]);
        if (per[1])
          d.y -= len[1] * std::nearbyint(d.y * inv_len[1]);
        if (per[2])
          d.z -= len[2] * std::nearbyint(d.z * inv_len[2]);
      }
      const double dist2 = norm2(d);
      const double ri = rad[i], rj = rad[j];
      const double rs = ri + rj;
      if (dist2 >= rs * rs) {
        // Apart (within the skin): no force, and the history is forgotten.
        ShearHistory& h = st[q].shear;
        if (h.n.x != 0 || h.n.y != 0 || h.n.z != 0)
          h = {};
        o[q] = {};
        continue;
      }
      const double dist = std::sqrt(dist2);
      const double inv_dist = 1.0 / dist;
      ContactKinematics kin;
      kin.n = d * inv_dist;
      kin.overlap = rs - dist;
      const double li = ri - 0.5 * kin.overlap; // |branch_i|
      const double lj = rj - 0.5 * kin.overlap; // |branch_j|
      kin.r_eff = ri * rj / rs;
      const double mi = mass[i], mj = mass[j];
      kin.m_eff = mi * mj / (mi + mj);
      const Vec3 wi = w[i], wj = w[j];
      // v_j + w_j x (-lj n) - v_i - w_i x (li n) = v_j - v_i - (lj w_j + li w_i) x n
      kin.v_rel = (v[j] - v[i]) - cross(lj * wj + li * wi, kin.n);
      kin.twist_rate = 0.5 * dot(wi + wj, kin.n);
      const hertz::Constants& m =
          one_material ? cst[0] : cst[static_cast<std::size_t>(mat[i]) * nm + mat[j]];
      const ContactResult r = hertz::force(kin, m, dt, st[q].shear);
      local.damping += r.dissipated_damping;
      local.friction += r.dissipated_friction;
      // Torques: branch x force, both branches along n, so both are multiples
      // of n x F.
      const Vec3 nf = cross(kin.n, r.force);
      o[q] = {r.force, -li * nf, -lj * nf};
    }
    partial[c] = local;
  }
  for (std::size_t c = 0; c < nchunks; ++c)
    dissipated += partial[c];
}

double HertzMindlinLaw::strain_energy(const Particles& p, const Domain& domain,
                                      const MaterialTable& materials,
                                      const PairList& pairs) const {
  double e = 0;
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    PairGeometry g{pairs.i[q], pairs.j[q], {}, 0};
    g.d = domain.minimum_image(p.x[g.j] - p.x[g.i]);
    g.dist2 = norm2(g.d);
    PairContact c;
    if (!touching_pair(p, g, c))
      continue;
    const PairMaterial& m = materials.pair(p.material[g.i], p.material[g.j]);
    e += hertz::normal_energy(m, c.kin.r_eff, c.kin.overlap) +
         hertz::shear_energy(m, c.kin.r_eff, c.kin.overlap, pairs.state[q].shear.fs);
  }
  return e;
}

} // namespace cemdem
