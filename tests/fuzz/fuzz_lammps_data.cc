// libFuzzer target: LAMMPS/LIGGGHTS data files (bench --packing, packings).

#include "dem/lammps_data.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = cemdem::fuzz::input_file("packing.data", cemdem::fuzz::as_text(data, size));
  cemdem::fuzz::expect_read_or_refusal([&] {
    const cemdem::LammpsData d = cemdem::read_lammps_data(file.string());
    cemdem::Particles p;
    cemdem::add_to_particles(d, p, 0);
  });
  return 0;
}
