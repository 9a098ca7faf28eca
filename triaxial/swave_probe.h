#pragma once
// The small-strain shear-wave probe of the reference paper (§2.3, Figs. 3-4):
// a transmitting zone at the top of the specimen driven by one sinusoidal
// velocity pulse along x, receivers on the axis, their x motion recorded every
// step, and the travel times between neighboring receivers (travel_time.h).
//
// Source. The particles whose centres lie within half of `zone diameter` (D/4) of the
// axis and within `zone thickness` (2 D50) of the top platen. During the pulse
// their velocity is prescribed (Particles::fixed): v = (A sin 2πft, 0, 0) and
// no spin, for 0 <= t <= 1/f, evaluated at the middle of each step (the drift
// integrates it exactly to second order); then they are released with the
// velocity the pulse ends with (zero) and move freely. The ambient record
// (amplitude 0) holds the zone still for the same time, so that the two runs
// differ by the pulse only.
//
// Receivers. The particles nearest to points equally spaced on the axis between
// the bottom of the source zone and the bottom platen (excluded): for n
// receivers, z_k = z_s - k (z_s - z_bottom)/(n + 1), k = 1..n. A receiver is
// the one nearest particle (the paper) or the mean of the m nearest (m =
// `particles per receiver`, nearest first, passing over particles of the
// source and of the receivers above): on a small specimen one grain may be a loosely
// held rattler whose motion is not the medium's. Each records the mean x
// displacement from the start of the probe and the mean x velocity. The
// distance between neighbors is the difference of their mean centre heights
// at the start.
//
// Particles are tracked by global id: a neighbor-list rebuild may re-sort
// them during the probe, or move them to another rank (probe_system.h).
//
// The probe itself never changes the boundary controls: the driver holds the
// platens and the lateral boundary still (the wave lasts milliseconds; a servo
// answering the wave would add noise) and restores the pre-probe state after
// it (triaxial_case.cc).

#include "dem/particles.h"
#include "triaxial/probe_system.h"
#include "triaxial/travel_time.h"

#include <functional>
#include <span>
#include <vector>

namespace cemdem {

class Simulation;

struct ProbeGeometry {
  std::vector<GlobalId> source;                 // transmitting zone
  std::vector<std::vector<GlobalId>> receivers; // top to bottom, the particles of each
  std::vector<double> receiver_z;               // mean centre height at the start [m]
  std::vector<double> receiver_r; // largest distance of its particles from the axis [m]
};

// Source zone of diameter `zone_diameter` about the z axis and thickness
// `zone_thickness` below `z_top`, and `receivers` receivers of `per_receiver`
// particles above `z_bottom` [m]. With `load_paths` (force-carrying pairs per
// particle, local order) a receiver passes over floaters (fewer than 3): a
// rattler in a pore does not move with the wave, and one grain per receiver,
// as at paper scale, then records nothing. Throws Error when the zone is
// empty or the receivers are not in order from top to bottom.
ProbeGeometry select_probe_geometry(const Particles& p, double z_bottom, double z_top,
                                    double zone_diameter, double zone_thickness, int receivers,
                                    int per_receiver = 1, std::span<const int> load_paths = {});

struct ProbeTraces {
  std::vector<double> t;                    // time since the start of the probe [s]
  std::vector<double> source_ux, source_vx; // mean over the source zone [m], [m/s]
  std::vector<std::vector<double>> ux, vx;  // per receiver [m], [m/s]
  // Samples: the start (t = 0) and the end of every step.
  std::size_t size() const { return t.size(); }
  // These traces minus those of `ambient` (same times).
  void subtract(const ProbeTraces& ambient);
};

struct Pulse {
  double frequency = 0; // f [Hz]
  // Peak source velocity A [m/s]; 0: the ambient record, with the source zone
  // held still for the same 1/f, so that the two runs differ by the pulse only.
  double amplitude = 0;
  // Prescribed source velocity at time t since the start [m/s].
  double velocity(double t) const;
};

// Rank 0's geometry on every rank (collective).
void share_geometry(ProbeSystem& sys, ProbeGeometry& g);

// Runs the probe for `record_time` [s]. `step` advances the whole system by
// one time step (boundaries included); `at_step` is called after each step
// with the time since the start (for snapshots). The source particles are
// released at the end of the pulse and their `fixed` flags restored. Every
// rank gets the same traces (collective).
ProbeTraces run_probe(ProbeSystem& sys, const ProbeGeometry& g, const Pulse& pulse,
                      double record_time, const std::function<void()>& step,
                      const std::function<void(double)>& at_step = {});
// The same on a serial simulation.
ProbeTraces run_probe(Simulation& sim, const ProbeGeometry& g, const Pulse& pulse,
                      double record_time, const std::function<void()>& step,
                      const std::function<void(double)>& at_step = {});

struct ProbeAnalysis {
  std::vector<double> arrival;   // first arrival at each receiver [s] (< 0: none)
  std::vector<double> distance;  // between neighboring receivers [m]
  std::vector<double> delay_sts; // start-to-start travel time per pair [s]
  std::vector<double> delay_cc;  // cross-correlation travel time per pair [s]
  PairVelocities vs_sts, vs_cc;  // per pair and their mean (the paper's average) [m/s]
  // Least squares over all receivers (travel_time.h): arrivals, and the
  // cumulated cross-correlation delays, against the distance from the first
  // [m/s], with their standard errors from the receivers' scatter [m/s].
  double vs_sts_ls = 0, vs_cc_ls = 0;
  double vs_sts_std = 0, vs_cc_std = 0;
  // The probe's Vs: the cross-correlation least-squares velocity, the pick
  // that finds the long-wave speed of the static shear (swave_static.h) on
  // the quick specimen within its uncertainty; the start-to-start pick runs
  // ahead of it (its threshold catches the onset, which the contact dashpots
  // and the grain scale carry faster than the waveform; bench/RESULTS.md,
  // "One trustworthy Vs") [m/s].
  double vs = 0;
  // The two picks differ by more than their combined standard error
  // sqrt(σ_sts² + σ_cc²); not judged with fewer than three receivers.
  bool picks_disagree = false;
  double response = 0; // peak |ux| of the last receiver over the peak source |ux| [-]
};

// Travel times of the traces. The cross-correlation uses each trace within
// `window` [s] either side of the peak of its first lobe (0: the whole trace):
// the direct wave, before a reflection from the far platen overlaps it.
ProbeAnalysis analyze_probe(const ProbeTraces& tr, const ProbeGeometry& g, const PickOptions& pick,
                            double window);

} // namespace cemdem
