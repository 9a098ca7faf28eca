#pragma once
// The energy terms of a run as history.csv columns and as JSON: one list of
// names for every scenario.

#include "dem/simulation.h"

#include <nlohmann/json.hpp>

#include <ostream>

namespace cemdem {

// Writes the column names (comma-separated, no leading or trailing comma).
void write_energy_header(std::ostream& o);
void write_energy_row(std::ostream& o, const EnergyBalance& e);
nlohmann::json energy_json(const EnergyBalance& e);

} // namespace cemdem
