// The scalar kernel of BondedHertzMindlinLaw over its bonded (and, with
// effects, claimed) pairs, written once for both instantiations:
// bonded_law.cc compiles it without the effects' hooks, bonded_law_effects.cc
// with them.

#include "dem/bonded_law.h"
#include "dem/effects/pair_hooks.h"
#include "dem/parallel.h"

#include <algorithm>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace cemdem {

namespace {
int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}
int thread_id() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

// The bond of pair g, intact at the step's start, carried over the step:
// true while it holds, its force and torques then in o; a failure is noted
// in this thread's `failures` and unlinks the bond from the pair.
__attribute__((always_inline)) inline bool
step_bond(const Particles& p, const PairGeometry& g, PairState& s, Bond& b, double dt,
          const PairState* state0, std::vector<std::vector<BondFailure>>& failures, PairOutput& o) {
  // The bond's frame is a -> b by global id; the pair's is i -> j.
  const bool a_is_i = p.id[g.i] == b.gid_a;
  const std::uint32_t ia = a_is_i ? g.i : g.j, ib = a_is_i ? g.j : g.i;
  // Geometry at the end of the step (the plane the bond is carried
  // into) and at its middle, x - v dt/2: the contact-point velocity
  // is evaluated there, so that the displacement increment is the
  // midpoint rule over the step and a rigid rotation of the pair
  // loads the bond only at third order in the step's angle.
  const Vec3 d_end = a_is_i ? g.d : -g.d;
  const Vec3 dv = p.v[ib] - p.v[ia];
  const Vec3 d_mid = d_end - (0.5 * dt) * dv;
  const double dist_mid = std::sqrt(norm2(d_mid));
  const Vec3 n_mid = d_mid / dist_mid;
  const double ra = p.radius[ia], rb = p.radius[ib];
  const double half_gap_mid = 0.5 * (dist_mid - ra - rb);
  BondKinematics k;
  k.n = d_end / std::sqrt(g.dist2);
  k.n_mid = n_mid;
  k.v_rel = dv + cross(p.w[ib], -(rb + half_gap_mid) * n_mid) -
            cross(p.w[ia], (ra + half_gap_mid) * n_mid);
  k.spin_rel = p.w[ib] - p.w[ia];
  k.twist_rate = 0.5 * dot(p.w[ia] + p.w[ib], n_mid);
  // Branches at the end of the step, for the torques.
  const double half_gap = 0.5 * (std::sqrt(g.dist2) - ra - rb);
  const Vec3 br_a = (ra + half_gap) * k.n;  // contact point - centre a
  const Vec3 br_b = -(rb + half_gap) * k.n; // contact point - centre b
  BondStresses sg;
  const double fn0 = b.fn, mt0 = b.mt;
  const Vec3 fs0 = b.fs, mb0 = b.mb, n0 = b.n;
  const BondState now = parallel_bond::update(b, k, dt, sg);
  if (now == BondState::intact) {
    const Vec3 f = parallel_bond::force_on_b(b);
    const Vec3 m = parallel_bond::moment_on_b(b);
    const Vec3 ta = cross(br_a, -f) - m;
    const Vec3 tb = cross(br_b, f) + m;
    o = a_is_i ? PairOutput{f, ta, tb} : PairOutput{-f, tb, ta};
    return true;
  }
  // The bond as it was at the step's start, for its event.
  Bond start = b;
  start.fn = fn0;
  start.fs = fs0;
  start.mt = mt0;
  start.mb = mb0;
  start.n = n0;
  failures[static_cast<std::size_t>(thread_id())].push_back(
      {static_cast<std::size_t>(&s - state0), static_cast<std::uint32_t>(s.bond), start, k.v_rel,
       k.spin_rel, p.x[ia] + br_a, sg, now});
  b.state = now;
  s.bond = -1;
  return false;
}
} // namespace

template <bool kEffects>
void BondedHertzMindlinLaw::compute_scalar(const Particles& p, const Domain& domain,
                                           const MaterialTable& materials, PairList& pairs,
                                           double dt, std::span<PairOutput> out,
                                           EnergyTally& dissipated) {
  failures_.resize(static_cast<std::size_t>(max_threads()));
  Bond* const bonds = bonds_.data();
  const PairState* const state0 = pairs.state.data();
  auto& failures = failures_;
  if constexpr (kEffects) {
    new_records_.resize(static_cast<std::size_t>(max_threads()));
    for (auto& s : new_records_)
      s.clear();
  }
  const effects::PairHooks hooks{effects_.get(), records_.data(), new_records_};

  const auto pair_step = [&](const PairGeometry& g, PairState& s, EnergyTally& e) -> PairOutput {
    PairOutput o{};
    bool bonded = false;
    [[maybe_unused]] const bool had_bond = s.bond >= 0;
    if (s.bond >= 0 && bonds[s.bond].intact())
      bonded = step_bond(p, g, s, bonds[s.bond], dt, state0, failures, o);
    PairContact c;
    if (!touching_pair(p, g, c)) {
      // A contact held in stick can open with shear force
      // stored (no Coulomb limit brought it down with the
      // normal force); it lets go of that force, a slip at
      // the zero limit of an open contact: friction's.
      if (s.shear.ks > 0)
        e.friction += 0.5 * norm2(s.shear.fs) / s.shear.ks;
      s.shear = {};
      if constexpr (kEffects)
        hooks.apart(s, had_bond && !bonded, static_cast<std::size_t>(&s - state0), thread_id(), e);
      return o;
    }
    if constexpr (kEffects) {
      hooks.contact(p, g, c, materials.pair(p.material[g.i], p.material[g.j]), dt, s, bonded,
                    had_bond, static_cast<std::size_t>(&s - state0), thread_id(), o, e);
      return o;
    }
    // No slip while the bond is intact (reference paper §3).
    const ContactResult r =
        hertz::force(c.kin, materials.pair(p.material[g.i], p.material[g.j]), dt, s.shear, !bonded);
    e.damping += r.dissipated_damping;
    e.friction += r.dissipated_friction;
    o.force += r.force;
    o.torque_i += cross(c.branch_i, -r.force);
    o.torque_j += cross(c.branch_j, r.force);
    return o;
  };
  for_each_pair_of(p, domain, pairs, bonded_, out, dissipated, pair_step);

  take_failures(domain, dt);
  if constexpr (kEffects)
    add_new_records(pairs);
}

} // namespace cemdem
