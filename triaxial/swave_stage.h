#pragma once
// A shear-wave probe of the triaxial specimen as a stage: its parameters
// (subsection "Triaxial/Shear wave probe"), and one probe run from the current
// state, which the driver restores afterwards.
//
// A probe, in order:
//  0. rest: the boundaries held still, the specimen comes to rest under a
//     global viscous damping of the particle velocities (time constant
//     `rest time`/5) for `rest time`, as a laboratory pauses the loading and
//     waits before a bender-element reading. Without it a paused shear or a
//     just-consolidated specimen still moves (the stacked-wall cell has an
//     undamped sloshing mode of the whole specimen in the rings) by more than
//     an elastic pulse. The damping stops before the probe; the rested state
//     is saved (hooks.save) and every run below starts from it exactly:
//  1. with a frequency sweep, one pulse per frequency; the frequency whose
//     response (peak x displacement of the last receiver over that of the
//     source) is largest is the specimen's resonance, and the probe runs at it
//     (paper §2.3: "the excitation frequency was selected close to the
//     resonant frequency");
//  2. with `subtract ambient motion`, a record without pulse: the motion the
//     specimen has anyway (a shear paused mid-way is still settling); it is
//     subtracted from the receivers' traces of the next run, so that only the
//     wave is left (superposition holds for the elastic amplitudes a probe uses);
//  3. the pulse at the chosen frequency, with snapshots at the chosen times;
//  4. with `static shear strain` > 0, the quasi-static simple shear of
//     swave_static.h from the same rested state: the long-wave Vs the picks
//     are checked against (grips as thick as the source zone, region half the
//     cell radius, one D50 clear of the grips).
// With `wavelength over D50` > 0 (and no sweep) steps 2-3 run twice: first at
// `frequency`, then at f = Vs/(λ D50) from the Vs just measured, so that every
// probe has the same wavelength in grain diameters whatever the stress (the
// resonant frequency the paper tunes to scales with Vs the same way). A fixed
// frequency would probe low stresses at shorter wavelengths, where the
// granular medium is dispersive and slower, and bias β upwards.
// The platens and the lateral boundary are held still throughout.
//
// Refused: density scaling (the inertia would be wrong). The contact dashpots
// (damping ratios of the materials) stay: they are the model's physical
// viscous damping (paper §2.2); the code has no local (non-viscous) damping.

#include "triaxial/swave_probe.h"
#include "triaxial/swave_static.h"
#include "triaxial/triaxial_cell.h"

#include <functional>
#include <string>
#include <vector>

namespace cemdem {

class ParameterSet;

struct SwaveSettings {
  double frequency = 250;    // [Hz]
  double amplitude = 0.005;  // peak source velocity [m/s]
  double record_time = 0.03; // [s]
  int receivers = 5;
  int per_receiver = 1;
  double zone_diameter_fraction = 0.25; // of the specimen diameter [-]
  double zone_thickness_d50 = 2.0;      // in D50 [-]
  std::vector<double> sweep;            // [Hz]
  std::vector<double> snapshot_times;   // [s] since the start of the probe
  PickOptions pick;
  double window_periods = 0.25; // cross-correlation half-window, in periods of the pulse [-]
  bool subtract_ambient = true;
  double rest_time = 0.02;   // [s]; 0: probe the state as it is
  double wavelength_d50 = 0; // [-]; 0: the frequency as given
  double static_strain = 0;  // engineering shear strain of the static shear [-]; 0: none
  double static_time = 0.05; // its ramp and hold [s]
};

void declare_swave_parameters(ParameterSet& prm);
// Reads "Shear wave probe" of the current subsection. Throws naming the parameter.
SwaveSettings parse_swave_parameters(ParameterSet& prm);

// What the probe needs of the driver.
struct ProbeHooks {
  std::function<void()> step;    // one step of the whole system
  std::function<void()> save;    // remember the current state (the rested one)
  std::function<void()> restore; // return to the remembered state, exactly
  // Writes a snapshot of the current state; returns its index in snapshots.h5.
  std::function<std::size_t(double time, std::size_t reference)> snapshot;
};

struct ProbeOutcome {
  ProbeGeometry geometry;
  ProbeTraces traces; // of the chosen run (ambient subtracted)
  ProbeAnalysis analysis;
  double frequency = 0;                     // of the chosen run [Hz]
  std::vector<std::array<double, 2>> sweep; // (frequency, response)
  std::vector<std::size_t> snapshots;       // indices written
  double rest_speed = 0;                    // mean particle speed at the end of the rest [m/s]
  double ambient_peak = 0;                  // largest |ux| of a receiver without pulse [m]
  // The boundary stresses the wave sees: at the end of the rest (a paused
  // shear relaxes while it rests) and at the end of the chosen run's record.
  CellState rested, recorded;
  // Unbonded contacts at 99 % of their Coulomb limit at the end of the rest
  // (measurements.h) [-].
  double mobilised_contacts = 0;
  // Bonds the pulse broke (an elastic probe breaks none; undone by the restore).
  std::size_t bonds_broken = 0;
  StaticShear static_shear; // when asked for (strain 0 otherwise)
  // Steps the probe made: the rest and every run, each undone after it [-].
  std::size_t steps = 0;
};

// Runs the probe from the current state of `sys` in `cell` with the boundaries
// held: rest, hooks.save(), then the runs, each followed by hooks.restore().
// The driver returns to its own pre-probe state afterwards. `d50` sets the
// zone thickness. Collective; every rank gets the same outcome.
ProbeOutcome run_swave_probe(ProbeSystem& sys, TriaxialCell& cell, const SwaveSettings& s,
                             double d50, const ProbeHooks& hooks);

} // namespace cemdem
