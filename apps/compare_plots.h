#pragma once
// The figures of a comparison report (PNG through gnuplot, from data files
// and a script kept beside them in the report directory).

#include "apps/compare.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace cemdem {

struct PlotOutcome {
  std::vector<std::string> figures; // file names in the report directory
  std::map<std::string, bool> drawn;
  std::string note; // why figures are missing, empty if gnuplot ran
  bool has(const std::string& f) const {
    const auto it = drawn.find(f);
    return it != drawn.end() && it->second;
  }
};

// Writes data/, compare.gp and runs gnuplot in `out` (which exists).
PlotOutcome draw_plots(const Comparison& c, const std::filesystem::path& out);
// File name of the breakage map of requested strain number k (0-based).
std::string bond_map_file(std::size_t k);
// Whether either run has bonds in the slab of that choice (else no map).
bool has_bond_map(const StrainChoice& ch);

} // namespace cemdem
