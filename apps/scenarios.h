#pragma once
// The scenarios `cemdem run` knows, selected by the top-level parameter
// `scenario`. Each declares its own subsections; all are declared in every run
// so that `print-parameters` lists them and a misspelt name is an error.

#include "apps/deal_parameters.h"
#include "dem/run_options.h"

namespace cemdem {

void declare_all_parameters(DealParameterSet& prm);
void run_scenario(DealParameterSet& prm, const RunOptions& options);

} // namespace cemdem
