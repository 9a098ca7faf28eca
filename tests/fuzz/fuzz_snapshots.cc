// libFuzzer target: snapshot files (snapshots.h5, `cemdem analyze`): the
// listing, then every snapshot it lists (at most 8).

#include "fuzz_input.h"
#include "snapshot/snapshots.h"

#include <hdf5.h>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = cemdem::fuzz::input_file("snapshots.h5", cemdem::fuzz::as_text(data, size));
  cemdem::fuzz::expect_read_or_refusal([&] {
    const auto list = cemdem::list_snapshots(file);
    for (std::size_t k = 0; k < list.size() && k < 8; ++k)
      cemdem::fuzz::expect_read_or_refusal(
          [&] { (void)cemdem::read_snapshot(file, list[k].index); });
  });
  return 0;
}
