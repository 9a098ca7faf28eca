#pragma once
// `cemdem gap fidelity`: the model as it stands, row by row beside a
// reference file, with a verdict per row and the campaign's curves on one
// page. It is the first step of `gap diagnose` (the baseline on every row's
// condition, gap/diagnose.h) without the effects: the table a reader
// compares with a study's numbers, and the figures a reader compares with
// its plots (q–εa, εv–εa, broken bonds, Vs–σ, Vs during shear).
//
// Verdicts, with gap = fit.h's residual of the baseline, (y − ref)/σ over
// σ = sqrt(u_ref² + sem²), 0 for a bound that holds:
//   value rows: "agrees" when |gap| <= 2, else "differs";
//   bounds:     "holds" or "violated".

#include "gap/campaign.h"
#include "gap/model_values.h"
#include "gap/reference.h"
#include "gap/run_pool.h"

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace cemdem::gap {

// A value row agrees with its reference within this many σ.
inline constexpr double kAgreementSigma = 2.0;

struct FidelityRow {
  ReferenceRow row;
  ModelValue model;
  double gap = 0;      // [σ]
  double relative = 0; // model / reference − 1, for a value row with a nonzero reference
  std::string verdict; // agrees | differs | holds | violated
};

// One run of the campaign as the figures draw it: replicate 0 of a
// condition's run.
struct FidelityRun {
  std::string label;         // the condition, e.g. "triaxial cc=0.05 p=100 kPa"
  std::string test;          // the campaign test: triaxial, isotropic vs, shear vs
  double cement_content = 0; // [-]
  std::filesystem::path dir;
};

struct FidelityReport {
  std::vector<FidelityRow> rows; // in the reference file's order
  std::vector<FidelityRun> runs; // each directory once, in the order of the rows
  std::filesystem::path reference;
  std::size_t runs_made = 0, runs_reused = 0;
  double wall_time = 0; // [s]
};

// The verdict of one row from its reference and the model's value.
FidelityRow judge(const ReferenceRow& row, const ModelValue& model);

// Runs the baseline on every row's condition (cached, RunPool) and judges it.
FidelityReport run_fidelity(const Campaign& campaign, const std::vector<ReferenceRow>& reference,
                            const std::filesystem::path& reference_file, const PoolOptions& pool,
                            std::ostream& log);

// fidelity.md (the table, then the figures), fidelity.json, and
// campaign.png with its gnuplot script and data (fidelity_figures.cc).
void write_fidelity(const FidelityReport& r, const std::filesystem::path& dir);

// The one page of figures; returns its file names (relative to `dir`) that
// were drawn, none when gnuplot is missing.
std::vector<std::string> write_fidelity_figures(const FidelityReport& r,
                                                const std::filesystem::path& dir);

} // namespace cemdem::gap
