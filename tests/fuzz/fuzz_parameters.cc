// libFuzzer target: a parameter file and its --set overrides, as `cemdem run`
// reads them. Input: the .prm text, then optionally a NUL byte and one
// override "section/name=value" per line.

#include "apps/deal_parameters.h"
#include "apps/scenarios.h"
#include "fuzz_input.h"

#include <sstream>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all = cemdem::fuzz::as_text(data, size);
  const std::size_t nul = all.find('\0');
  const auto file = cemdem::fuzz::input_file("case.prm", all.substr(0, nul));
  std::vector<std::string> overrides;
  if (nul != std::string_view::npos) {
    std::istringstream in{std::string(all.substr(nul + 1))};
    for (std::string line; std::getline(in, line);)
      overrides.push_back(line);
  }
  cemdem::fuzz::expect_read_or_refusal([&] {
    cemdem::DealParameterSet prm;
    cemdem::declare_all_parameters(prm);
    prm.parse(file.string(), overrides);
    (void)prm.json();
  });
  return 0;
}
