#pragma once
// `cemdem gap twin`: reference data made by the model itself with effects
// hidden in it and noise on top, to prove the diagnosis blind. The twin's
// specimens are other seeds than the diagnosis' replicates (the campaign's
// seed + 1000 + k), so the diagnosis never sees the twin's own specimens.

#include "gap/campaign.h"
#include "gap/diagnose.h"
#include "gap/reference.h"

#include <filesystem>
#include <string>
#include <vector>

namespace cemdem::gap {

struct TwinEffect {
  std::string name;
  double magnitude = 0;
};

struct TwinOptions {
  std::vector<TwinEffect> effects; // the hidden truth (may be empty: a null twin)
  double noise = 0.05;             // relative 1σ noise on each value [-]
  unsigned long seed = 1;          // of the noise
  int replicates = 1;              // twin specimens averaged per value
  std::filesystem::path output;    // the reference CSV; the truth goes to OUTPUT.truth.json
  PoolOptions pool;
};

// Parses "NAME=MAGNITUDE"; throws Error naming the option.
TwinEffect parse_twin_effect(const std::string& text);

// The rows of `conditions` (a reference file: its conditions, observables and
// sources are kept, its values replaced) with the model's values under the
// hidden effects plus noise; kind becomes `value`, the uncertainty the noise's
// 1σ (at least 1e-3 of the value's unit for a value near zero) combined with
// the standard error of the twin's own specimens.
std::vector<ReferenceRow> make_twin(const Campaign& campaign,
                                    const std::vector<ReferenceRow>& conditions,
                                    const std::vector<CandidateEffect>& effects,
                                    const TwinOptions& options, std::ostream& log);

} // namespace cemdem::gap
