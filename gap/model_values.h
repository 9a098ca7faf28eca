#pragma once
// The model's value of a reference row: which runs give it, and how it is
// computed from them (gap/observables.h), per replicate and as a mean with
// its standard error.

#include "gap/campaign.h"
#include "gap/reference.h"

#include <filesystem>
#include <string>
#include <vector>

namespace cemdem::gap {

// A model variant: the baseline (no settings) or effects switched on.
struct Variant {
  std::string label;                 // "baseline", "cement friction = 0.25", ...
  std::vector<std::string> settings; // their --set lines
  // True when the variant acts on cement only: its uncemented runs are the
  // baseline's (no runs are made for them).
  bool cement_only = false;
};

struct ModelValue {
  std::vector<double> replicates;
  double mean = 0;
  double sem = 0; // standard error of the mean (sd / sqrt(n)); 0 for one replicate
};

// The runs of one row: the condition's, and the uncemented condition's for a
// *_over_uncemented ratio.
struct RowRuns {
  std::vector<RunSpec> main, uncemented;
};
RowRuns row_runs(const Campaign& c, const ReferenceRow& row);

// Every request of `row` under `variant`, replicates outermost.
std::vector<RunRequest> row_requests(const Campaign& c, const ReferenceRow& row,
                                     const Variant& variant);

// The row's value from the directories of row_requests (same order).
// Throws Error naming the row and the run when an observable is missing.
ModelValue row_value(const Campaign& c, const ReferenceRow& row,
                     const std::vector<std::filesystem::path>& dirs);

ModelValue mean_of(std::vector<double> values);

} // namespace cemdem::gap
