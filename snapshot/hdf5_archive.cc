#include "snapshot/hdf5_archive.h"

#include "dem/atomic_file.h"
#include "snapshot/hdf5_detail.h"
#include "snapshot/hdf5_driver.h"

#include <system_error>

namespace cemdem {

using namespace hdf5_detail;

namespace {

constexpr const char* kFormat = "cemdem-checkpoint";
// 2: strings fixed-length (hdf5_detail.h, fixed_string_type); 1, whose
// strings are variable-length, still reads.
constexpr std::uint64_t kVersion = 2;
constexpr std::uint64_t kOldestVersion = 1;

struct Types {
  hid_t file, mem;
};

Types types_of(ArchiveKind k) {
  switch (k) {
  case ArchiveKind::f64:
  case ArchiveKind::vec3:
    return {H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE};
  case ArchiveKind::u64:
    return {H5T_STD_U64LE, H5T_NATIVE_UINT64};
  case ArchiveKind::i32:
    return {H5T_STD_I32LE, H5T_NATIVE_INT32};
  case ArchiveKind::u32:
    return {H5T_STD_U32LE, H5T_NATIVE_UINT32};
  case ArchiveKind::u8:
    return {H5T_STD_U8LE, H5T_NATIVE_UINT8};
  case ArchiveKind::u16:
    return {H5T_STD_U16LE, H5T_NATIVE_UINT16};
  case ArchiveKind::string:
    break;
  }
  throw Error("hdf5 archive: no numeric type for strings");
}

// The archive kind and scalarness a dataset was written as, read from its
// type and shape; kind = string for strings. False when it fits none.
bool stored_kind(hid_t ds, ArchiveKind& kind, bool& scalar, std::size_t& n) {
  Handle type(H5Dget_type(ds), H5Tclose);
  Handle space(H5Dget_space(ds), H5Sclose);
  if (!type.valid() || !space.valid())
    return false;
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 0};
  if (rank < 0 || rank > 2 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0)
    return false;
  const H5T_class_t cls = H5Tget_class(type.get());
  const std::size_t size = H5Tget_size(type.get());
  if (cls == H5T_STRING) {
    kind = ArchiveKind::string;
    scalar = rank == 0;
    n = 1;
    return rank == 0;
  }
  if (cls == H5T_FLOAT && size == 8) {
    if (rank == 2 && dims[1] == 3) {
      kind = ArchiveKind::vec3, scalar = false, n = dims[0];
      return true;
    }
    kind = ArchiveKind::f64;
  } else if (cls == H5T_INTEGER) {
    const bool sign = H5Tget_sign(type.get()) == H5T_SGN_2;
    if (size == 8 && !sign)
      kind = ArchiveKind::u64;
    else if (size == 4 && sign)
      kind = ArchiveKind::i32;
    else if (size == 4 && !sign)
      kind = ArchiveKind::u32;
    else if (size == 2 && !sign)
      kind = ArchiveKind::u16;
    else if (size == 1 && !sign)
      kind = ArchiveKind::u8;
    else
      return false;
  } else {
    return false;
  }
  if (rank == 0) {
    scalar = true, n = 1;
    return true;
  }
  if (rank == 1) {
    scalar = false, n = dims[0];
    return true;
  }
  return false;
}

} // namespace

struct Hdf5Archive::Impl {
  fs::path path, part;
  bool writing = false;
  bool committed = false;
  Handle file;
  Handle lcpl;
};

Hdf5Archive::Hdf5Archive(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Hdf5Archive::~Hdf5Archive() {
  if (impl_ && impl_->writing && !impl_->committed) {
    impl_->file.close();
    std::error_code ec;
    fs::remove(impl_->part, ec);
  }
}

std::unique_ptr<Hdf5Archive> Hdf5Archive::create(const fs::path& path) {
  QuietHdf5 quiet;
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->part = path;
  impl->part += ".part";
  impl->writing = true;
  impl->file = create_checked(impl->part);
  impl->lcpl = checked(H5Pcreate(H5P_LINK_CREATE), H5Pclose, impl->part, "H5Pcreate");
  check(H5Pset_create_intermediate_group(impl->lcpl.get(), 1), impl->part,
        "H5Pset_create_intermediate_group");
  write_attribute(impl->file.get(), "format", std::string(kFormat), impl->part);
  write_attribute(impl->file.get(), "version", kVersion, impl->part);
  check_io(impl->file.get(), impl->part);
  return std::unique_ptr<Hdf5Archive>(new Hdf5Archive(std::move(impl)));
}

std::unique_ptr<Hdf5Archive> Hdf5Archive::open(const fs::path& path) {
  QuietHdf5 quiet;
  if (!fs::is_regular_file(path))
    throw Error(path.string() + ": no such checkpoint file");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->part = path;
  const hid_t f = H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    H5Eclear2(H5E_DEFAULT);
    throw Error(path.string() + ": not a cemdem checkpoint (not an HDF5 file)");
  }
  impl->file = Handle(f, H5Fclose);
  const nlohmann::json attrs = read_attributes(f, path);
  if (!attrs.contains("format") || attrs["format"] != kFormat)
    throw Error(path.string() + ": not a cemdem checkpoint (no format = \"" + kFormat +
                "\" attribute)");
  const nlohmann::json version = attrs.value("version", nlohmann::json());
  if (!version.is_number_unsigned() || version.get<std::uint64_t>() < kOldestVersion ||
      version.get<std::uint64_t>() > kVersion)
    throw Error(path.string() + ": checkpoint version " +
                (version.is_null() ? std::string("?") : version.dump()) +
                " is not one this program reads (" + std::to_string(kOldestVersion) + " to " +
                std::to_string(kVersion) + ")");
  return std::unique_ptr<Hdf5Archive>(new Hdf5Archive(std::move(impl)));
}

void Hdf5Archive::commit() {
  if (!impl_->writing || impl_->committed)
    return;
  QuietHdf5 quiet;
  // On disk and synced before it takes the name: a process killed at any
  // moment leaves the previous checkpoint or this one, whole.
  check(H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL), impl_->part, "cannot flush");
  commit_io(impl_->file.get(), impl_->part, true);
  close_checked(impl_->file, impl_->part);
  std::error_code ec;
  fs::rename(impl_->part, impl_->path, ec);
  if (ec)
    throw WriteError("cannot rename " + impl_->part.string() + " to " + impl_->path.string() +
                         ": " + ec.message(),
                     ec.value());
  impl_->committed = true;
  sync_directory(impl_->path.parent_path());
}

std::string Hdf5Archive::description() const {
  return impl_->path.string();
}
const fs::path& Hdf5Archive::path() const {
  return impl_->path;
}

void Hdf5Archive::write(const std::string& name, ArchiveKind kind, const void* data, std::size_t n,
                        bool scalar, std::string_view units) {
  if (!impl_->writing || impl_->committed)
    throw Error(description() + ": archive is not open for writing");
  QuietHdf5 quiet;
  const Types t = types_of(kind);
  const std::string u(units);
  if (kind == ArchiveKind::vec3) {
    if (scalar)
      write_dataset_raw(impl_->file.get(), name.c_str(), t.file, t.mem, 8, data, 1, 3, 1, u.c_str(),
                        impl_->part, impl_->lcpl.get());
    else
      write_dataset_raw(impl_->file.get(), name.c_str(), t.file, t.mem, 8, data, 2, n, 3, u.c_str(),
                        impl_->part, impl_->lcpl.get());
    check_io(impl_->file.get(), impl_->part);
    return;
  }
  write_dataset_raw(impl_->file.get(), name.c_str(), t.file, t.mem, archive_element_size(kind),
                    data, scalar ? 0 : 1, n, 1, u.c_str(), impl_->part, impl_->lcpl.get());
  check_io(impl_->file.get(), impl_->part);
}

std::size_t Hdf5Archive::count(const std::string& name, ArchiveKind kind, bool scalar) const {
  QuietHdf5 quiet;
  if (!has(name))
    missing(name);
  Handle ds = checked(H5Dopen2(impl_->file.get(), name.c_str(), H5P_DEFAULT), H5Dclose, impl_->path,
                      "cannot open dataset " + name);
  ArchiveKind k{};
  bool sc = false;
  std::size_t n = 0;
  if (!stored_kind(ds.get(), k, sc, n))
    throw Error(description() + ": entry '" + name + "' has a type or shape no archive writes");
  // A Vec3 scalar is stored as a (3,) float64 array.
  if (kind == ArchiveKind::vec3 && scalar && k == ArchiveKind::f64 && !sc && n == 3)
    return 1;
  if (k != kind || sc != scalar)
    mismatch(name, k, sc, kind, scalar);
  // The caller allocates n elements before it reads them.
  if (k != ArchiveKind::string)
    check_stored_rows(ds.get(), n, archive_element_size(k), impl_->path, name);
  return n;
}

void Hdf5Archive::read(const std::string& name, ArchiveKind kind, void* data, std::size_t n) const {
  if (n == 0)
    return;
  QuietHdf5 quiet;
  Handle ds = checked(H5Dopen2(impl_->file.get(), name.c_str(), H5P_DEFAULT), H5Dclose, impl_->path,
                      "cannot open dataset " + name);
  check(H5Dread(ds.get(), types_of(kind).mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), impl_->path,
        "cannot read dataset " + name);
}

std::optional<StateArchive::Shape> Hdf5Archive::shape(const std::string& name) const {
  QuietHdf5 quiet;
  if (!has(name))
    return std::nullopt;
  Handle ds = checked(H5Dopen2(impl_->file.get(), name.c_str(), H5P_DEFAULT), H5Dclose, impl_->path,
                      "cannot open dataset " + name);
  Shape s{};
  if (!stored_kind(ds.get(), s.kind, s.scalar, s.n))
    return std::nullopt;
  return s;
}

void Hdf5Archive::read_range(const std::string& name, ArchiveKind kind, std::size_t first,
                             std::size_t n, void* data) const {
  const std::size_t total = count(name, kind, false);
  if (first + n > total)
    throw Error(description() + ": entry '" + name + "' has " + std::to_string(total) +
                " elements, not " + std::to_string(first + n));
  if (n == 0)
    return;
  QuietHdf5 quiet;
  Handle ds = checked(H5Dopen2(impl_->file.get(), name.c_str(), H5P_DEFAULT), H5Dclose, impl_->path,
                      "cannot open dataset " + name);
  Handle file_space =
      checked(H5Dget_space(ds.get()), H5Sclose, impl_->path, "cannot read dataset " + name);
  const int rank = kind == ArchiveKind::vec3 ? 2 : 1;
  const hsize_t start[2] = {first, 0}, rows[2] = {n, 3};
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, rows, nullptr),
        impl_->path, "cannot select rows of dataset " + name);
  Handle mem_space =
      checked(H5Screate_simple(rank, rows, nullptr), H5Sclose, impl_->path, "H5Screate_simple");
  check(H5Dread(ds.get(), types_of(kind).mem, mem_space.get(), file_space.get(), H5P_DEFAULT, data),
        impl_->path, "cannot read dataset " + name);
}

void Hdf5Archive::write_string(const std::string& name, const std::string& s) {
  if (!impl_->writing || impl_->committed)
    throw Error(description() + ": archive is not open for writing");
  QuietHdf5 quiet;
  const fs::path& file = impl_->part;
  Handle t = fixed_string_type(s.size(), file);
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, file, "H5Screate");
  Handle ds = checked(H5Dcreate2(impl_->file.get(), name.c_str(), t.get(), space.get(),
                                 impl_->lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                      H5Dclose, file, "cannot create dataset " + name);
  check(H5Dwrite(ds.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.c_str()), file,
        "cannot write dataset " + name);
  check_io(impl_->file.get(), file);
}

std::string Hdf5Archive::read_string(const std::string& name) const {
  count(name, ArchiveKind::string, true);
  QuietHdf5 quiet;
  Handle ds = checked(H5Dopen2(impl_->file.get(), name.c_str(), H5P_DEFAULT), H5Dclose, impl_->path,
                      "cannot open dataset " + name);
  Handle type = checked(H5Dget_type(ds.get()), H5Tclose, impl_->path, "H5Dget_type");
  return read_string_value(type.get(), impl_->path, "cannot read dataset " + name,
                           [&](hid_t mt, void* buf) {
                             return H5Dread(ds.get(), mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
                           });
}

bool Hdf5Archive::has(const std::string& name) const {
  QuietHdf5 quiet;
  // Every group on the way must exist for H5Lexists not to fail.
  std::size_t pos = 0;
  while ((pos = name.find('/', pos + 1)) != std::string::npos) {
    const std::string g = name.substr(0, pos);
    if (H5Lexists(impl_->file.get(), g.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
  }
  const bool ok = H5Lexists(impl_->file.get(), name.c_str(), H5P_DEFAULT) > 0;
  H5Eclear2(H5E_DEFAULT);
  return ok;
}

} // namespace cemdem
