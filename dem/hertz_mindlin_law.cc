#include "dem/hertz_mindlin_law.h"

#include <immintrin.h>

#include <cmath>
#include <vector>

namespace cemdem {

// 32-byte vectors are passed only inside AVX2 code (all inlined).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace {

// Contacts are computed W at a time in GCC vector types: W = 2 with the
// x86-64 baseline (SSE2), W = 4 where the CPU has AVX2 (chosen at run time).
// The kernel is latency-bound (sqrt -> div -> sqrt ...), so lanes are nearly
// free. Each lane does exactly the IEEE operations of the scalar
// hertz::force() in the same order (no FMA contraction: AVX2 without FMA), so
// a contact gets the same bits whichever lane, batch, ISA or thread computes it.
using v2d = double __attribute__((vector_size(16)));
using v4d = double __attribute__((vector_size(32)));

inline v2d vsqrt(v2d a) {
  return _mm_sqrt_pd(a);
}
__attribute__((target("avx"))) inline v4d vsqrt(v4d a) {
  return _mm256_sqrt_pd(a);
}

template <class vd>
constexpr int lanes = sizeof(vd) / sizeof(double);

template <class vd>
inline vd splat(double a) {
  vd r;
  for (int l = 0; l < lanes<vd>; ++l)
    r[l] = a;
  return r;
}

template <class vd>
struct V3 {
  vd x, y, z;
};
template <class vd>
inline V3<vd> operator+(const V3<vd>& a, const V3<vd>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class vd>
inline V3<vd> operator-(const V3<vd>& a, const V3<vd>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class vd>
inline V3<vd> operator*(vd s, const V3<vd>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class vd>
inline V3<vd> operator*(const V3<vd>& a, vd s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class vd>
inline vd dot(const V3<vd>& a, const V3<vd>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class vd>
inline V3<vd> cross(const V3<vd>& a, const V3<vd>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class vd, class vm>
inline V3<vd> select(vm m, const V3<vd>& a, const V3<vd>& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}
template <class vd>
inline void set(V3<vd>& a, int l, const Vec3& b) {
  a.x[l] = b.x;
  a.y[l] = b.y;
  a.z[l] = b.z;
}
template <class vd>
inline Vec3 lane(const V3<vd>& a, int l) {
  return {a.x[l], a.y[l], a.z[l]};
}

// Periodic minimum image as Domain::minimum_image, with the reciprocal edge.
struct Image {
  double len[3], inv_len[3];
  bool per[3];
  bool any;
  explicit Image(const Domain& domain) {
    for (int k = 0; k < 3; ++k) {
      per[k] = domain.periodic[k];
      len[k] = domain.hi[k] - domain.lo[k];
      inv_len[k] = per[k] ? 1.0 / len[k] : 0.0;
    }
    any = per[0] || per[1] || per[2];
  }
  Vec3 operator()(Vec3 d) const {
    if (any) {
      if (per[0])
        d.x -= len[0] * std::nearbyint(d.x * inv_len[0]);
      if (per[1])
        d.y -= len[1] * std::nearbyint(d.y * inv_len[1]);
      if (per[2])
        d.z -= len[2] * std::nearbyint(d.z * inv_len[2]);
    }
    return d;
  }
};

struct KernelArgs {
  const Vec3* x;
  const Vec3* v;
  const Vec3* w;
  const double* rad;
  const double* mass;
  const std::uint16_t* mat;
  const std::uint32_t* pi;
  const std::uint32_t* pj;
  PairState* st;
  PairOutput* o;
  const hertz::Constants* cst;
  std::size_t nm;
  std::size_t np;
  std::size_t nchunks;
  double dt;
  EnergyTally* partial;
  Image image;
};

// One chunk of pairs: a first pass finds the touching pairs (and clears the
// others), a second computes hertz::force() for W touching pairs at a time.
template <class vd>
__attribute__((always_inline)) inline void chunk_work(const KernelArgs& A, std::size_t c,
                                                      std::uint32_t* touch, double* geo) {
  constexpr int W = lanes<vd>;
  constexpr std::size_t chunk = kPairChunk;
  const std::size_t np = A.np, nm = A.nm;
  const Vec3* __restrict x = A.x;
  const Vec3* __restrict v = A.v;
  const Vec3* __restrict w = A.w;
  const double* __restrict rad = A.rad;
  const double* __restrict mass = A.mass;
  const std::uint16_t* __restrict mat = A.mat;
  const std::uint32_t* __restrict pi = A.pi;
  const std::uint32_t* __restrict pj = A.pj;
  PairState* __restrict st = A.st;
  PairOutput* __restrict o = A.o;
  const hertz::Constants* __restrict cst = A.cst;
  const Image& image = A.image;
  EnergyTally* partial = A.partial;
  const vd vdt = splat<vd>(A.dt);
  const std::size_t begin = c * chunk, end = std::min(np, (c + 1) * chunk);
  std::size_t nt = 0;
  for (std::size_t q = begin; q < end; ++q) {
    const Vec3 d = image(x[pj[q]] - x[pi[q]]);
    const double rs = rad[pi[q]] + rad[pj[q]];
    const double dist2 = norm2(d);
    if (dist2 < rs * rs) {
      double* g = &geo[4 * nt];
      g[0] = d.x;
      g[1] = d.y;
      g[2] = d.z;
      g[3] = dist2;
      touch[nt++] = static_cast<std::uint32_t>(q);
      continue;
    }
    // Apart (within the skin): no force, and the history is forgotten.
    ShearHistory& h = st[q].shear;
    if (h.n.x != 0 || h.n.y != 0 || h.n.z != 0 || norm2(h.fs) != 0)
      h = {};
    o[q] = {};
  }

  EnergyTally local;
  for (std::size_t k = 0; k < nt; k += W) {
    const int valid = static_cast<int>(std::min<std::size_t>(W, nt - k));
    std::uint32_t q[W], i[W], j[W];
    V3<vd> d{}, wi{}, wj{}, vi{}, vj{}, fs_old{}, n_old{};
    vd dist2{}, ri{}, rj{}, mi{}, mj{}, fn_coef{}, ks_coef{}, cn_coef{}, cs_coef{}, friction{};
    for (int l = 0; l < W; ++l) {
      // Lanes past the end repeat the last contact; they are not stored.
      const std::size_t kl = k + static_cast<std::size_t>(std::min(l, valid - 1));
      q[l] = touch[kl];
      i[l] = pi[q[l]];
      j[l] = pj[q[l]];
      const double* g = &geo[4 * kl];
      d.x[l] = g[0];
      d.y[l] = g[1];
      d.z[l] = g[2];
      dist2[l] = g[3];
      ri[l] = rad[i[l]];
      rj[l] = rad[j[l]];
      mi[l] = mass[i[l]];
      mj[l] = mass[j[l]];
      set(vi, l, v[i[l]]);
      set(vj, l, v[j[l]]);
      set(wi, l, w[i[l]]);
      set(wj, l, w[j[l]]);
      set(fs_old, l, st[q[l]].shear.fs);
      set(n_old, l, st[q[l]].shear.n);
      const hertz::Constants& m = cst[static_cast<std::size_t>(mat[i[l]]) * nm + mat[j[l]]];
      fn_coef[l] = m.fn_coef;
      ks_coef[l] = m.ks_coef;
      cn_coef[l] = m.cn_coef;
      cs_coef[l] = m.cs_coef;
      friction[l] = m.friction;
    }
    const vd rs = ri + rj;
    const vd dist = vsqrt(dist2);
    const V3<vd> n = d * (splat<vd>(1.0) / dist);
    const vd overlap = rs - dist;
    const vd li = ri - splat<vd>(0.5) * overlap, lj = rj - splat<vd>(0.5) * overlap;
    const vd r_eff = ri * rj / rs;
    const vd m_eff = mi * mj / (mi + mj);
    const V3<vd> v_rel = (vj - vi) - cross(lj * wj + li * wi, n);
    const vd twist = splat<vd>(0.5) * dot(wi + wj, n) * vdt;

    // hertz::force()
    const vd a = vsqrt(r_eff * overlap);
    const vd fn_el = fn_coef * a * overlap;
    const vd ks = ks_coef * a;
    const vd sqrt_ma = vsqrt(m_eff * a);
    const vd vn = dot(v_rel, n);
    const V3<vd> vt = v_rel - vn * n;
    const vd cn = cn_coef * sqrt_ma;
    vd fn = fn_el - cn * vn;
    fn = fn < splat<vd>(0.0) ? splat<vd>(0.0) : fn;
    vd damping = -(fn - fn_el) * vn * vdt;

    // rotate_with_contact_plane(fs_old, n_old, n, twist), where fs_old != 0
    V3<vd> fs_rotated;
    {
      const vd cc = dot(n_old, n);
      const V3<vd> kk = cross(n_old, n);
      const V3<vd> kv = cross(kk, fs_old);
      const V3<vd> tilted = fs_old + kv + cross(kk, kv) * (splat<vd>(1.0) / (splat<vd>(1.0) + cc));
      V3<vd> r = select(cc > splat<vd>(-0.5), tilted, fs_old);
      const V3<vd> t = cross(n, r);
      const vd mag0 = dot(r, r);
      const V3<vd> r2 = r + twist * t;
      const vd mag1 = dot(r2, r2);
      const auto pos = mag1 > splat<vd>(0.0);
      const V3<vd> r3 = r2 * vsqrt((pos ? mag0 : splat<vd>(1.0)) / (pos ? mag1 : splat<vd>(1.0)));
      r = select(twist != splat<vd>(0.0), select(pos, r3, r2), r);
      r = r - dot(r, n) * n;
      fs_rotated = select(dot(fs_old, fs_old) > splat<vd>(0.0), r, fs_old);
    }
    V3<vd> fs = fs_rotated - (ks * vdt) * vt;
    const vd cs = cs_coef * sqrt_ma;
    V3<vd> ft = fs - cs * vt;
    const vd limit = friction * fn;
    const vd ft2 = dot(ft, ft);
    const auto slip = ft2 > limit * limit;
    vd friction_loss = splat<vd>(0.0);
    bool any_slip = false;
    for (int l = 0; l < valid; ++l)
      any_slip = any_slip || slip[l];
    if (any_slip) {
      const auto nonzero = ft2 > splat<vd>(0.0);
      const vd s = nonzero ? limit / vsqrt(nonzero ? ft2 : splat<vd>(1.0)) : splat<vd>(0.0);
      const V3<vd> ft_slip = ft * s;
      const auto stiff = ks > splat<vd>(0.0);
      const vd ks_safe = stiff ? ks : splat<vd>(1.0);
      const vd es_old =
          stiff ? splat<vd>(0.5) * dot(fs_rotated, fs_rotated) / ks_safe : splat<vd>(0.0);
      const vd es_new = stiff ? splat<vd>(0.5) * dot(ft_slip, ft_slip) / ks_safe : splat<vd>(0.0);
      const vd loss = -dot(ft_slip, vt) * vdt - (es_new - es_old);
      friction_loss = slip ? loss : splat<vd>(0.0);
      ft = select(slip, ft_slip, ft);
      fs = select(slip, ft_slip, fs);
    }
    damping = slip ? damping : damping + cs * dot(vt, vt) * vdt;

    const V3<vd> force = fn * n + ft;
    const V3<vd> nf = cross(n, force);
    const V3<vd> ti = -li * nf, tj = -lj * nf;
    for (int l = 0; l < valid; ++l) {
      ShearHistory& h = st[q[l]].shear;
      h.fs = lane(fs, l);
      h.n = lane(n, l);
      o[q[l]] = {lane(force, l), lane(ti, l), lane(tj, l)};
      local.damping += damping[l];
      local.friction += friction_loss[l];
    }
  }
  partial[c] = local;
}

// The touching pairs of a chunk with their branch vector (x, y, z) and
// |d|^2 from the first pass, per thread.
struct Scratch {
  std::vector<std::uint32_t> touch = std::vector<std::uint32_t>(kPairChunk);
  std::vector<double> geo = std::vector<double>(4 * kPairChunk);
};

void run_sse2(const KernelArgs& A) {
#pragma omp parallel
  {
    Scratch s;
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < A.nchunks; ++c)
      chunk_work<v2d>(A, c, s.touch.data(), s.geo.data());
  }
}

__attribute__((target("avx2"))) void run_avx2(const KernelArgs& A) {
#pragma omp parallel
  {
    Scratch s;
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < A.nchunks; ++c)
      chunk_work<v4d>(A, c, s.touch.data(), s.geo.data());
  }
}

} // namespace

void HertzMindlinLaw::compute(const Particles& p, const Domain& domain,
                              const MaterialTable& materials, PairList& pairs, double dt,
                              std::span<PairOutput> out, EnergyTally& dissipated) {
  // The pair loop of for_each_pair (pair_interaction.h) written out for the
  // law every run uses, with the same chunks (so the same energy sums) and the
  // kinematics of touching_pair(). Term by term this is hertz::force(); a
  // change of the law goes there and here.
  const std::size_t nm = materials.size();
  std::vector<hertz::Constants> constants(nm * nm);
  for (std::size_t a = 0; a < nm; ++a)
    for (std::size_t b = 0; b < nm; ++b)
      constants[a * nm + b] = hertz::Constants(
          materials.pair(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b)));

  const std::size_t np = pairs.size();
  const std::size_t nchunks = (np + kPairChunk - 1) / kPairChunk;
  partial_.assign(nchunks, EnergyTally{});
  const KernelArgs args{p.x.data(),
                        p.v.data(),
                        p.w.data(),
                        p.radius.data(),
                        p.mass.data(),
                        p.material.data(),
                        pairs.i.data(),
                        pairs.j.data(),
                        pairs.state.data(),
                        out.data(),
                        constants.data(),
                        nm,
                        np,
                        nchunks,
                        dt,
                        partial_.data(),
                        Image(domain)};
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2)
    run_avx2(args);
  else
    run_sse2(args);
  for (std::size_t c = 0; c < nchunks; ++c)
    dissipated += partial_[c];
}

double HertzMindlinLaw::strain_energy(const Particles& p, const Domain& domain,
                                      const MaterialTable& materials, const PairList& pairs) const {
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
