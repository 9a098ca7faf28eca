#pragma once
// The Hertz–Mindlin contact law with viscous dashpots: the one place that has
// its formulas. Sphere–sphere, sphere–wall and (later) sphere–facet contacts
// all call these functions with their own kinematics.
//
// Conventions: the normal n points from body a to body b; the force returned is
// the force on b (a receives its negative); U > 0 is the overlap; v_rel is the
// velocity of b's surface point relative to a's at the contact point.
//
// Normal: F_el = (4/3) E* sqrt(R*) U^(3/2) (secant k_n = F_el/U, tangent 1.5 k_n).
// Shear: incremental, dF_s = -k_s v_t dt with Mindlin's no-slip tangent stiffness
// k_s = 8 G* a, a = sqrt(R* U); the stored shear force is carried rigidly with the
// contact plane (tilt: the rotation taking the old normal to the new one; twist:
// the mean spin of the two bodies about the normal), then bounded by mu F_n.
// Dashpots: c = 2 beta sqrt(m* k_tangent). Because k_tangent ~ U^(1/2), this is
// Tsuji's damping and the restitution coefficient depends on beta alone, not on
// the impact speed (restitution.h maps one to the other).
// The total normal force is clamped at zero: a contact never pulls.

#include "dem/material.h"
#include "dem/vec3.h"

#include <cmath>

namespace cemdem {

struct ContactKinematics {
  Vec3 n;                // unit normal from a to b
  double overlap = 0;    // U [m], > 0 in contact
  double r_eff = 0;      // R* = RaRb/(Ra+Rb); Ra against a wall [m]
  double m_eff = 0;      // m* = mamb/(ma+mb); ma against a wall [kg]
  Vec3 v_rel;            // relative surface velocity at the contact point [m/s]
  double twist_rate = 0; // mean spin of the bodies about n [rad/s]
};

// State a contact carries from step to step.
struct ShearHistory {
  Vec3 fs;       // elastic shear force on b [N]
  Vec3 n;        // the normal fs was last aligned with (zero before the first step)
  double ks = 0; // shear stiffness fs was stored with: its energy is 0.5 |fs|^2 / ks [N/m]
};

struct ContactResult {
  Vec3 force;                     // total force on b [N]
  double normal_force = 0;        // total normal force, >= 0 [N]
  double dissipated_damping = 0;  // energy taken by the dashpots this step [J]
  double dissipated_friction = 0; // energy taken by Coulomb slip this step [J]
  bool sliding = false;
};

namespace hertz {

inline double contact_radius(double r_eff, double overlap) {
  return std::sqrt(r_eff * overlap);
}

// Elastic normal force (4/3) E* sqrt(R*) U^(3/2) [N].
inline double normal_force(const PairMaterial& m, double r_eff, double overlap) {
  return 4.0 / 3.0 * m.e_star * contact_radius(r_eff, overlap) * overlap;
}
// Tangent normal stiffness dF/dU = 2 E* a = 1.5 k_n(secant) [N/m].
inline double normal_stiffness_tangent(const PairMaterial& m, double r_eff, double overlap) {
  return 2.0 * m.e_star * contact_radius(r_eff, overlap);
}
// Normal dashpot coefficient c_n = 2 beta_n sqrt(m* k_n,tangent) [N s/m].
inline double normal_damping(const PairMaterial& m, double m_eff, double kn_tangent) {
  return 2.0 * m.damping_normal * std::sqrt(m_eff * kn_tangent);
}
// Mindlin's no-slip shear stiffness 8 G* a [N/m].
inline double shear_stiffness(const PairMaterial& m, double r_eff, double overlap) {
  return 8.0 * m.g_star * contact_radius(r_eff, overlap);
}
// Elastic energy of the normal spring, (8/15) E* sqrt(R*) U^(5/2) [J].
inline double normal_energy(const PairMaterial& m, double r_eff, double overlap) {
  return 0.4 * normal_force(m, r_eff, overlap) * overlap;
}
inline double shear_energy(const PairMaterial& m, double r_eff, double overlap, const Vec3& fs) {
  const double ks = shear_stiffness(m, r_eff, overlap);
  return ks > 0 ? 0.5 * norm2(fs) / ks : 0.0;
}

// Carries a vector lying in the old contact plane into the new one: the
// smallest rotation taking n_old to n_new, then the twist about n_new by the
// angle `twist` [rad]. Magnitude is preserved exactly.
inline Vec3 rotate_with_contact_plane(const Vec3& v, const Vec3& n_old, const Vec3& n_new,
                                      double twist) {
  Vec3 r = v;
  const double c = dot(n_old, n_new);
  if (c > -0.5) {
    // Rodrigues with k = n_old x n_new: R v = v + k x v + k x (k x v) / (1 + c).
    const Vec3 k = cross(n_old, n_new);
    const Vec3 kv = cross(k, v);
    r = v + kv + cross(k, kv) * (1.0 / (1.0 + c));
  }
  if (twist != 0.0) {
    const Vec3 t = cross(n_new, r);
    const double m0 = norm2(r);
    r += twist * t;
    const double m1 = norm2(r);
    if (m1 > 0)
      r *= std::sqrt(m0 / m1);
  }
  // Round-off leaves a normal component; the shear force must lie in the plane.
  return r - dot(r, n_new) * n_new;
}

// The constants of a material pair in the form the per-contact code uses, so
// that a force loop derives them once per pair of materials, not per contact.
struct Constants {
  double fn_coef = 0; // (4/3) E*: F_el = fn_coef a U
  double kn_coef = 0; // 2 E*: tangent normal stiffness kn_coef a
  double ks_coef = 0; // 8 G*: shear stiffness ks_coef a
  double cn_coef = 0; // 2 beta_n sqrt(2 E*): c_n = cn_coef sqrt(m* a) = 2 beta_n sqrt(m* k_t)
  double cs_coef = 0; // 2 beta_s sqrt(8 G*): c_s = cs_coef sqrt(m* a) = 2 beta_s sqrt(m* k_s)
  double friction = 0;

  Constants() = default;
  explicit Constants(const PairMaterial& m)
      : fn_coef(4.0 / 3.0 * m.e_star), kn_coef(2.0 * m.e_star), ks_coef(8.0 * m.g_star),
        cn_coef(2.0 * m.damping_normal * std::sqrt(2.0 * m.e_star)),
        cs_coef(2.0 * m.damping_shear * std::sqrt(8.0 * m.g_star)), friction(m.friction) {}
};

// One step of the contact law. `slip_allowed = false` holds the contact in
// stick (a bonded contact: no slip while the cement is intact).
inline ContactResult force(const ContactKinematics& k, const Constants& m, double dt,
                           ShearHistory& h, bool slip_allowed = true) {
  ContactResult out;
  const Vec3& n = k.n;
  const double a = contact_radius(k.r_eff, k.overlap);
  const double fn_el = m.fn_coef * a * k.overlap;
  const double ks = m.ks_coef * a;
  // sqrt(m* a) serves both dashpots: c = 2 beta sqrt(m* k) with k = coef * a.
  const double sqrt_ma = std::sqrt(k.m_eff * a);

  const double vn = dot(k.v_rel, n); // > 0: separating
  const Vec3 vt = k.v_rel - vn * n;

  // Normal: elastic + dashpot, never attractive.
  const double cn = m.cn_coef * sqrt_ma;
  double fn = fn_el - cn * vn;
  if (fn < 0)
    fn = 0;
  out.dissipated_damping = -(fn - fn_el) * vn * dt;

  // Shear: rotate the stored force with the contact, add the increment.
  Vec3 fs = h.fs;
  if (norm2(fs) > 0)
    fs = rotate_with_contact_plane(fs, h.n, n, k.twist_rate * dt);
  const Vec3 fs_rotated = fs;
  fs -= (ks * dt) * vt;
  const double cs = m.cs_coef * sqrt_ma;
  Vec3 ft = fs - cs * vt;

  const double limit = m.friction * fn;
  const double ft2 = norm2(ft);
  if (slip_allowed && ft2 > limit * limit) {
    // Gross slip: the tangential force sits on the Coulomb limit, the dashpot
    // is spent in the slip, the stored elastic force is the limit itself.
    const double s = ft2 > 0 ? limit / std::sqrt(ft2) : 0.0;
    ft *= s;
    // The energy stored last step, with last step's stiffness (with the current
    // one the change of k_s with the overlap would go unbooked).
    const double es_old = h.ks > 0 ? 0.5 * norm2(fs_rotated) / h.ks : 0.0;
    const double es_new = ks > 0 ? 0.5 * norm2(ft) / ks : 0.0;
    out.dissipated_friction = -0.5 * dot(fs_rotated + ft, vt) * dt - (es_new - es_old);
    fs = ft;
    out.sliding = true;
  } else {
    out.dissipated_damping += cs * norm2(vt) * dt;
    // In stick the incremental spring is not conservative either (k_s varies
    // with the overlap): book its work minus its change of energy, so that
    // the balance closes. The work is the step's mean force (the last step's
    // and this one's) on its displacement, as velocity Verlet does it; with
    // this step's force alone a spring of constant stiffness would book
    // k_s |v_t dt|^2 / 2 every step that it never dissipated.
    const double es_old = h.ks > 0 ? 0.5 * norm2(fs_rotated) / h.ks : 0.0;
    const double es_new = ks > 0 ? 0.5 * norm2(fs) / ks : 0.0;
    out.dissipated_friction = -0.5 * dot(fs_rotated + fs, vt) * dt - (es_new - es_old);
  }

  h.fs = fs;
  h.n = n;
  h.ks = ks;
  out.normal_force = fn;
  out.force = fn * n + ft;
  return out;
}

inline ContactResult force(const ContactKinematics& k, const PairMaterial& m, double dt,
                           ShearHistory& h, bool slip_allowed = true) {
  return force(k, Constants(m), dt, h, slip_allowed);
}

} // namespace hertz
} // namespace cemdem
