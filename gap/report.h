#pragma once
// The diagnosis as a reader gets it: DIR/report.md with its figures
// (gap_bars.png, fingerprints.png, q_axial_strain.png, vs_sigma.png, drawn by
// gnuplot from the data/ beside them) and DIR/gap.json, the same numbers
// machine-readable.

#include "gap/diagnose.h"

#include <filesystem>
#include <string>

namespace cemdem::gap {

// `v` to `digits` significant digits, as the reports print numbers.
std::string significant(double v, int digits = 4);

void write_report(const DiagnosisReport& r, const std::filesystem::path& dir);

} // namespace cemdem::gap
