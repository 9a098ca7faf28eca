#pragma once
// The force loop's side of the optional effects: what the scalar kernel of
// BondedHertzMindlinLaw does for a pair the active effects claim (bonded_law.h
// has the design). Each pair is computed by one thread and owns its record, so
// the kernel writes records without races; a pair without a record that needs
// one gets it after the loop, in pair order (new records go to the calling
// thread's list with the pair's index).

#include "dem/bonded_law.h"
#include "dem/effects/registry.h"
#include "dem/hertz_mindlin.h"
#include "dem/hertz_mindlin_law.h"

#include <utility>
#include <vector>

namespace cemdem::effects {

using NewRecords = std::vector<std::vector<std::pair<std::size_t, PairEffectRecord>>>;

struct PairHooks {
  const ActiveEffects* fx;
  PairEffectRecord* records;
  NewRecords& fresh;

  PairEffectRecord* record(const PairState& s) const {
    return s.effect >= 0 ? &records[s.effect] : nullptr;
  }

  // Keeps that the pair carried a bond, once the bond broke (`broke`).
  void mark_cemented(PairEffectRecord* r, PairEffectRecord& made, bool& make) const {
    if (r)
      r->cemented = 1;
    else {
      made.cemented = 1;
      make = true;
    }
  }

  // A claimed pair apart: its moment goes, a slip at the zero limit of an
  // open contact, booked like the shear force's (friction).
  void apart(PairState& s, bool broke, std::size_t q, int thread, EnergyTally& e) const {
    PairEffectRecord* r = record(s);
    if (r) {
      if (r->moment.k > 0)
        e.friction += 0.5 * norm2(r->moment.m) / r->moment.k;
      r->moment = {};
    }
    PairEffectRecord made;
    bool make = false;
    if (broke)
      mark_cemented(r, made, make);
    if (make)
      fresh[static_cast<std::size_t>(thread)].push_back({q, made});
  }

  // A claimed pair in contact: Hertz–Mindlin with the effects' friction, and
  // the effects' moment; adds to `o` (force on j, torques) and `e`.
  void contact(const Particles& p, const PairGeometry& g, const PairContact& c,
               const PairMaterial& m, double dt, PairState& s, bool bonded, bool had_bond,
               std::size_t q, int thread, PairOutput& o, EnergyTally& e) const {
    PairEffectRecord* r = record(s);
    const bool a_is_i = p.id[g.i] < p.id[g.j];
    ContactSite site;
    site.material = &m;
    site.n = a_is_i ? c.kin.n : -c.kin.n;
    site.spin_a = p.w[a_is_i ? g.i : g.j];
    site.spin_b = p.w[a_is_i ? g.j : g.i];
    site.twist_rate = a_is_i ? c.kin.twist_rate : -c.kin.twist_rate;
    site.r_eff = c.kin.r_eff;
    site.overlap = c.kin.overlap;
    site.dt = dt;
    site.bonded = bonded;
    site.cemented = had_bond || (r && r->cemented);

    hertz::Constants hc(m);
    hc.friction = fx->contact_friction(site, hc.friction);
    const ContactResult res = hertz::force(c.kin, hc, dt, s.shear, !bonded);
    e.damping += res.dissipated_damping;
    e.friction += res.dissipated_friction;
    o.force += res.force;
    o.torque_i += cross(c.branch_i, -res.force);
    o.torque_j += cross(c.branch_j, res.force);

    PairEffectRecord made;
    bool make = false;
    if (const Effect* me = fx->moment_effect()) {
      site.normal_force = res.normal_force;
      site.shear_stiffness = s.shear.ks;
      MomentHistory h = r ? r->moment : MomentHistory{};
      double dissipated = 0;
      if (me->contact_moment(site, h, dissipated)) {
        e.friction += dissipated;
        const Vec3 m_i = a_is_i ? h.m : -h.m;
        o.torque_i += m_i;
        o.torque_j -= m_i;
        if (r)
          r->moment = h;
        else if (norm2(h.m) > 0) {
          made.moment = h;
          make = true;
        }
      }
    }
    if (had_bond && !bonded)
      mark_cemented(r, made, make);
    if (make)
      fresh[static_cast<std::size_t>(thread)].push_back({q, made});
  }
};

} // namespace cemdem::effects
