// Lanes of contacts for the vectorised Hertz–Mindlin law: the vector helpers
// and hertz::force() on W = lanes contacts at once, included (by
// hertz_mindlin_kernel.inc and boundary_kernel.inc) inside a namespace that
// defines `vd` (the vector of doubles) and `vsqrt`. Each lane does exactly the
// IEEE operations of the scalar hertz::force() in the same order (no FMA), so a
// contact gets the same bits whichever lane, batch, instruction set or thread
// computes it. Term by term this is hertz::force(); a change of the law goes
// there and here.

constexpr int lanes = sizeof(vd) / sizeof(double);

inline vd splat(double a) {
  vd r;
  for (int l = 0; l < lanes; ++l)
    r[l] = a;
  return r;
}

// A lane mask: all bits set where a comparison holds.
using vm = decltype(vd{} < vd{});

struct V3 {
  vd x, y, z;
};
inline V3 operator-(const V3& a) {
  return {-a.x, -a.y, -a.z};
}
inline V3 operator+(const V3& a, const V3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator-(const V3& a, const V3& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3 operator*(vd s, const V3& a) {
  return {s * a.x, s * a.y, s * a.z};
}
inline V3 operator*(const V3& a, vd s) {
  return {a.x * s, a.y * s, a.z * s};
}
inline V3 operator/(const V3& a, vd s) {
  return {a.x / s, a.y / s, a.z / s};
}
inline vd dot(const V3& a, const V3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3 select(vm m, const V3& a, const V3& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}
// The vector {f(0), f(1), ...}.
template <class F>
inline vd gather(F&& f) {
  if constexpr (lanes == 2)
    return vd{f(0), f(1)};
  else if constexpr (lanes == 4)
    return vd{f(0), f(1), f(2), f(3)};
  else
    return vd{f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7)};
}
template <class F>
inline V3 gather3(F&& f) {
  return {gather([&](int l) { return f(l).x; }), gather([&](int l) { return f(l).y; }),
          gather([&](int l) { return f(l).z; })};
}
// The vector at p (unaligned).
inline vd load(const double* p) {
  vd r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
inline Vec3 lane(const V3& a, int l) {
  return {a.x[l], a.y[l], a.z[l]};
}

// hertz::force() on the lanes: the kinematics (hertz::ContactKinematics, with
// the twist angle twist_rate dt), the stored shear history and the pair's
// constants in, the force and the new history out.
struct LaneContact {
  V3 n;
  vd overlap, r_eff, m_eff;
  V3 v_rel;
  vd twist;
  V3 fs_old, n_old;
  vd ks_old;
  vd fn_coef, ks_coef, cn_coef, cs_coef, friction;
};
struct LaneResult {
  V3 force, fs;
  vd ks, damping, friction_loss;
};

// hertz::rotate_with_contact_plane() on the lanes, operation for operation.
__attribute__((always_inline)) inline V3 lane_rotate(const V3& v, const V3& n_old, const V3& n_new,
                                                     vd twist) {
  const vd cc = dot(n_old, n_new);
  const V3 kk = cross(n_old, n_new);
  const V3 kv = cross(kk, v);
  const V3 tilted = v + kv + cross(kk, kv) * (splat(1.0) / (splat(1.0) + cc));
  V3 r = select(cc > splat(-0.5), tilted, v);
  const V3 t = cross(n_new, r);
  const vd mag0 = dot(r, r);
  const V3 r2 = r + twist * t;
  const vd mag1 = dot(r2, r2);
  const auto pos = mag1 > splat(0.0);
  const V3 r3 = r2 * vsqrt((pos ? mag0 : splat(1.0)) / (pos ? mag1 : splat(1.0)));
  r = select(twist != splat(0.0), select(pos, r3, r2), r);
  return r - dot(r, n_new) * n_new;
}

// `valid`: the lanes that hold a contact (the others repeat one and are not
// stored); only they decide whether the slip branch runs. `may_slip`: the
// lanes whose contact may slip (hertz::force()'s slip_allowed); a lane held in
// stick takes the stick branch whatever its force.
__attribute__((always_inline)) inline LaneResult
lane_force(const LaneContact& c, vd vdt, int valid, vm may_slip = splat(0.0) == splat(0.0)) {
  const V3& n = c.n;
  const vd overlap = c.overlap, r_eff = c.r_eff, m_eff = c.m_eff, twist = c.twist;
  const V3& v_rel = c.v_rel;
  const V3& fs_old = c.fs_old;
  const V3& n_old = c.n_old;
  const vd ks_old = c.ks_old;
  const vd fn_coef = c.fn_coef, ks_coef = c.ks_coef, cn_coef = c.cn_coef, cs_coef = c.cs_coef,
           friction = c.friction;
  const vd a = vsqrt(r_eff * overlap);
  const vd fn_el = fn_coef * a * overlap;
  const vd ks = ks_coef * a;
  const vd sqrt_ma = vsqrt(m_eff * a);
  const vd vn = dot(v_rel, n);
  const V3 vt = v_rel - vn * n;
  const vd cn = cn_coef * sqrt_ma;
  vd fn = fn_el - cn * vn;
  fn = fn < splat(0.0) ? splat(0.0) : fn;
  vd damping = -(fn - fn_el) * vn * vdt;

  const V3 fs_rotated =
      select(dot(fs_old, fs_old) > splat(0.0), lane_rotate(fs_old, n_old, n, twist), fs_old);
  V3 fs = fs_rotated - (ks * vdt) * vt;
  const vd cs = cs_coef * sqrt_ma;
  V3 ft = fs - cs * vt;
  const vd limit = friction * fn;
  const vd ft2 = dot(ft, ft);
  const vm slip = (ft2 > limit * limit) & may_slip;
  // As hertz::force(): the stored force's energy with the stiffness it was
  // stored with, booked in stick and in slip.
  const auto stiff_old = ks_old > splat(0.0);
  const vd es_old =
      stiff_old ? splat(0.5) * dot(fs_rotated, fs_rotated) / (stiff_old ? ks_old : splat(1.0))
                : splat(0.0);
  const auto stiff = ks > splat(0.0);
  const vd ks_safe = stiff ? ks : splat(1.0);
  const vd es_stick = stiff ? splat(0.5) * dot(fs, fs) / ks_safe : splat(0.0);
  vd friction_loss = splat(-0.5) * dot(fs_rotated + fs, vt) * vdt - (es_stick - es_old);
  bool any_slip = false;
  for (int l = 0; l < valid; ++l)
    any_slip = any_slip || slip[l];
  if (any_slip) {
    const auto nonzero = ft2 > splat(0.0);
    const vd s = nonzero ? limit / vsqrt(nonzero ? ft2 : splat(1.0)) : splat(0.0);
    const V3 ft_slip = ft * s;
    const vd es_new = stiff ? splat(0.5) * dot(ft_slip, ft_slip) / ks_safe : splat(0.0);
    const vd loss = splat(-0.5) * dot(fs_rotated + ft_slip, vt) * vdt - (es_new - es_old);
    friction_loss = slip ? loss : friction_loss;
    ft = select(slip, ft_slip, ft);
    fs = select(slip, ft_slip, fs);
  }
  damping = slip ? damping : damping + cs * dot(vt, vt) * vdt;

  const V3 force = fn * n + ft;
  return {force, fs, ks, damping, friction_loss};
}
