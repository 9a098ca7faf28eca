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
// Fits: one per group of isotropic probes (not during shear) of one load–cement
// history ("uncemented", "LBC", "CBL") and cement content, over the mean
// stress p of the probes, with the start-to-start and with the
// cross-correlation velocities, each the least-squares velocity over all
// receivers (vs_start_to_start, vs_cross_correlation in vs.csv; the paper's
// mean of the neighbouring pairs is in the *_pairs columns). A group needs two
// stresses.
// Plots go through gnuplot and fail soft (a note, the script is kept).

#include "triaxial/swave_stage.h"
#include "triaxial/triaxial_cell.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace cemdem {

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
  };
  void write_vs_csv() const;
  std::filesystem::path dir_;
  std::vector<Row> rows_;
};

} // namespace cemdem
