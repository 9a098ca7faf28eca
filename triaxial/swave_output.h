#pragma once
// What the shear-wave probes of a run write (SI units throughout):
//
//   DIR/swave/probe_NNN.csv   the waveforms of probe NNN: t, the source zone's
//                             mean x displacement and velocity, then per
//                             receiver k its x displacement and velocity
//                             (r<k>_ux, r<k>_vx; ambient motion subtracted)
//   DIR/swave/probe_NNN.png   the displacements normalised by the source's
//                             peak, one above the other (paper Fig. 4)
//   DIR/vs.csv                one row per probe (columns in its header)
//   DIR/plots/vs_sigma.png    Vs against mean stress, log-log, isotropic probes,
//                             with the fitted power laws
//   DIR/plots/vs_axial_strain.png  Vs during shear
//   summary.json "swave"      the probes and the fits Vs = α (σ/1 kPa)^β
//
// Vs of a probe (column vs) is the cross-correlation least-squares velocity
// (the pick that agrees with the static shear's long-wave speed; swave_probe.h,
// bench/RESULTS.md "One trustworthy Vs"); the start-to-start one (the paper's
// method) is reported beside it,
// each with its standard error from the receivers' scatter (*_std).
// picks_disagree = 1 where the two differ by more than their combined
// standard error, with a warning on stderr: then the pulse is too long for
// the specimen or too short for the grains (README, Shear-wave probes).
// vs_static: the long-wave Vs of the static shear, where asked for.
// sigma_*_rested / sigma_*_recorded: the boundary stresses at the end of the
// rest and of the record (p, sigma_axial, sigma_radial are those before the
// rest); mobilised_contacts: the fraction of unbonded contacts at their
// Coulomb limit after the rest (measurements.h); steps (summary.json): the
// steps the probe made, its rest and every run, all undone after it.
//
// Fits: one per group of isotropic probes (not during shear) of one load–cement
// history ("uncemented", "LBC", "CBL") and cement content, over the mean
// stress p of the probes, with the start-to-start and with the
// cross-correlation velocities, each the least-squares velocity over all
// receivers (vs_start_to_start, vs_cross_correlation in vs.csv; the paper's
// mean of the neighboring pairs is in the *_pairs columns), and with the
// static shear's Vs ("static") over the probes that have one. A group needs
// two stresses. summary.json "swave" also holds vs_pick (the default pick)
// and picks_disagree (how many probes were flagged).
// Plots go through gnuplot and fail soft (a note, the script is kept).

#include "triaxial/swave_stage.h"
#include "triaxial/triaxial_cell.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace cemdem {

class StateArchive;

struct ProbeInfo {
  std::size_t stage = 0;
  bool during_shear = false;
  std::string history = "uncemented"; // "uncemented" | "LBC" | "CBL"
  double cement_content = 0;          // requested, by mass [-]
  CellState state;                    // at the start of the probe
  double axial_strain = 0;            // [-]
  double time = 0;                    // simulation time at the start [s]
};

class SwaveOutput {
public:
  explicit SwaveOutput(std::filesystem::path dir);

  // Writes the probe's waveforms and rewrites vs.csv; returns the probe id.
  int add(const ProbeInfo& info, const ProbeOutcome& outcome);
  bool empty() const { return rows_.empty(); }
  int next_id() const { return static_cast<int>(rows_.size()) + 1; }
  // Every probe so far into a checkpoint, and back: a restarted run goes on
  // with the next probe id and writes the whole series (vs.csv, summary,
  // plots). Throws Error naming the archive when what it holds is not a series.
  void save(StateArchive& a) const;
  void load(const StateArchive& a);
  // "probes" and "fits" for summary.json.
  nlohmann::json summary() const;
  void write_plots() const;

private:
  struct Row {
    int id;
    ProbeInfo info;
    double frequency;
    ProbeAnalysis analysis;
    std::vector<std::array<double, 2>> sweep;
    std::vector<std::size_t> snapshots;
    double rest_speed, ambient_peak;
    std::size_t bonds_broken;
    StaticShear static_shear;
    CellState rested, recorded;
    double mobilised_contacts;
    std::size_t steps;
  };
  void write_vs_csv() const;
  std::filesystem::path dir_;
  std::vector<Row> rows_;
};

} // namespace cemdem
