#pragma once
// Reference data for the gap tool: laboratory results (or a twin's synthetic
// ones) as rows of a CSV file, each an observable in a test condition.
//
// Format (gap/README.md has the full table). One header line naming the
// columns, in any order; then one row per finding:
//
//   test                triaxial | isotropic vs | shear vs (a campaign's test names)
//   cement_content      cement mass over grain mass [-] (0.05 = 5 %)
//   confining_pressure  σ3 of the test [Pa]; several, ';'-separated, for an
//                       observable across pressures (cohesion, friction_angle)
//   history             LBC | CBL (load before / cement before loading); empty:
//                       the campaign's template decides
//   observable          a name of gap/observables.h, or NAME_over_uncemented
//   value               the value or the bound [SI, the observable's unit]
//   uncertainty         its 1σ [same unit], > 0
//   kind                value | lower bound | upper bound
//   source              where it comes from (quoted if it holds commas)
//
// A qualitative finding is a bound: "the specimen contracts" is
// volumetric_strain_end lower bound 0 (compression positive). Blank lines and
// lines starting with '#' are comments.

#include <filesystem>
#include <string>
#include <vector>

namespace cemdem::gap {

enum class ReferenceKind { value, lower_bound, upper_bound };
const char* to_string(ReferenceKind k);

// The condition of a test: what a campaign turns into a run.
struct Condition {
  std::string test;                       // campaign test name
  double cement_content = 0;              // [-]
  std::vector<double> confining_pressure; // [Pa], increasing, at least one
  std::string history;                    // "LBC", "CBL" or ""

  // "triaxial cc=0.05 p=100 kPa LBC" (for ids and reports).
  std::string label() const;
  bool operator==(const Condition&) const = default;
};

struct ReferenceRow {
  Condition condition;
  std::string observable;
  double value = 0;
  double uncertainty = 0;
  ReferenceKind kind = ReferenceKind::value;
  std::string source;
  int line = 0; // in the file, for messages

  // "triaxial cc=0.05 p=100 kPa LBC | q_peak"
  std::string id() const;
};

// Reads and checks a reference file; throws Error "FILE:LINE: column C: why"
// on the first problem (unknown column, missing value, non-finite number,
// uncertainty <= 0, unknown kind or history, unknown observable).
std::vector<ReferenceRow> read_reference(const std::filesystem::path& file);

// The same from text (for tests and for files already in memory); `name`
// stands for the file in messages.
std::vector<ReferenceRow> parse_reference(const std::string& text, const std::string& name);

// Writes rows in the format above (atomically), with a header comment.
void write_reference(const std::filesystem::path& file, const std::vector<ReferenceRow>& rows,
                     const std::string& comment);

// Splits one CSV line (RFC 4180 quotes, "" inside quotes); throws on an open quote.
std::vector<std::string> split_csv_line(const std::string& line);

} // namespace cemdem::gap
