#include "dem/hertz_mindlin_law.h"

namespace cemdem {

void HertzMindlinLaw::compute(const Particles& p, const Domain& domain,
                              const MaterialTable& materials, PairList& pairs, double dt,
                              std::span<PairOutput> out, EnergyTally& dissipated) {
  for_each_pair(p, domain, pairs, out, dissipated,
                [&](const PairGeometry& g, PairState& s, EnergyTally& e) -> PairOutput {
                  PairContact c;
                  if (!touching_pair(p, g, c)) {
                    s.shear = {};
                    return {};
                  }
                  const ContactResult r =
                      hertz::force(c.kin, materials.pair(p.material[g.i], p.material[g.j]), dt,
                                   s.shear);
                  e.damping += r.dissipated_damping;
                  e.friction += r.dissipated_friction;
                  return {r.force, cross(c.branch_i, -r.force), cross(c.branch_j, r.force)};
                });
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
