#pragma once
// One finished triaxial run as `cemdem compare` reads it from its output
// directory (triaxial/triaxial_output.h): summary.json and history.csv are
// required, profiles.csv and snapshots.h5 are used when present. Every problem
// is an Error naming the file. The files are read by gap/observables.h's
// readers, the shear rows selected as the gap tool selects them.

#include "gap/curve_metrics.h"
#include "gap/observables.h" // CsvTable, read_csv and the run files
#include "snapshot/snapshots.h"

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace cemdem {

// The boundary's radius along the height at one snapshot (profiles.csv).
struct RadiusProfile {
  std::size_t snapshot = 0;
  std::size_t stage = 0;
  double axial_strain = 0;  // as written: zeroed at the first shear [-]
  std::vector<double> z, r; // height above the bottom platen, radius [m]
};

struct RunData {
  std::filesystem::path dir;
  std::string name; // the directory's name
  nlohmann::json summary;
  std::vector<std::size_t> shear_stages; // stage numbers of type "shear"
  ShearCurve shear;
  bool cemented = false; // the pair law had bonds (summary.json "bonds")
  // Stage number of the first bond installation (summary.json), 0 if none.
  std::size_t bond_stage = 0;
  std::vector<RadiusProfile> profiles; // empty without profiles.csv
  bool has_snapshot_file = false;
  std::filesystem::path snapshot_file;
  // The snapshots of the shear: the last one written before the first shear
  // stage (the state the strains are zeroed in, at strain 0), then those of
  // the shear stages; from snapshots.h5, else from profiles.csv.
  struct ShearSnapshot {
    std::size_t index = 0;
    double axial_strain = 0; // [-]
    std::size_t stage = 0;
  };
  std::vector<ShearSnapshot> shear_snapshots;

  // "case file (lateral boundary)" from summary.json.
  std::string label() const;
  // The profile of snapshot `index`, or null.
  const RadiusProfile* profile(std::size_t index) const;
  // The shear snapshot nearest to axial strain `ea`; throws Error without any.
  const ShearSnapshot& nearest_snapshot(double ea) const;
};

// Reads and checks everything compare needs from `dir`. Throws Error.
RunData read_run(const std::filesystem::path& dir);

// The parameters (summary.json "parameters", nested sections joined by '/')
// whose values differ between the runs, or exist in one only: name, A, B.
std::vector<std::array<std::string, 3>> differing_parameters(const RunData& a, const RunData& b);

} // namespace cemdem
