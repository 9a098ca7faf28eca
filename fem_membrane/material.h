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
// by ~1e-7 where it rests and by up to ~1e-4 where grains push its nodes to and
// fro (a paper-scale consolidation: |d ln det C2| >= 1e-5 at three points in
// four, >= 1e-4 at one in seven, >= 1e-3 at two in 10^5), and the logarithm and
// exponential the law needs (ln det C2, e^y) follow from their last values by
// series in the small change, exact to round-off for changes below 1e-3:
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
// Series of log1p and expm1 for |x| < 1e-3: the first omitted terms are
// x^8/8 < 1.3e-25 and x^8/8! < 2.5e-29, far below the rounding of the sums
// they update (ln det C2 ~ 0.04 and e^y - 1 ~ -0.04 have ulps of ~7e-18).
template <class V>
inline V log1p_small(V x) {
  return x * (1.0 +
              x * (-0.5 +
                   x * (1.0 / 3.0 + x * (-0.25 + x * (0.2 + x * (-1.0 / 6.0 + x * (1.0 / 7.0)))))));
}
template <class V>
inline V expm1_small(V x) {
  return x *
         (1.0 + x * (0.5 + x * (1.0 / 6.0 +
                                x * (1.0 / 24.0 +
                                     x * (1.0 / 120.0 + x * (1.0 / 720.0 + x * (1.0 / 5040.0)))))));
}
constexpr double series_limit = 1e-3;
constexpr double exact_every = 64;
} // namespace detail

// Lane types for the laws: a law written once, over V = double (one point)
// or a vector of doubles (a cell's points side by side, gauss_points.h). Each
// lane does the operations of one point in their order, so a lane's bits are
// those of the scalar law. Lanes<V> supplies the comparisons' mask type, a
// blend, whether any lane of a mask is set, and lane access for the library
// functions that have no vector form.
template <class V>
struct Lanes;

template <>
struct Lanes<double> {
  using Mask = bool;
  static constexpr int n = 1;
  static double select(bool m, double a, double b) { return m ? a : b; }
  static bool any(bool m) { return m; }
  static bool lane(bool m, int) { return m; }
  static double get(double v, int) { return v; }
  static void set(double& v, int, double x) { v = x; }
  static bool lnot(bool m) { return !m; }
  static double abs(double a) { return std::abs(a); }
  static double load(const double* p) { return *p; }
  static void store(double* p, double v) { *p = v; }
};

// The law at the Lanes<V>::n points of `cache`, a block of NeoHookeanCache
// entries stored field by field (field f of lane k at cache[n f + k], so each
// field of the lanes is one vector load): strains Eg, results S, W and C33
// per lane. The points' Newton
// iterations run together; a lane that has converged is left as it is, so
// each lane takes exactly the steps it takes alone.
template <class V>
struct LawLanes {
  V S[3];
  V W;
  V C33;
};

template <class V>
[[gnu::always_inline]] inline LawLanes<V> neo_hookean_lanes(const V (&Eg)[3], double mu,
                                                            double lambda, double* cache) {
  using C = NeoHookeanCache;
  using L = Lanes<V>;
  using M = typename L::Mask;
  constexpr int n = L::n;
  const V c_y = L::load(cache + n * C::y), c_em = L::load(cache + n * C::em),
          c_dq = L::load(cache + n * C::dq), c_ln = L::load(cache + n * C::ln_det),
          c_age = L::load(cache + n * C::age);
  const V zero = V{};
  // det C = 1 + dq, dq = 2 tr E + 4 det E, without cancellation.
  const V dq = 2.0 * (Eg[0] + Eg[1]) + 4.0 * (Eg[0] * Eg[1] - Eg[2] * Eg[2]);
  const V det = 1.0 + dq;
  const V x = (dq - c_dq) / (1.0 + c_dq);
  const M exact = (c_age + 1.0 >= detail::exact_every) | L::lnot(L::abs(x) < detail::series_limit);
  V ln_det = c_ln + detail::log1p_small(x);
  V y = c_y;
  V em = c_em;
  if (L::any(exact))
    for (int k = 0; k < n; ++k)
      if (L::lane(exact, k)) {
        L::set(ln_det, k, std::log1p(L::get(dq, k)));
        L::set(em, k, std::expm1(L::get(y, k)));
      }
  M active = zero == zero; // all lanes
  for (int it = 0; it < 30 && L::any(active); ++it) {
    const V f = mu * em + 0.5 * lambda * (ln_det + y);
    const V dy = -f / (mu * (1.0 + em) + 0.5 * lambda);
    y = L::select(active, y + dy, y);
    // Newton's error after a step dy is ~dy^2/2 (f''/f' <= 1 in y), so a
    // step below 1e-8 leaves ~5e-17: stop. A converged lane, and a lane whose
    // step is small, updates e^y by the series, e^y' - 1 = (e^y - 1) +
    // e^y expm1(dy); the others (and every lane of an exact evaluation) call
    // the library.
    const M converged = active & (L::abs(dy) < 1e-8);
    em = L::select(active, em + (1.0 + em) * detail::expm1_small(dy), em);
    const M library =
        active & L::lnot(converged) & (exact | L::lnot(L::abs(dy) < detail::series_limit));
    if (L::any(library))
      for (int k = 0; k < n; ++k)
        if (L::lane(library, k))
          L::set(em, k, std::expm1(L::get(y, k)));
    active = active & L::lnot(converged);
  }
  L::store(cache + n * C::y, y);
  L::store(cache + n * C::em, em);
  L::store(cache + n * C::dq, dq);
  L::store(cache + n * C::ln_det, ln_det);
  L::store(cache + n * C::age, L::select(exact, zero, c_age + 1.0));
  const V lnJ = 0.5 * (ln_det + y);
  const V inv_det = 1.0 / det;
  // S = mu (I - C^-1) + lambda lnJ C^-1, with I - C^-1 = (det I - adj C)/det.
  const V l = lambda * lnJ;
  LawLanes<V> r;
  r.S[0] = (mu * (dq - 2.0 * Eg[1]) + l * (1.0 + 2.0 * Eg[1])) * inv_det;
  r.S[1] = (mu * (dq - 2.0 * Eg[0]) + l * (1.0 + 2.0 * Eg[0])) * inv_det;
  r.S[2] = (mu - l) * 2.0 * Eg[2] * inv_det;
  r.W = 0.5 * mu * (2.0 * (Eg[0] + Eg[1]) + em) - mu * lnJ + 0.5 * lambda * lnJ * lnJ;
  r.C33 = 1.0 + em;
  return r;
}

inline LawResult neo_hookean_plane_stress(const double Eg[3], double mu, double lambda,
                                          double* cache) {
  const double e[3] = {Eg[0], Eg[1], Eg[2]};
  const LawLanes<double> l = neo_hookean_lanes<double>(e, mu, lambda, cache);
  return {{l.S[0], l.S[1], l.S[2]}, l.W, l.C33};
}

} // namespace cemdem::membrane
