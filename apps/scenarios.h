#pragma once
// The scenarios `cemdem run` knows, selected by the top-level parameter
// `scenario`. Each declares its own subsections; all are declared in every run
// so that `print-parameters` lists them and a misspelt name is an error.

#include "dem/parameters.h"
#include "dem/run_options.h"

namespace cemdem {

void declare_all_parameters(ParameterSet& prm);
void run_scenario(ParameterSet& prm, const RunOptions& options);

} // namespace cemdem
