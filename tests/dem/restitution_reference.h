#pragma once
// Reference solution of a damped normal Hertz impact, independent of the code
// under test: RK4 on the nondimensional equation of motion, and the map between
// the damping ratio beta and the coefficient of restitution e built on it.
//
// Model (hertz_mindlin.h): m* U'' = -max(0, F_el + F_d) with
//   F_el = k U^(3/2),  k = (4/3) E* sqrt(R*),
//   F_d  = c U',       c  = 2 beta sqrt(m* k_t),  k_t = dF_el/dU = (3/2) k U^(1/2).
// Scale U = L x and t = T tau. Choosing T^2 = m* / (k L^(1/2)) makes the spring
// coefficient 1, and then the dashpot coefficient is
//   2 beta sqrt((3/2) k / m*) L^(1/4) T = 2 beta sqrt(3/2)   (L drops out).
// Choosing L so that the scaled impact speed is 1, v0 T = L, gives
//   L = (m* v0^2 / k)^(2/5),  T = L / v0, and
//   x'' = -max(0, x^(3/2) + 2 sqrt(3/2) beta x^(1/4) x'),  x(0) = 0, x'(0) = 1.
// No parameter but beta is left: e = -x'(tau_end), at the return to x = 0,
// depends on beta alone (Tsuji et al. 1992, Powder Technol. 71, 239), and the
// contact lasts tau_c T, the overlap peaks at x_max L.
//
// Closed forms used to check this reference:
// - beta = 0: energy x'^2/2 + x^(5/2)/(5/2) = 1/2, so x_max = (5/4)^(2/5) and
//   tau_c = 2 x_max int_0^1 ds / sqrt(1 - s^(5/2)) = 2 x_max (2/5) B(2/5, 1/2),
//   which is Hertz's t_c = 2.868 (m*^2 / (R* E*^2 v0))^(1/5) (constant 2.86827).
// - Any beta, exactly (derived here): with y = x^(5/4) as the coordinate and
//   w = x' the speed, dw/dy = (dw/dx)/(dy/dx) = -(4/5)(y/w) - (4/5) c, c = 2 sqrt(3/2) beta:
//   the phase curve of the LINEAR oscillator y'' + 2 zeta omega y' + omega^2 y = 0
//   with omega^2 = 4/5 and zeta = c/sqrt(5) = beta sqrt(6/5). The force is zero
//   exactly where the linear oscillator's is (x^(3/2) + c x^(1/4) w = x^(1/4)(y + c w)),
//   and the speeds at y = 0 are the speeds at x = 0. So e(beta) is the
//   restitution of a linear spring-dashpot with damping ratio zeta:
//   * without the clamp (attractive end allowed): e = exp(-pi zeta / sqrt(1 - zeta^2)),
//     i.e. beta = sqrt(5/6) (-ln e) / sqrt(ln(e)^2 + pi^2). This is exactly the map
//     LIGGGHTS uses for its Hertz model (doc/gran_model_hertz.html: gamma_n =
//     2 sqrt(5/6) |beta_L| sqrt(S_n m*), beta_L = ln e / sqrt(ln^2 e + pi^2), S_n = k_t);
//   * with the clamp (cemdem, LIGGGHTS limitForce on), the contact ends where the
//     linear oscillator's force first vanishes, at phase theta* with
//     tan theta* = 2 zeta sqrt(1 - zeta^2) / (2 zeta^2 - 1), and there the speed is
//     v0 exp(-zeta theta* / sqrt(1 - zeta^2)) (the cofactor is exactly 1), so
//       e = exp(-zeta theta* / sqrt(1 - zeta^2)),  theta* = atan2(2 zeta sqrt(1-zeta^2), 2 zeta^2 -
//       1),
//     the linear-dashpot result of Schwager & Poeschel (2007, Granular Matter 9, 465);
//     for zeta > 1 (overdamped), e = exp(-zeta artanh(2 zeta s / (2 zeta^2 - 1)) / s),
//     s = sqrt(zeta^2 - 1), and e = exp(-2) at zeta = 1.
//   The clamped e exceeds LIGGGHTS' map: 0.8468 against 0.8417 at beta = 0.05,
//   0.5454 against 0.4939 at beta = 0.2, 0.273 against 0.128 at beta = 0.5.
// - Small beta: de/dbeta(0) = -pi sqrt(6/5) = -3.4414 (both forms).
// A function mapping e -> beta for users belongs in dem/restitution.h; these
// are the test's own, written from the equation above.

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cemdem::test {

struct NondimImpact {
  double restitution = 0;  // -x' at the return to x = 0
  double contact_time = 0; // tau_c
  double max_overlap = 0;  // x_max
};

inline NondimImpact integrate_nondim_impact(double beta, double h = 1e-5) {
  const double c = 2.0 * std::sqrt(1.5) * beta;
  auto acc = [c](double x, double v) {
    const double xp = std::max(x, 0.0);
    return -std::max(0.0, xp * std::sqrt(xp) + c * std::sqrt(std::sqrt(xp)) * v);
  };
  double x = 0, v = 1, t = 0;
  NondimImpact r;
  for (long k = 0; k < 100000000; ++k) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (k > 0 && xn <= 0) {
      // Cubic Hermite interpolation of x on [t, t + h] for the crossing.
      double lo = 0, hi = 1;
      auto xs = [&](double s) {
        const double s2 = s * s, s3 = s2 * s;
        return (2 * s3 - 3 * s2 + 1) * x + (s3 - 2 * s2 + s) * h * v + (-2 * s3 + 3 * s2) * xn +
               (s3 - s2) * h * vn;
      };
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (xs(mid) > 0 ? lo : hi) = mid;
      }
      const double s = 0.5 * (lo + hi);
      r.contact_time = t + s * h;
      r.restitution = -(v + s * (vn - v)); // x'' is smooth there; linear is ample
      return r;
    }
    x = xn;
    v = vn;
    t += h;
    r.max_overlap = std::max(r.max_overlap, x);
  }
  return r;
}

inline double restitution_of_damping_ratio(double beta, double h = 1e-5) {
  return integrate_nondim_impact(beta, h).restitution;
}

// LIGGGHTS' closed-form map (see above): exact without the clamp, beta < sqrt(5/6).
inline double liggghts_restitution(double beta) {
  return std::exp(-std::numbers::pi * beta / std::sqrt(5.0 / 6.0 - beta * beta));
}

// Exact restitution of the clamped model (see above), any beta >= 0.
inline double clamped_restitution(double beta) {
  const double z = beta * std::sqrt(1.2);
  if (z < 1 - 1e-9) {
    const double s = std::sqrt(1 - z * z);
    return std::exp(-z * std::atan2(2 * z * s, 2 * z * z - 1) / s);
  }
  if (z > 1 + 1e-9) {
    const double s = std::sqrt(z * z - 1);
    return std::exp(-z * std::atanh(2 * z * s / (2 * z * z - 1)) / s);
  }
  return std::exp(-2.0);
}

// Its inverse, beta for restitution e in (0, 1] (bisection; e decreases with beta).
inline double clamped_damping_ratio(double e) {
  if (e >= 1)
    return 0;
  double lo = 0, hi = 1;
  while (clamped_restitution(hi) > e)
    hi *= 2;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (clamped_restitution(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

} // namespace cemdem::test
