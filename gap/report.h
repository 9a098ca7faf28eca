#pragma once
// The diagnosis as a reader gets it: DIR/report.md with its figures
// (gap_bars.png, fingerprints.png, q_axial_strain.png, vs_sigma.png, drawn by
// gnuplot from the data/ beside them) and DIR/gap.json, the same numbers
// machine-readable.

#include "gap/diagnose.h"

#include <filesystem>

namespace cemdem::gap {

void write_report(const DiagnosisReport& r, const std::filesystem::path& dir);

} // namespace cemdem::gap
