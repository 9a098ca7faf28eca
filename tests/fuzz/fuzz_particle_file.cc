// libFuzzer target: the particle CSV of the "particles from file" scenario.

#include "dem/particle_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = cemdem::fuzz::input_file("particles.csv", cemdem::fuzz::as_text(data, size));
  cemdem::fuzz::expect_read_or_refusal([&] { cemdem::read_particle_file(file, 3); });
  return 0;
}
