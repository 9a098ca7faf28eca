#pragma once
// `cemdem compare DIR_A DIR_B`: two triaxial runs side by side in a report
// directory (report.md, report.json, PNGs through gnuplot). Everything is read
// and checked before anything is written.

#include "apps/compare_run.h"
#include "gap/curve_metrics.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace cemdem {

struct CompareOptions {
  std::filesystem::path dir_a, dir_b;
  std::filesystem::path output; // empty: compare_<name A>_vs_<name B>
  // Axial strains for the radius profiles and breakage maps: numbers (0.05 or
  // 5%), "peak" (each run's own peak) or "end".
  std::vector<std::string> at_strain{"0", "peak", "end"};
  MetricOptions metrics;
};

// Broken bonds (and, for context, intact ones) in the central xz slab of one
// snapshot; positions (x, z above the bottom platen) [m].
struct BondSlab {
  double d50 = 0;        // mass-median grain diameter of the snapshot [m]
  double half_width = 0; // the slab is |y| <= half_width [m]
  double z_bottom = 0;   // the lowest grain bottom, taken as the bottom platen [m]
  std::vector<std::array<double, 2>> intact, normal, shear;
};
BondSlab bond_slab(const Snapshot& s, double thickness_over_d50 = 2.5);

// One requested strain and the snapshot each run shows for it.
struct StrainChoice {
  std::string request;
  double target_a = 0, target_b = 0;
  bool has_a = false, has_b = false;
  RunData::ShearSnapshot snap_a, snap_b;
  bool slab_a = false, slab_b = false; // bond slabs read
  BondSlab bonds_a, bonds_b;
};

struct Comparison {
  CompareOptions options;
  RunData a, b;
  CurveMetrics ma, mb;
  CurveAgreement agreement;
  std::vector<StrainChoice> choices;
};

// Reads both runs and everything the report shows. Throws Error.
Comparison prepare_comparison(const CompareOptions& options);
// Writes the report into options.output (created). Returns the directory.
std::filesystem::path write_comparison(const Comparison& c);

} // namespace cemdem
