// Plane-stress hyperelastic laws of the membrane, inline because they sit in
// the innermost loop of the force evaluation.
//
// Input is the in-plane right Cauchy-Green tensor C (C11, C22, C12) relative to
// the natural state, in an orthonormal reference basis. The sheet is thin, so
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
inline LawResult svk_plane_stress(const double C[3], double E_plane, double nu) {
  const double e11 = 0.5 * (C[0] - 1.0), e22 = 0.5 * (C[1] - 1.0), e12 = 0.5 * C[2];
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
// cached value of the previous evaluation converges monotonically in 1-3 steps.
// Then S = mu (I - C^-1) + lambda ln J C^-1 in the plane. Nearly incompressible
// sheets (nu -> 0.5) are fine: the plane-stress condition removes the volumetric
// stiffness from the membrane, there is no locking.
inline LawResult neo_hookean_plane_stress(const double C[3], double mu, double lambda,
                                          double& c33_cache) {
  const double det = C[0] * C[1] - C[2] * C[2];
  const double ln_det = std::log(det);
  double y = std::log(c33_cache);
  for (int it = 0; it < 30; ++it) {
    const double ey = std::exp(y);
    const double f = mu * (ey - 1.0) + 0.5 * lambda * (ln_det + y);
    const double dy = -f / (mu * ey + 0.5 * lambda);
    y += dy;
    if (std::abs(dy) < 1e-13)
      break;
  }
  const double c33 = std::exp(y);
  c33_cache = c33;
  const double lnJ = 0.5 * (ln_det + y);
  const double inv_det = 1.0 / det;
  const double ci11 = C[1] * inv_det, ci22 = C[0] * inv_det, ci12 = -C[2] * inv_det;
  const double a = lambda * lnJ - mu;
  LawResult r;
  r.S[0] = mu + a * ci11;
  r.S[1] = mu + a * ci22;
  r.S[2] = a * ci12;
  r.W = 0.5 * mu * (C[0] + C[1] + c33 - 3.0) - mu * lnJ + 0.5 * lambda * lnJ * lnJ;
  r.C33 = c33;
  return r;
}

} // namespace cemdem::membrane
