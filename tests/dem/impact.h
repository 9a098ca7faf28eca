#pragma once
// A two-sphere head-on impact run through the whole Simulation loop, measured
// the way an experimenter would: contact duration from the surface gap
// (interpolated between steps), largest overlap, and restitution from the
// normal velocities before and after.

#include "support.h"

#include "dem/simulation.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

namespace cemdem::test {

struct ImpactSetup {
  Material mat_a = table1(), mat_b = table1();
  double ra = 0.1, rb = 0.1;         // [m]
  double v0 = 1.0;                   // relative approach speed [m/s]
  double steps_per_contact = 2000;   // sets the time step from Hertz's t_c ...
  double dt = 0;                     // ... unless a time step is given here [s]
  bool across_periodic_face = false; // meet through the periodic x faces of a box
  // Another pair law than the default, and its contact duration, which then
  // sets the step and the length of the run in place of Hertz's t_c [s].
  std::function<std::unique_ptr<PairInteraction>()> law;
  double contact_time = 0;
};

struct ImpactResult {
  double contact_time = 0;     // [s]
  double max_overlap = 0;      // [m]
  double restitution = 0;      // separation speed / approach speed
  double min_normal_force = 0; // smallest force pushing b away from a in contact [N]
  double dt = 0;               // [s]
  EnergyBalance energy;        // the code's balance in free flight after the impact
};

// A contact's start and end from a surface gap sampled after every step, each
// interpolated linearly between the two steps on either side of its crossing.
class ContactClock {
public:
  explicit ContactClock(double gap) : g_prev_(gap) {}
  // The gap `g` after the step from `t_prev` to `t_prev + dt`.
  void sample(double t_prev, double dt, double g) {
    if (t_start_ < 0 && g_prev_ > 0 && g <= 0)
      t_start_ = t_prev + dt * g_prev_ / (g_prev_ - g);
    if (t_start_ >= 0 && g_prev_ <= 0 && g > 0)
      t_end_ = t_prev + dt * (-g_prev_) / (g - g_prev_);
    g_prev_ = g;
  }
  bool ended() const { return t_end_ >= 0; }
  double duration() const { return t_end_ - t_start_; }

private:
  double g_prev_, t_start_ = -1, t_end_ = -1;
};

// Hertz closed forms (Johnson 1985, Sect. 11.4) with F = (4/3) E* sqrt(R*) U^(3/2).
inline double hertz_contact_time(double m_eff, double r_eff, double e_eff, double v0) {
  return 2.868 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * v0), 0.2);
}
inline double hertz_max_overlap(double m_eff, double r_eff, double e_eff, double v0) {
  return std::pow(15.0 * m_eff * v0 * v0 / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
}

inline ImpactResult head_on_impact(const ImpactSetup& s) {
  ThreadCount one_thread(1);
  const double ma = sphere_mass(s.ra, s.mat_a.density), mb = sphere_mass(s.rb, s.mat_b.density);
  const double m_eff = ma * mb / (ma + mb), r_eff = s.ra * s.rb / (s.ra + s.rb);
  const double e_eff = e_star(s.mat_a, s.mat_b);
  // The undamped duration sets the step; damping shortens the contact a little.
  const double tc =
      s.contact_time > 0 ? s.contact_time : hertz_contact_time(m_eff, r_eff, e_eff, s.v0);
  const double dt = s.dt > 0 ? s.dt : tc / s.steps_per_contact;

  Simulation sim;
  const auto a = sim.materials.add(s.mat_a);
  const auto b = sim.materials.add(s.mat_b);
  const double gap0 = 10.5 * s.v0 * dt; // first touch after ~10 steps
  // Centre of mass at rest; a moves along +x, b along -x. Across a periodic
  // face: a box of 4 (Ra + Rb) in x, with b at its low end and a at its high
  // end, so that they meet through the face.
  const double len = 4 * (s.ra + s.rb);
  Vec3 xa{0, 0, 0}, xb{s.ra + s.rb + gap0, 0, 0};
  if (s.across_periodic_face) {
    sim.domain.lo = {-1.0, -1.0, -1.0};
    sim.domain.hi = {-1.0 + len, 1.0, 1.0};
    sim.domain.periodic = {true, false, false};
    xb = {-1.0 + 0.5 * gap0 + s.rb, 0.01, -0.02};
    xa = {-1.0 + len - 0.5 * gap0 - s.ra, 0.01, -0.02};
  }
  sim.particles.add(7, xa, s.ra, s.mat_a.density, a, {s.v0 * mb / (ma + mb), 0, 0});
  sim.particles.add(3, xb, s.rb, s.mat_b.density, b, {-s.v0 * ma / (ma + mb), 0, 0});
  if (s.law)
    sim.set_pair_interaction(s.law()); // before the step: its limit may be the law's
  sim.neighbor_search().set_skin(std::max(4 * gap0, 0.05 * std::min(s.ra, s.rb)));
  sim.set_time_step(dt);
  sim.initialise();

  auto gap = [&] {
    const Particles& p = sim.particles;
    const std::size_t i = p.find(7), j = p.find(3);
    Vec3 d = p.x[j] - p.x[i];
    if (s.across_periodic_face)
      d.x -= len * std::round(d.x / len);
    return norm(d) - (s.ra + s.rb);
  };
  auto rel_speed = [&] {
    const Particles& p = sim.particles;
    return p.v[p.find(3)].x - p.v[p.find(7)].x; // < 0 approaching
  };

  ImpactResult r;
  r.dt = dt;
  r.min_normal_force = 1e300;
  ContactClock clock(gap());
  const std::size_t max_steps = static_cast<std::size_t>(3 * tc / dt) + 100;
  for (std::size_t k = 0; k < max_steps && !clock.ended(); ++k) {
    const double t_prev = sim.time();
    sim.step();
    const double g = gap();
    clock.sample(t_prev, dt, g);
    r.max_overlap = std::max(r.max_overlap, -g);
    if (g < 0) {
      const Particles& p = sim.particles;
      const std::size_t i = p.find(7), j = p.find(3);
      Vec3 d = p.x[j] - p.x[i];
      if (s.across_periodic_face)
        d.x -= len * std::round(d.x / len);
      r.min_normal_force = std::min(r.min_normal_force, dot(p.f[j], d / norm(d)));
    }
  }
  r.contact_time = clock.duration();
  sim.step(); // one more step in free flight
  r.restitution = rel_speed() / s.v0;
  r.energy = sim.energy();
  return r;
}

} // namespace cemdem::test
