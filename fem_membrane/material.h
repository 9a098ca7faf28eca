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
// Then S = mu (I - C^-1) + lambda ln J C^-1 in the plane. Nearly incompressible
// sheets (nu -> 0.5) are fine: the plane-stress condition removes the volumetric
// stiffness from the membrane, there is no locking.
//
// The cache of a quadrature point carries the last root from evaluation to
// evaluation (NeoHookeanCache). A step of the explicit shell changes the strain
// by ~1e-7, and the logarithm and exponential the law needs (ln det C2, e^y)
// follow from their last values by series in the small change, exact to
// round-off for changes below 1e-4:
//   ln det' = ln det + log1p(x),         x = (det' - det) / det,
//   e^y' - 1 = (e^y - 1) + e^y expm1(dy);
// log1p and expm1 per point and step were a third of the sleeve's force
// evaluation. Each update rounds once, so every 64th evaluation of a point
// recomputes both with the library functions, which keeps the cached values
// within a few ulps of them.
struct NeoHookeanCache {
  static constexpr int size = 5; // doubles per quadrature point
  // y = ln C33 at the last root, C33 - 1 = e^y - 1, det C2 - 1 and ln det C2 of
  // the last evaluation, and evaluations since the last exact one.
  enum : int { y, em, dq, ln_det, age };
};

namespace detail {
// Series of log1p and expm1 for |x| < 1e-4: the first omitted terms are
// x^6/6 < 2e-25 and x^6/720 < 2e-27, far below the rounding of the results.
inline double log1p_small(double x) {
  return x * (1.0 + x * (-0.5 + x * (1.0 / 3.0 + x * (-0.25 + x * 0.2))));
}
inline double expm1_small(double x) {
  return x * (1.0 + x * (0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0 + x * (1.0 / 120.0)))));
}
constexpr double series_limit = 1e-4;
constexpr double exact_every = 64;
} // namespace detail

// The law at n points at once (a cell's four Gauss points): the same
// operations per point as one at a time, so the same bits, but the points'
// Newton iterations interleave. Each is a chain of dependent divisions and
// series; one after the other they left the core waiting on their latency.
// Eg: n strains, cache: n consecutive NeoHookeanCache entries, r: n results.
template <int n>
inline void neo_hookean_plane_stress(const double (*Eg)[3], double mu, double lambda, double* cache,
                                     LawResult* r) {
  using C = NeoHookeanCache;
  double dq[n], det[n], ln_det[n], y[n], em[n];
  bool exact[n], done[n];
  for (int k = 0; k < n; ++k) {
    double* c = cache + C::size * k;
    // det C = 1 + dq, dq = 2 tr E + 4 det E, without cancellation.
    dq[k] = 2.0 * (Eg[k][0] + Eg[k][1]) + 4.0 * (Eg[k][0] * Eg[k][1] - Eg[k][2] * Eg[k][2]);
    det[k] = 1.0 + dq[k];
    const double x = (dq[k] - c[C::dq]) / (1.0 + c[C::dq]);
    exact[k] = c[C::age] + 1 >= detail::exact_every || !(std::abs(x) < detail::series_limit);
    ln_det[k] = exact[k] ? std::log1p(dq[k]) : c[C::ln_det] + detail::log1p_small(x);
    y[k] = c[C::y];
    em[k] = exact[k] ? std::expm1(y[k]) : c[C::em];
    done[k] = false;
  }
  for (int it = 0; it < 30; ++it) {
    bool all_done = true;
    for (int k = 0; k < n; ++k) {
      if (done[k])
        continue;
      const double f = mu * em[k] + 0.5 * lambda * (ln_det[k] + y[k]);
      const double dy = -f / (mu * (1.0 + em[k]) + 0.5 * lambda);
      y[k] += dy;
      // Newton's error after a step dy is ~dy^2/2 (f''/f' <= 1 in y), so a
      // step below 1e-8 leaves ~5e-17: stop.
      if (std::abs(dy) < 1e-8) {
        em[k] += (1.0 + em[k]) * detail::expm1_small(dy);
        done[k] = true;
        continue;
      }
      all_done = false;
      em[k] = exact[k] || !(std::abs(dy) < detail::series_limit)
                  ? std::expm1(y[k])
                  : em[k] + (1.0 + em[k]) * detail::expm1_small(dy);
    }
    if (all_done)
      break;
  }
  for (int k = 0; k < n; ++k) {
    double* c = cache + C::size * k;
    c[C::y] = y[k];
    c[C::em] = em[k];
    c[C::dq] = dq[k];
    c[C::ln_det] = ln_det[k];
    c[C::age] = exact[k] ? 0.0 : c[C::age] + 1;
    const double lnJ = 0.5 * (ln_det[k] + y[k]);
    const double inv_det = 1.0 / det[k];
    // S = mu (I - C^-1) + lambda lnJ C^-1, with I - C^-1 = (det I - adj C)/det.
    const double l = lambda * lnJ;
    r[k].S[0] = (mu * (dq[k] - 2.0 * Eg[k][1]) + l * (1.0 + 2.0 * Eg[k][1])) * inv_det;
    r[k].S[1] = (mu * (dq[k] - 2.0 * Eg[k][0]) + l * (1.0 + 2.0 * Eg[k][0])) * inv_det;
    r[k].S[2] = (mu - l) * 2.0 * Eg[k][2] * inv_det;
    r[k].W = 0.5 * mu * (2.0 * (Eg[k][0] + Eg[k][1]) + em[k]) - mu * lnJ + 0.5 * lambda * lnJ * lnJ;
    r[k].C33 = 1.0 + em[k];
  }
}

inline LawResult neo_hookean_plane_stress(const double Eg[3], double mu, double lambda,
                                          double* cache) {
  const double e[1][3] = {{Eg[0], Eg[1], Eg[2]}};
  LawResult r;
  neo_hookean_plane_stress<1>(e, mu, lambda, cache, &r);
  return r;
}

} // namespace cemdem::membrane
