// libFuzzer target: the gap tool's reference CSV (gap/reference.h).

#include "fuzz_input.h"
#include "gap/reference.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = cemdem::fuzz::input_file("reference.csv", cemdem::fuzz::as_text(data, size));
  cemdem::fuzz::expect_read_or_refusal([&] { cemdem::gap::read_reference(file); });
  return 0;
}
