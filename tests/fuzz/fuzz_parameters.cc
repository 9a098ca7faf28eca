// libFuzzer target: a parameter file and its --set overrides, as `cemdem run`
// reads them. Input: the .prm text, then optionally a NUL byte and one
// override "section/name=value" per line.
//
// Declaring every parameter costs about as much as parsing a file, so the
// parameters are declared once; before each input every entry is set back
// to its default by parsing the defaults as deal.II prints them (checked
// once against a fresh declaration, so that each input is read as the
// program reads it).

#include "apps/deal_parameters.h"
#include "apps/scenarios.h"
#include "fuzz_input.h"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <vector>

namespace {

struct Declared {
  cemdem::DealParameterSet prm;
  std::string defaults; // every entry at its default, ShortPRM

  Declared() {
    cemdem::declare_all_parameters(prm);
    defaults = prm.values();
    const std::string fresh = prm.json();
    reset();
    if (prm.json() != fresh) {
      std::fprintf(stderr, "fuzz_parameters: parsing the printed defaults does not restore them\n");
      std::abort();
    }
  }

  void reset() { prm.restore(defaults); }
};

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Declared declared;
  const std::string_view all = cemdem::fuzz::as_text(data, size);
  const std::size_t nul = all.find('\0');
  const auto file = cemdem::fuzz::input_file("case.prm", all.substr(0, nul));
  std::vector<std::string> overrides;
  if (nul != std::string_view::npos) {
    std::istringstream in{std::string(all.substr(nul + 1))};
    for (std::string line; std::getline(in, line);)
      overrides.push_back(line);
  }
  declared.reset();
  // parse() ends by reading the whole tree back (summary.json's and the
  // checkpoint identity's JSON): no second read here.
  cemdem::fuzz::expect_read_or_refusal([&] { declared.prm.parse(file.string(), overrides); });
  return 0;
}
