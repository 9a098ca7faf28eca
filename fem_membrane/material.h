// Plane-stress hyperelastic laws of the membrane, inline because they sit in
// the innermost loop of the force evaluation.
//
// Input is the in-plane Green-Lagrange strain E = (C - I)/2 (E11, E22, E12)
// relative to the natural state, in an orthonormal reference basis; taking E
// rather than C keeps small strains free of cancellation. The sheet is thin, so
// the through-thickness stress vanishes: S33 = 0 fixes the thickness stretch
// C33 = lambda_3^2, and the in-plane second Piola-Kirchhoff stress S follows.
// Output: S (S11, S22, S12) and the strain energy per unit natural volume.
#pragma once

#include <cmath>

namespace cemdem::membrane {

struct LawResult {
  double S[3];
  double W;
  double C33;
};

// St Venant-Kirchhoff: S = E/(1-nu^2) [(1-nu) E_GL + nu tr(E_GL) I], the
// plane-stress reduction of S = lambda tr(E) I + 2 mu E. Linear in the
// Green-Lagrange strain, hence only for moderate strains (it softens in
// compression), but it is the law of the small-strain benchmarks.
inline LawResult svk_plane_stress(const double Eg[3], double E_plane, double nu) {
  const double e11 = Eg[0], e22 = Eg[1], e12 = Eg[2];
  LawResult r;
  r.S[0] = E_plane * (e11 + nu * e22);
  r.S[1] = E_plane * (e22 + nu * e11);
  r.S[2] = E_plane * (1.0 - nu) * e12;
  r.W = 0.5 * (r.S[0] * e11 + r.S[1] * e22 + 2.0 * r.S[2] * e12);
  r.C33 = 1.0 - 2.0 * nu / (1.0 - nu) * (e11 + e22);
  return r;
}

// Compressible neo-Hookean, W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2.
// S33 = 0 reads mu (C33 - 1) + lambda ln J = 0 with ln J = (ln det C2 + ln C33)/2;
// in y = ln C33 the left side is increasing and convex, so Newton from the
// root of the previous evaluation converges monotonically in 1-2 steps.
// `cache` holds that root y and C33 - 1 = e^y - 1 with it: a step of the
// explicit shell changes the strain by ~1e-7, so most evaluations start
// next to the root, and the cached e^y - 1 spares the expm1 the first
// Newton residual would need (an expm1 per quadrature point per step was a
// tenth of the shell's time).
// Then S = mu (I - C^-1) + lambda ln J C^-1 in the plane. Nearly incompressible
// sheets (nu -> 0.5) are fine: the plane-stress condition removes the volumetric
// stiffness from the membrane, there is no locking.
inline LawResult neo_hookean_plane_stress(const double Eg[3], double mu, double lambda,
                                          double* cache) {
  // det C = 1 + dq, dq = 2 tr E + 4 det E, without cancellation.
  const double dq = 2.0 * (Eg[0] + Eg[1]) + 4.0 * (Eg[0] * Eg[1] - Eg[2] * Eg[2]);
  const double det = 1.0 + dq;
  const double ln_det = std::log1p(dq);
  double y = cache[0], em = cache[1];
  for (int it = 0; it < 30; ++it) {
    const double f = mu * em + 0.5 * lambda * (ln_det + y);
    const double dy = -f / (mu * (1.0 + em) + 0.5 * lambda);
    y += dy;
    // Newton's error after a step dy is ~dy^2/2 (f''/f' <= 1 in y), so a step
    // below 1e-8 leaves ~5e-17: stop, and update e^y - 1 to second order
    // (third-order error ~2e-25: the cached value does not drift from e^y - 1
    // over the evaluations of a long hold).
    if (std::abs(dy) < 1e-8) {
      em += (1.0 + em) * (dy + 0.5 * dy * dy);
      break;
    }
    em = std::expm1(y);
  }
  cache[0] = y;
  cache[1] = em;
  const double lnJ = 0.5 * (ln_det + y);
  const double inv_det = 1.0 / det;
  // S = mu (I - C^-1) + lambda lnJ C^-1, with I - C^-1 = (det I - adj C)/det.
  const double l = lambda * lnJ;
  LawResult r;
  r.S[0] = (mu * (dq - 2.0 * Eg[1]) + l * (1.0 + 2.0 * Eg[1])) * inv_det;
  r.S[1] = (mu * (dq - 2.0 * Eg[0]) + l * (1.0 + 2.0 * Eg[0])) * inv_det;
  r.S[2] = (mu - l) * 2.0 * Eg[2] * inv_det;
  r.W = 0.5 * mu * (2.0 * (Eg[0] + Eg[1]) + em) - mu * lnJ + 0.5 * lambda * lnJ * lnJ;
  r.C33 = 1.0 + em;
  return r;
}

} // namespace cemdem::membrane
