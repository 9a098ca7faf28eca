// libFuzzer target: checkpoint files (--restart). Opens the archive as a
// restart does (triaxial/run_checkpoint.h, with the parameters the file says
// it was written with, so that the identity check passes), reads the stage
// loop, then every dataset of the file as every archive kind, scalar and
// array: a reader must refuse each mismatch with cemdem::Error.

#include "fuzz_input.h"
#include "snapshot/hdf5_archive.h"
#include "triaxial/run_checkpoint.h"
#include "triaxial/stages.h"

#include <hdf5.h>

#include <string>
#include <vector>

namespace {

// Names of every link in the file (the harness's own look: the archive has
// no listing). A file HDF5 cannot open lists nothing.
std::vector<std::string> all_names(const std::filesystem::path& path) {
  std::vector<std::string> names;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    return names;
  H5Lvisit(
      f, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
        auto& v = *static_cast<std::vector<std::string>*>(out);
        v.emplace_back(name);
        return v.size() < 500 ? 0 : 1;
      },
      &names);
  H5Fclose(f);
  return names;
}

template <typename T>
void read_as(const cemdem::StateArchive& a, const std::string& name) {
  cemdem::fuzz::expect_read_or_refusal([&] { (void)a.get_array<T>(name); });
  cemdem::fuzz::expect_read_or_refusal([&] { (void)a.get_scalar<T>(name); });
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = cemdem::fuzz::input_file("checkpoint.h5", cemdem::fuzz::as_text(data, size));
  std::unique_ptr<cemdem::Hdf5Archive> a;
  cemdem::fuzz::expect_read_or_refusal([&] { a = cemdem::Hdf5Archive::open(file); });
  if (!a)
    return 0;
  cemdem::fuzz::expect_read_or_refusal([&] {
    const auto parameters = nlohmann::json::parse(a->get_string("case/parameters"), nullptr, false);
    if (!parameters.is_discarded())
      (void)cemdem::open_checkpoint(file, parameters);
  });
  cemdem::fuzz::expect_read_or_refusal([&] { cemdem::StageLoop().load(*a); });
  for (const std::string& name : all_names(file)) {
    read_as<double>(*a, name);
    read_as<std::uint64_t>(*a, name);
    read_as<std::int32_t>(*a, name);
    read_as<std::uint32_t>(*a, name);
    read_as<std::uint8_t>(*a, name);
    read_as<std::uint16_t>(*a, name);
    read_as<cemdem::Vec3>(*a, name);
    cemdem::fuzz::expect_read_or_refusal([&] { (void)a->get_string(name); });
  }
  return 0;
}
