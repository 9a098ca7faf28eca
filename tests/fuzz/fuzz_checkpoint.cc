// libFuzzer target: checkpoint files (--restart). Opens the archive as a
// restart does (triaxial/run_checkpoint.h, with the parameters the file says
// it was written with, so that the identity check passes), reads the stage
// loop, then every dataset of the file: as the kind its HDF5 type suggests,
// scalar and array, and as one other kind (a different one for each dataset,
// so that every mismatch path is taken): a reader must refuse each mismatch
// with cemdem::Error. Reading each dataset as all eight kinds found nothing
// more and cost five times as much per input (an H5Dopen under ASan each).

#include "fuzz_input.h"
#include "snapshot/hdf5_archive.h"
#include "triaxial/run_checkpoint.h"
#include "triaxial/stages.h"

#include <hdf5.h>

#include <string>
#include <vector>

namespace {

using cemdem::ArchiveKind;

constexpr int kKinds = 8;

// The archive kind a dataset's HDF5 type suggests (strings, 8-byte floats,
// integers by size and sign), only to choose which reads to try: a wrong
// guess is one more refusal. Unknown types guess f64.
ArchiveKind guess_kind(hid_t ds) {
  const hid_t type = H5Dget_type(ds);
  const hid_t space = H5Dget_space(ds);
  ArchiveKind k = ArchiveKind::f64;
  if (type >= 0 && space >= 0) {
    const std::size_t size = H5Tget_size(type);
    const bool sign = H5Tget_sign(type) == H5T_SGN_2;
    switch (H5Tget_class(type)) {
    case H5T_STRING:
      k = ArchiveKind::string;
      break;
    case H5T_FLOAT:
      k = H5Sget_simple_extent_ndims(space) == 2 ? ArchiveKind::vec3 : ArchiveKind::f64;
      break;
    case H5T_INTEGER:
      k = size == 8   ? ArchiveKind::u64
          : size == 4 ? (sign ? ArchiveKind::i32 : ArchiveKind::u32)
          : size == 2 ? ArchiveKind::u16
                      : ArchiveKind::u8;
      break;
    default:
      break;
    }
  }
  if (type >= 0)
    H5Tclose(type);
  if (space >= 0)
    H5Sclose(space);
  return k;
}

struct Entry {
  std::string name;
  ArchiveKind kind;
};

// Every dataset of the file with its guessed kind (the harness's own look:
// the archive has no listing), from the first 500 links (a mutated file's
// links can form a cycle with no dataset in it). A file HDF5 cannot open
// lists nothing.
std::vector<Entry> all_datasets(const std::filesystem::path& path) {
  struct Visit {
    std::vector<Entry> entries;
    int links = 0;
  } visit;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    return {};
  H5Lvisit(
      f, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t group, const char* name, const H5L_info_t*, void* out) -> herr_t {
        auto& v = *static_cast<Visit*>(out);
        const hid_t ds = H5Dopen2(group, name, H5P_DEFAULT);
        if (ds >= 0) {
          v.entries.push_back({name, guess_kind(ds)});
          H5Dclose(ds);
        }
        H5Eclear2(H5E_DEFAULT);
        return ++v.links < 500 ? 0 : 1;
      },
      &visit);
  H5Fclose(f);
  return visit.entries;
}

template <typename T>
void read_as(const cemdem::StateArchive& a, const std::string& name) {
  cemdem::fuzz::expect_read_or_refusal([&] { (void)a.get_array<T>(name); });
  cemdem::fuzz::expect_read_or_refusal([&] { (void)a.get_scalar<T>(name); });
}

void read_as(const cemdem::StateArchive& a, const std::string& name, ArchiveKind kind) {
  switch (kind) {
  case ArchiveKind::f64:
    return read_as<double>(a, name);
  case ArchiveKind::u64:
    return read_as<std::uint64_t>(a, name);
  case ArchiveKind::i32:
    return read_as<std::int32_t>(a, name);
  case ArchiveKind::u32:
    return read_as<std::uint32_t>(a, name);
  case ArchiveKind::u8:
    return read_as<std::uint8_t>(a, name);
  case ArchiveKind::u16:
    return read_as<std::uint16_t>(a, name);
  case ArchiveKind::vec3:
    return read_as<cemdem::Vec3>(a, name);
  case ArchiveKind::string:
    cemdem::fuzz::expect_read_or_refusal([&] { (void)a.get_string(name); });
    return;
  }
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
  const std::vector<Entry> entries = all_datasets(file);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    read_as(*a, e.name, e.kind);
    const int other =
        (static_cast<int>(e.kind) + 1 + static_cast<int>((i + size) % (kKinds - 1))) % kKinds;
    read_as(*a, e.name, static_cast<ArchiveKind>(other));
  }
  return 0;
}
