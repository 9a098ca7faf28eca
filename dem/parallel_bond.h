#pragma once
// The parallel bond of Potyondy & Cundall (2004), "A bonded-particle model for
// rock", Int. J. Rock Mech. Min. Sci. 41:1329, §2.2 (their eqs. 4-10): the one
// place that has its formulas. The law (bonded_law.h) calls them per pair.
//
// Geometry. A bond is a disk of cement of radius R̄ centred on the contact
// point between two spheres a and b, normal to the line of centres:
//   Ā = πR̄², Ī = πR̄⁴/4, J̄ = πR̄⁴/2.
// The contact point is x_a + (R_a + g/2) n with g the surface gap (g < 0 when
// the spheres overlap): the middle of the gap, or the middle of the overlap,
// the point the Hertz–Mindlin contact also uses.
//
// Frame and signs. Every bond has its own orientation, a -> b by global id
// (gid_a, gid_b), independent of the local pair order i < j of the pair list
// (which changes when particles are re-sorted). n is the unit normal from the
// centre of a to the centre of b. All stored quantities act on b; a receives
// the opposite:
//   F̄n  scalar normal force, > 0 compression (pushes b along +n), < 0 tension;
//   F̄s  shear force on b, a vector in the contact plane;
//   M̄t  twisting moment on b about n (scalar: the moment vector is M̄t n);
//   M̄b  bending moment on b, a vector in the contact plane.
// The force on b is F̄n n + F̄s and the moment (pure couple) on b is M̄t n + M̄b;
// a receives -(F̄n n + F̄s) and -(M̄t n + M̄b). Each body additionally gets the
// torque of the force about its centre: branch × force.
//
// Increments per step (PC2004 eq. 6-7). With v_rel the velocity of b's material
// point at the contact point relative to a's and ω_b - ω_a the relative spin,
// both at the middle of the step (the law evaluates the contact point at the
// mid-step positions x - v dt/2, with the half-step velocities of the
// integrator; n below is the mid-step normal),
//   ΔUn = -(v_rel·n) dt          (> 0: approach)
//   ΔUs = (v_rel - (v_rel·n) n) dt
//   Δθ  = (ω_b - ω_a) dt,  Δθn = (Δθ·n),  Δθs = Δθ - Δθn n
//   ΔF̄n = k̄n Ā ΔUn,   ΔF̄s = -k̄s Ā ΔUs,   ΔM̄t = -k̄s J̄ Δθn,   ΔM̄b = -k̄n Ī Δθs.
// Before the increments, the stored F̄s and M̄b are carried rigidly with the
// contact plane exactly like the Hertz–Mindlin shear force (tilt: the smallest
// rotation of the old normal onto the new one; twist: the mean spin of the two
// bodies about n times dt; hertz::rotate_with_contact_plane), so that a rigid
// rotation of the pair changes neither their magnitude nor their direction
// relative to the pair (objectivity). F̄n and M̄t are scalars along n and turn
// with n by construction. A new bond carries no force or moment whatever the
// gap or overlap at which it is installed (stress-free at creation).
//
// Failure (PC2004 eq. 9-10), tension positive in σ:
//   σ = -F̄n/Ā + β̄ |M̄b| R̄/Ī    (F̄n < 0 is tension, so -F̄n/Ā > 0 in tension)
//   τ = |F̄s|/Ā + β̄ |M̄t| R̄/J̄
// with β̄ ∈ [0, 1] the moment-contribution factor of PFC 5's linear parallel
// bond (pb_mcf; Itasca, PFC 5.0 documentation, "Linear Parallel Bond Model").
// PC2004 and PFC 4 have no such factor: β̄ = 1, the default. β̄ < 1 lets the
// moments load the bond's stiffness fully but count only in part towards its
// failure, a reading of a paper that quotes strengths without saying which.
// The bond breaks in tension ("normal") when σ >= σ̄c, otherwise in shear when
// τ >= τ̄c (tension is checked first, as in PFC). The check is made after the
// increments of the step; a bond that breaks contributes nothing to that step,
// and from then on the pair is an unbonded Hertz–Mindlin contact.
//
// Stiffness per unit area. k̄n, k̄s are in Pa/m (force per unit area per unit
// displacement), PFC's convention: the translational stiffness of a bond is
// k̄ Ā [N/m] and so grows with the bond area; k̄n Ī and k̄s J̄ [N m/rad] are the
// rotational ones. Table 1 of the reference study prints 5e8 (normal) and 1e9
// (shear) "N/m". Two readings (bond_installation.h, 'stiffness unit'):
//  - per area (default): k̄n = 5e8, k̄s = 1e9 Pa/m, PFC's input. With the 5 %
//    bond radius R̄ ≈ 0.045 m (Ā ≈ 6.3e-3 m²) a bond then has K = k̄Ā ≈ 3.2e6
//    (normal) and 6.3e6 N/m (shear);
//  - per bond: K = 5e8 and 1e9 N/m, k̄ = K / (π R̄_ref²) with R̄_ref the one
//    bond radius of the specimen, or λ D50/2 for R̄ = λ min(Ra, Rb).
// Estimate that decides between them: at 100 kPa a D50 = 0.205 m packing
// (CN ≈ 5.3, solid fraction 0.6) has mean contact force f ≈ p π D50²/(CN φ)
// ≈ 4 kN, Hertz overlap ≈ 2.2e-4 m, contact stiffness k_n ≈ 2E*a ≈ 2.8e7 and
// k_s = 8G*a ≈ 2.3e7 N/m. Per bond, the bonds would be 20-40 times stiffer
// than the contacts and Vs would grow several-fold at 5 % cement; per area
// they add ~25 % to the shear stiffness of a contact, Vs ~ +10-20 %, the order
// of the paper's +20 % (§5). Per area is therefore the default; the S-wave
// tests settle it.
//
// Contact underneath. The Hertz–Mindlin contact acts in parallel wherever the
// spheres overlap (bonded_law.h), so a bonded contact's small-strain stiffness
// is the bond's plus Hertz's.

#include "dem/hertz_mindlin.h"
#include "dem/particles.h"
#include "dem/vec3.h"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace cemdem {

enum class BondState : std::uint8_t { intact = 0, broken_normal = 1, broken_shear = 2 };

const char* to_string(BondState s);

// Section properties of a bond disk of radius r.
namespace parallel_bond {
inline double area(double r) {
  return std::numbers::pi * r * r;
}
inline double inertia(double r) {
  return 0.25 * std::numbers::pi * r * r * r * r;
}
inline double polar(double r) {
  return 0.5 * std::numbers::pi * r * r * r * r;
}
} // namespace parallel_bond

struct Bond {
  GlobalId gid_a = 0, gid_b = 0; // the bond's frame: n from a to b, quantities act on b
  double radius = 0;             // R̄ [m]
  double area = 0;               // Ā = πR̄² [m^2]
  double inertia = 0;            // Ī = πR̄⁴/4 [m^4]
  double polar = 0;              // J̄ = πR̄⁴/2 [m^4]
  double kn = 0;                 // k̄n, normal stiffness per unit area [Pa/m]
  double ks = 0;                 // k̄s, shear stiffness per unit area [Pa/m]
  double sigma_c = 0;            // σ̄c, tensile strength [Pa]
  double tau_c = 0;              // τ̄c, shear strength [Pa]
  double moment_factor = 1;      // β̄, the moments' share in σ and τ [-], in [0, 1]
  double fn = 0;                 // F̄n, > 0 compression [N]
  Vec3 fs;                       // F̄s on b [N]
  double mt = 0;                 // M̄t on b about n [N m]
  Vec3 mb;                       // M̄b on b [N m]
  Vec3 n;                        // the normal fs, mb were last aligned with (a -> b)
  BondState state = BondState::intact;
  // The bond's index in the store of a serial run of the case, which failure
  // events and outputs name it by: its own index there; a rank of a
  // distributed run holds only its own bonds (distributed/exchange.h).
  std::uint32_t serial = 0;

  bool intact() const { return state == BondState::intact; }

  // Sets R̄ and the section properties.
  void set_radius(double r) {
    radius = r;
    area = parallel_bond::area(r);
    inertia = parallel_bond::inertia(r);
    polar = parallel_bond::polar(r);
  }
};

// Kinematics of one bonded pair in one step, in the bond's frame (a -> b).
struct BondKinematics {
  Vec3 n;                // unit normal a -> b at the end of the step
  Vec3 n_mid;            // unit normal at the middle of the step (splits the increments)
  Vec3 v_rel;            // velocity of b's point at the contact point minus a's [m/s]
  Vec3 spin_rel;         // ω_b - ω_a [rad/s]
  double twist_rate = 0; // mean spin of the two bodies about n [rad/s]
};

struct BondStresses {
  double sigma = 0; // -F̄n/Ā + β̄|M̄b|R̄/Ī, tension positive [Pa]
  double tau = 0;   // |F̄s|/Ā + β̄|M̄t|R̄/J̄ [Pa]
};

namespace parallel_bond {

// Largest normal and shear stress on the rim of the bond disk (PC2004 eq. 9).
inline BondStresses stresses(const Bond& b) {
  return {-b.fn / b.area + b.moment_factor * std::sqrt(norm2(b.mb)) * b.radius / b.inertia,
          std::sqrt(norm2(b.fs)) / b.area + b.moment_factor * std::abs(b.mt) * b.radius / b.polar};
}

// Elastic energy stored in the bond [J]:
// F̄n²/(2k̄nĀ) + |F̄s|²/(2k̄sĀ) + M̄t²/(2k̄sJ̄) + |M̄b|²/(2k̄nĪ).
inline double strain_energy(const Bond& b) {
  if (!b.intact())
    return 0.0;
  return 0.5 * (b.fn * b.fn / (b.kn * b.area) + norm2(b.fs) / (b.ks * b.area) +
                b.mt * b.mt / (b.ks * b.polar) + norm2(b.mb) / (b.kn * b.inertia));
}

// One step of an intact bond: rotates the stored force and moment with the
// contact plane, adds the increments, and checks the strength. Returns the new
// state (intact, or the failure mode); `s` receives the stresses that were
// checked. A bond that fails keeps its last force and moment for the record;
// the caller applies none of them.
inline BondState update(Bond& b, const BondKinematics& k, double dt, BondStresses& s) {
  const Vec3& n = k.n;
  if (norm2(b.n) > 0) {
    const double twist = k.twist_rate * dt;
    if (norm2(b.fs) > 0)
      b.fs = hertz::rotate_with_contact_plane(b.fs, b.n, n, twist);
    if (norm2(b.mb) > 0)
      b.mb = hertz::rotate_with_contact_plane(b.mb, b.n, n, twist);
  }
  b.n = n;

  // Increments split along the mid-step normal, added in the end plane.
  const Vec3& nm = k.n_mid;
  const double vn = dot(k.v_rel, nm);
  const Vec3 vt = k.v_rel - vn * nm;
  const double wn = dot(k.spin_rel, nm);
  const Vec3 wt = k.spin_rel - wn * nm;

  b.fn -= b.kn * b.area * vn * dt; // ΔUn = -vn dt
  b.fs -= (b.ks * b.area * dt) * vt;
  b.fs -= dot(b.fs, n) * n;
  b.mt -= b.ks * b.polar * wn * dt;
  b.mb -= (b.kn * b.inertia * dt) * wt;
  b.mb -= dot(b.mb, n) * n;

  s = stresses(b);
  if (s.sigma >= b.sigma_c)
    return BondState::broken_normal;
  if (s.tau >= b.tau_c)
    return BondState::broken_shear;
  return BondState::intact;
}

// Force and moment (pure couple) the bond exerts on b; a receives the negatives.
inline Vec3 force_on_b(const Bond& b) {
  return b.fn * b.n + b.fs;
}
inline Vec3 moment_on_b(const Bond& b) {
  return b.mt * b.n + b.mb;
}

} // namespace parallel_bond
} // namespace cemdem
