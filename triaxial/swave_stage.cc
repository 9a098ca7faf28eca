#include "triaxial/swave_stage.h"

#include "base/error.h"
#include "base/parameters.h"
#include "dem/bond_carrier.h"
#include "dem/simulation.h"
#include "triaxial/measurements.h"
#include "triaxial/triaxial_cell.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cemdem {

void declare_swave_parameters(ParameterSet& prm) {
  Subsection s(prm, "Shear wave probe");
  prm.declare_double("frequency", 250.0, 1e-3, 1e9,
                     "Frequency f of the single sinusoidal velocity pulse of the source [Hz]; "
                     "the pulse lasts 1/f. Overridden by the resonance of a frequency sweep.");
  prm.declare_double("amplitude", 0.005, 1e-12, 1e3,
                     "Peak x velocity A of the source zone [m/s]; its displacement peaks at "
                     "A/(pi f). Keep it elastic: doubling it must not change Vs.");
  prm.declare_double("record time", 0.03, 1e-9, 1e3,
                     "Time recorded from the start of the pulse [s].");
  prm.declare_integer("receivers", 5, 2, 100,
                      "Receivers: the particles nearest to points equally spaced on the axis "
                      "below the source zone [-].");
  prm.declare_integer("particles per receiver", 1, 1, 1000,
                      "A receiver records the mean motion of this many particles nearest to "
                      "its point [-] (paper: 1; a few smooth out rattlers on small specimens).");
  prm.declare_double("zone diameter fraction", 0.25, 1e-3, 1.0,
                     "Diameter of the transmitting zone over the specimen diameter [-] "
                     "(paper: D/4).");
  prm.declare_double("zone thickness over D50", 2.0, 0.1, 1e3,
                     "Thickness of the transmitting zone below the top platen, in D50 [-] "
                     "(paper: 2 D50).");
  prm.declare_doubles("frequency sweep", "", 1e-3, 1e9,
                      "Pulse frequencies tried before the probe [Hz] (empty: none); the "
                      "probe runs at the one with the strongest response at the last "
                      "receiver.");
  prm.declare_doubles("snapshot times", "0.005, 0.01, 0.015, 0.02, 0.025", 0.0, 1e3,
                      "Times since the start of the pulse at which the probe's state goes to "
                      "snapshots.h5 [s] (each at most the record time; the start state is "
                      "always written).");
  prm.declare_double("pick threshold", 0.05, 1e-6, 1.0,
                     "Start-to-start: a receiver's wave arrives when its x displacement first "
                     "exceeds this fraction of its own peak [-].");
  prm.declare_double("correlation window", 0.25, 0.0, 1e3,
                     "Cross-correlation (the probe's Vs): each trace within this many periods "
                     "1/f of the pulse either side of the peak of its first lobe [-] (0: the "
                     "whole record). Wider windows take in the reflection from the far platen "
                     "and read Vs fast.");
  prm.declare_double("rest time", 0.02, 0.0, 1e3,
                     "Before the probe, the specimen rests this long with the boundaries held "
                     "and the particle velocities damped (time constant rest time/5) [s]; the "
                     "probe starts from the rested state, without damping (0: no rest).");
  prm.declare_double("wavelength over D50", 0.0, 0.0, 1e6,
                     "When > 0: after a first probe at 'frequency', the probe is repeated at "
                     "f = Vs / (this x D50), the same wavelength at every stress [-] (0: the "
                     "frequency as given).");
  prm.declare_double("static shear strain", 0.0, 0.0, 1e-2,
                     "When > 0: after the probe, a quasi-static simple shear of this "
                     "engineering strain between grips at both ends, from the same rested "
                     "state; its G gives the long-wavelength Vs = sqrt(G/rho) the picks are "
                     "checked against (vs_static in vs.csv) [-] (0: none).");
  prm.declare_double("static shear time", 0.05, 1e-6, 1e3,
                     "Duration of the static shear: ramp, then hold, half each, the velocities "
                     "damped with time constant a tenth of it [s].");
  prm.declare_bool("subtract ambient motion", true,
                   "Also record the specimen without pulse from the same state and subtract "
                   "its receiver traces (removes the settling of a paused shear).");
}

SwaveSettings parse_swave_parameters(ParameterSet& prm) {
  Subsection sub(prm, "Shear wave probe");
  SwaveSettings s;
  s.frequency = prm.get_double("frequency");
  s.amplitude = prm.get_double("amplitude");
  s.record_time = prm.get_double("record time");
  s.receivers = static_cast<int>(prm.get_integer("receivers"));
  s.per_receiver = static_cast<int>(prm.get_integer("particles per receiver"));
  s.zone_diameter_fraction = prm.get_double("zone diameter fraction");
  s.zone_thickness_d50 = prm.get_double("zone thickness over D50");
  s.sweep = prm.get_doubles("frequency sweep");
  s.snapshot_times = prm.get_doubles("snapshot times");
  s.pick.threshold = prm.get_double("pick threshold");
  s.window_periods = prm.get_double("correlation window");
  s.subtract_ambient = prm.get_bool("subtract ambient motion");
  s.rest_time = prm.get_double("rest time");
  s.wavelength_d50 = prm.get_double("wavelength over D50");
  s.static_strain = prm.get_double("static shear strain");
  s.static_time = prm.get_double("static shear time");
  if (s.record_time * s.frequency < 1.0)
    prm.fail("record time", "shorter than the pulse (1/frequency)");
  for (double f : s.sweep)
    if (s.record_time * f < 1.0)
      prm.fail("frequency sweep",
               "a pulse of " + std::to_string(f) + " Hz is longer than the record time");
  std::sort(s.snapshot_times.begin(), s.snapshot_times.end());
  for (double t : s.snapshot_times)
    if (t > s.record_time)
      prm.fail("snapshot times", "must not exceed the record time");
  return s;
}

namespace {

// Intact bonds of a whole state.
double intact_of(const Simulation& whole) {
  const BondCarrier* law = whole.pair_interaction().bond_carrier();
  return law ? static_cast<double>(law->counts().intact) : 0.0;
}

// The rest before a probe: damped steps with the cell held, then the state the
// pulse starts from (mean grain speed, boundary stresses, contacts at their
// Coulomb limit, intact bonds) and the probe's grains, chosen on it.
std::size_t rest_before_probe(ProbeSystem& sys, TriaxialCell& cell, const SwaveSettings& s,
                              double d50, const ProbeHooks& hooks, ProbeOutcome& o) {
  Simulation& sim = sys.sim();
  const auto steps = static_cast<std::size_t>(std::ceil(s.rest_time / sim.time_step()));
  const double keep = std::exp(-5.0 * sim.time_step() / std::max(s.rest_time, 1e-300));
  damped_steps(sim, steps, keep, [&] {
    cell.hold();
    hooks.step();
  });
  o.rested = cell.state();
  std::vector<double> rested(3, 0.0); // mean speed [m/s], mobilised contacts [-], intact bonds
  if (const Simulation* whole = sys.whole()) {
    const Particles& p = whole->particles;
    double speed = 0;
    for (std::size_t q = 0; q < p.size(); ++q)
      speed += norm(p.v[q]);
    rested = {p.size() ? speed / static_cast<double>(p.size()) : 0.0,
              mobilised_contact_fraction(*whole, 0.99), intact_of(*whole)};
    o.geometry = select_probe_geometry(
        p, cell.bottom().point().z, cell.top().point().z,
        s.zone_diameter_fraction * 2.0 * cell.lateral().mean_radius(), s.zone_thickness_d50 * d50,
        s.receivers, s.per_receiver, force_carrying_counts(*whole));
  }
  sys.share(rested);
  share_geometry(sys, o.geometry);
  o.rest_speed = rested[0];
  o.mobilised_contacts = rested[1];
  return static_cast<std::size_t>(rested[2]);
}

// Intact bonds of the whole state (collective).
std::size_t intact_bonds(ProbeSystem& sys) {
  std::vector<double> n{0.0};
  if (const Simulation* whole = sys.whole())
    n[0] = intact_of(*whole);
  sys.share(n);
  return static_cast<std::size_t>(n[0]);
}

} // namespace

ProbeOutcome run_swave_probe(ProbeSystem& sys, TriaxialCell& cell, const SwaveSettings& s,
                             double d50, const ProbeHooks& hooks) {
  Simulation& sim = sys.sim();
  ProbeOutcome o;
  const std::size_t intact = rest_before_probe(sys, cell, s, d50, hooks, o);
  hooks.save();
  const double z_bottom = cell.bottom().point().z, z_top = cell.top().point().z;
  const std::size_t start =
      hooks.snapshot ? hooks.snapshot(0.0, std::numeric_limits<std::size_t>::max()) : 0;
  o.snapshots.push_back(start);
  auto held_step = [&] {
    cell.hold();
    hooks.step();
  };
  auto analyze = [&](const ProbeTraces& tr, double f) {
    return analyze_probe(tr, o.geometry, s.pick, s.window_periods / f);
  };

  o.frequency = s.frequency;
  if (!s.sweep.empty()) {
    double best = -1;
    for (double f : s.sweep) {
      const ProbeTraces tr = run_probe(sys, o.geometry, {f, s.amplitude}, s.record_time, held_step);
      hooks.restore();
      const double r = analyze(tr, f).response;
      o.sweep.push_back({f, r});
      if (r > best) {
        best = r;
        o.frequency = f;
      }
    }
  }
  auto measure = [&](double f, bool with_snapshots) {
    ProbeTraces ambient;
    if (s.subtract_ambient) {
      ambient = run_probe(sys, o.geometry, {f, 0.0}, s.record_time, held_step);
      hooks.restore();
      o.ambient_peak = 0;
      for (const auto& u : ambient.ux)
        for (double x : u)
          o.ambient_peak = std::max(o.ambient_peak, std::abs(x));
    }
    std::size_t next = 0;
    auto at_step = [&](double t) {
      const double half = 0.5 * sim.time_step();
      while (next < s.snapshot_times.size() && t + half >= s.snapshot_times[next]) {
        if (hooks.snapshot && s.snapshot_times[next] > 0)
          o.snapshots.push_back(hooks.snapshot(t, start));
        ++next;
      }
    };
    o.traces = run_probe(sys, o.geometry, {f, s.amplitude}, s.record_time, held_step,
                         with_snapshots ? std::function<void(double)>(at_step)
                                        : std::function<void(double)>());
    if (intact > 0)
      o.bonds_broken = intact - intact_bonds(sys);
    o.recorded = cell.state();
    hooks.restore();
    if (s.subtract_ambient)
      o.traces.subtract(ambient);
    o.analysis = analyze(o.traces, f);
    o.frequency = f;
  };
  const bool retune = s.wavelength_d50 > 0 && s.sweep.empty();
  measure(o.frequency, !retune);
  if (retune && o.analysis.vs > 0) {
    const double f = o.analysis.vs / (s.wavelength_d50 * d50);
    if (s.record_time * f < 1.0)
      throw Error("shear-wave probe: the pulse at " + std::to_string(f) +
                  " Hz for the chosen wavelength is longer than the record time");
    measure(f, true);
  }
  if (s.static_strain > 0) {
    StaticShearSettings st;
    st.strain = s.static_strain;
    st.time = s.static_time;
    st.grip = s.zone_thickness_d50 * d50;
    st.clearance = d50;
    o.static_shear = run_static_shear(sys, z_bottom, z_top, cell.lateral().mean_radius(), st,
                                      held_step, hooks.restore);
  }
  return o;
}

} // namespace cemdem
