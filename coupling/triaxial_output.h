#pragma once
// What a triaxial run writes: history.csv row by row, ParaView snapshots and
// the same moments in snapshots.h5 (coupling/snapshots.h),
// summary.json and the plots, and the last good state when a run fails.
//
// Strains are measured from a reference state: the specimen after generation,
// then reset at the start of the first shear, as a laboratory zeroes its
// gauges before shearing. Compression is positive for stresses and strains.

#include "coupling/snapshots.h"
#include "coupling/specimen.h"
#include "coupling/stages.h"
#include "coupling/triaxial_cell.h"
#include "dem/atomic_file.h"
#include "dem/run_options.h"
#include "dem/vtk_output.h"

#include <nlohmann/json.hpp>

#include <memory>

namespace cemdem {

class TriaxialOutput {
public:
  TriaxialOutput(const std::filesystem::path& dir, Simulation& sim, TriaxialCell& cell);

  void set_specimen(const SpecimenReport& r);
  // Zero of the strain gauges: the current height and volume.
  void reference_state();
  void begin_stage(std::size_t number, const Stage& stage);
  void end_stage(std::size_t number);
  // Resets the strains (once, at the first shear).
  void begin_shear();
  void record(std::size_t stage);
  // ParaView files and an HDF5 snapshot (labelled by stage; attributes stage,
  // axial_strain, volumetric_strain, q, p, ...) of the current state.
  void snapshot();
  // A snapshot of a shear-wave probe (HDF5 only), labelled "probe ID, t = ..."
  // with the attributes of snapshot() and probe = {id, time [s since the start
  // of the probe], reference: index of the probe's start snapshot; SIZE_MAX
  // for the start snapshot itself, which then refers to its own index}.
  // Returns its index.
  std::size_t probe_snapshot(int id, double time, std::size_t reference);
  // An entry of summary.json.
  void add_summary(const std::string& key, const nlohmann::json& value) { summary_[key] = value; }
  // Bond installation reports go to summary.json.
  void set_bond_installation(const nlohmann::json& report);

  double axial_strain() const;
  double volumetric_strain() const;

  // Writes the last good state and what is known so far, then throws Error.
  [[noreturn]] void fail(const std::string& why);
  void finish(const RunOptions& options, double wall_time);

private:
  void write_plots() const;
  nlohmann::json state_attributes() const;
  // Drains the bond law's failure events into bond_events.csv.
  void write_bond_events();

  std::filesystem::path dir_;
  Simulation& sim_;
  TriaxialCell& cell_;
  GrowingFile history_;
  VtkSeries vtk_;
  VtkSeries vtk_bonds_;
  SnapshotFile snapshots_;
  double h_ref_ = 0, v_ref_ = 0;
  bool shearing_ = false;
  const Stage* stage_ = nullptr;
  std::size_t stage_number_ = 0;
  bool stage_ended_ = false;
  double strain_rate_ = 0;
  nlohmann::json summary_;
  struct ShearPoint {
    double ea, ev, q;
  };
  std::vector<ShearPoint> shear_;
  Particles last_good_;
  std::unique_ptr<GrowingFile> events_;
};

} // namespace cemdem
