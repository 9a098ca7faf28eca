// The 2x2 Gauss points of a bilinear cell, and four-lane vectors over them.
//
// The per-step loops over cells (membrane_force.cc, pressure.cc) work on a
// cell's four points side by side, point q in lane q. Each lane does the
// operations the scalar loop did for its point, in their order, and sums over
// the points run in point order (sum_in_order), so the vectors change no bits.
// At the x86-64 baseline a lane vector is two SSE2 registers, with AVX2 (the
// cell kernel's second build, membrane_force.cc) one; neither has FMA, so no
// product is fused and every lane rounds as scalar code does.
#pragma once

// (-Wpsabi is off project-wide: the top-level CMakeLists.txt says why.)

#include "material.h"

#include <immintrin.h>

#include <cstdint>
#include <cstring>

namespace cemdem::membrane {

// Points on the unit square in deal.II's lexicographic order.
inline constexpr double gp_lo = 0.5 - 0.28867513459481288225; // 1/2 - 1/(2 sqrt 3)
inline constexpr double gp_hi = 0.5 + 0.28867513459481288225;
inline constexpr double gauss[4][2] = {
    {gp_lo, gp_lo}, {gp_hi, gp_lo}, {gp_lo, gp_hi}, {gp_hi, gp_hi}};

namespace lanes {
using v4 = double __attribute__((vector_size(32)));
using m4 = std::int64_t __attribute__((vector_size(32))); // a comparison's lanes: 0 or -1
[[gnu::always_inline]] inline v4 splat4(double a) {
  return v4{a, a, a, a};
}
[[gnu::always_inline]] inline v4 load4(const double* p) {
  v4 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
// The points' coordinates xi and eta, lane q = point q.
[[gnu::always_inline]] inline v4 gauss_xi() {
  return v4{gauss[0][0], gauss[1][0], gauss[2][0], gauss[3][0]};
}
[[gnu::always_inline]] inline v4 gauss_eta() {
  return v4{gauss[0][1], gauss[1][1], gauss[2][1], gauss[3][1]};
}
// ((0 + t0) + t1) + t2) + t3, added to s: the scalar loop's sum over the points.
[[gnu::always_inline]] inline double sum_in_order(const v4& t, double s = 0.0) {
  for (int q = 0; q < 4; ++q)
    s += t[q];
  return s;
}
// The lane vectors' sum in point order, lane by lane: (((0 + t[0]) + t[1]) +
// t[2]) + t[3], as sum_in_order forms each lane's sum of a transposed vector.
[[gnu::always_inline]] inline v4 sum_in_order(const v4 (&t)[4]) {
  v4 s = splat4(0.0);
  for (int q = 0; q < 4; ++q)
    s += t[q];
  return s;
}
// out[q] = {in[0][q], in[1][q], in[2][q], in[3][q]}: four quantities' values
// at the points become the four quantities' values at each point.
[[gnu::always_inline]] inline void transpose4(const v4* in, v4 (&out)[4]) {
  const v4 lo01 = __builtin_shufflevector(in[0], in[1], 0, 4, 2, 6);
  const v4 hi01 = __builtin_shufflevector(in[0], in[1], 1, 5, 3, 7);
  const v4 lo23 = __builtin_shufflevector(in[2], in[3], 0, 4, 2, 6);
  const v4 hi23 = __builtin_shufflevector(in[2], in[3], 1, 5, 3, 7);
  out[0] = __builtin_shufflevector(lo01, lo23, 0, 1, 4, 5);
  out[1] = __builtin_shufflevector(hi01, hi23, 0, 1, 4, 5);
  out[2] = __builtin_shufflevector(lo01, lo23, 2, 3, 6, 7);
  out[3] = __builtin_shufflevector(hi01, hi23, 2, 3, 6, 7);
}
// The lanes' square roots, one per instruction set of the kernel files
// (membrane_force.cc, bending.cc): at the baseline as two SSE2 halves, with
// AVX2 at once.
[[gnu::always_inline]] inline v4 vsqrt4_sse2(v4 a) {
  const __m128d lo = _mm_sqrt_pd(__m128d{a[0], a[1]}), hi = _mm_sqrt_pd(__m128d{a[2], a[3]});
  return v4{lo[0], lo[1], hi[0], hi[1]};
}
#pragma GCC push_options
#pragma GCC target("avx2")
[[gnu::always_inline]] inline v4 vsqrt4_avx2(v4 a) {
  return _mm256_sqrt_pd(a);
}
#pragma GCC pop_options
} // namespace lanes

// The material laws over a cell's four points (material.h).
template <>
struct Lanes<lanes::v4> {
  using V = lanes::v4;
  using Mask = lanes::m4;
  static constexpr int n = 4;
  [[gnu::always_inline]] static V select(Mask m, V a, V b) { return m ? a : b; }
  [[gnu::always_inline]] static bool any(Mask m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }
  [[gnu::always_inline]] static bool lane(Mask m, int k) { return m[k] != 0; }
  [[gnu::always_inline]] static double get(V v, int k) { return v[k]; }
  [[gnu::always_inline]] static void set(V& v, int k, double x) { v[k] = x; }
  [[gnu::always_inline]] static V load(const double* p) { return lanes::load4(p); }
  [[gnu::always_inline]] static void store(double* p, V v) { std::memcpy(p, &v, sizeof v); }
  [[gnu::always_inline]] static Mask lnot(Mask m) { return ~m; }
  // |a| as std::abs forms it: the sign bit cleared.
  [[gnu::always_inline]] static V abs(V a) {
    return reinterpret_cast<V>(reinterpret_cast<Mask>(a) & (Mask{} + INT64_MAX));
  }
};

} // namespace cemdem::membrane
