#pragma once
// `cemdem gap diagnose`: where a model departs from reference data, which
// unmodelled effect causes it, and how far adding it closes the gap on data
// withheld from the fit.
//
//  1. Where: the baseline model (every effect off) is run on the reference's
//     conditions with replicate specimens; each row's gap is normalised by
//     the combined uncertainty sqrt(u_ref^2 + sem_model^2) and ranked.
//  2. Which: each candidate effect is run at a few magnitudes over its prior
//     on the calibration rows; gap/fit.h fits its magnitude, ranks effects and
//     pairs by evidence, and says "none" or "ambiguous" when it must.
//  3. How far: the chosen effect(s) at the fitted magnitude are run on the
//     held-out rows; their gap before and after, and the shrinkage
//     1 - |after| / |before|.
// The same inputs give the same report; runs are cached (gap/run_pool.h).

#include "gap/campaign.h"
#include "gap/fit.h"
#include "gap/model_values.h"
#include "gap/reference.h"
#include "gap/run_pool.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace cemdem::gap {

// A candidate effect as the diagnosis sees it (built from the registry of
// dem/effects by gap/candidates.h).
struct CandidateEffect {
  std::string name;
  std::string magnitude_path, unit; // the parameter a magnitude sets, and its unit
  double prior_low = 0, prior_high = 1;
  bool binary = false;
  bool cement_only = false; // acts through the cement: inert in uncemented runs
  std::string summary;
  std::function<std::vector<std::string>(double)> settings; // --set lines at a magnitude
};

struct DiagnoseOptions {
  std::filesystem::path reference;
  std::vector<std::string> effects; // names; empty: every registered effect
  std::string calibrate_on, hold_out;
  std::filesystem::path output;
  PoolOptions pool;
};

// One reference row through the diagnosis.
struct RowResult {
  ReferenceRow row;
  bool calibrate = true;
  ModelValue baseline;
  ModelValue fitted; // measured at the fitted magnitude (held-out rows), when run
  bool fitted_measured = false;
  double predicted = 0;                 // the fit's prediction at the fitted magnitude (every row)
  double gap_before = 0, gap_after = 0; // normalised residuals (fit.h residual())
};

struct DiagnosisReport {
  std::vector<RowResult> rows;
  std::vector<CandidateEffect> candidates;                  // those whose runs all finished
  std::vector<std::pair<std::string, std::string>> dropped; // effect, why its runs failed
  std::vector<Response> responses;                          // of the candidates, in order
  Diagnosis diagnosis;
  std::vector<std::string> chosen;       // the effects run on the held-out rows
  std::vector<double> chosen_magnitudes; // at their fitted magnitudes
  std::vector<std::filesystem::path> baseline_dirs, fitted_dirs; // replicate 0, per row
  std::size_t runs_made = 0, runs_reused = 0;
  double wall_time = 0;
  std::string calibrate_on, hold_out;
};

// The fit's view of a reference row (fit.h): its kind, value and σ.
TargetKind target_kind(ReferenceKind k);
Target target_of(const ReferenceRow& row, bool calibrate);

DiagnosisReport run_diagnosis(const Campaign& campaign, const std::vector<ReferenceRow>& reference,
                              const std::vector<CandidateEffect>& effects,
                              const DiagnoseOptions& options, std::ostream& log);

nlohmann::json to_json(const DiagnosisReport& r);

} // namespace cemdem::gap
