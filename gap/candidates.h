#pragma once
// The candidate effects of a diagnosis: the registry of dem/effects as the
// gap tool sees it.

#include "gap/diagnose.h"

#include <string>
#include <vector>

namespace cemdem::gap {

// Every registered effect, or those named (in the order named); throws Error
// naming an unknown one.
std::vector<CandidateEffect> candidate_effects(const std::vector<std::string>& names = {});

} // namespace cemdem::gap
