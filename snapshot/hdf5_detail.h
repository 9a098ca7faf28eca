#pragma once
// RAII handles and typed reads and writes over the HDF5 C API, for the
// snapshot file (snapshot/snapshots.cc, its only user). Every hid_t lives in a
// Handle that closes it; every failing call throws Error naming the file, the
// object and HDF5's own reason (HDF5's automatic error printing is off around
// our calls). The openmpi flavour of HDF5 that deal.II links; private to
// coupling/ (see its CMakeLists.txt).

#include "base/error.h"
#include "dem/vec3.h"

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cemdem::hdf5_detail {

namespace fs = std::filesystem;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is written as 3 doubles");

constexpr unsigned kDeflateLevel = 1; // shuffle + deflate 1: cheap, h5py reads it natively

// ---- errors ---------------------------------------------------------------

// Turns HDF5's automatic error printing off for the scope.
class QuietHdf5 {
public:
  QuietHdf5() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5(const QuietHdf5&) = delete;
  QuietHdf5& operator=(const QuietHdf5&) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The outermost and innermost messages of HDF5's error stack; clears it.
inline std::string hdf5_reason() {
  struct Messages {
    std::string first, last;
  } m;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
        auto& mm = *static_cast<Messages*>(data);
        const std::string d = e->desc ? e->desc : "";
        if (mm.first.empty())
          mm.first = d;
        mm.last = d;
        return 0;
      },
      &m);
  H5Eclear2(H5E_DEFAULT);
  if (m.first == m.last)
    return m.first;
  return m.first + ": " + m.last;
}

[[noreturn]] inline void fail(const fs::path& file, const std::string& what) {
  const std::string why = hdf5_reason();
  throw Error(file.string() + ": " + what + (why.empty() ? "" : " (HDF5: " + why + ")"));
}

// ---- handles --------------------------------------------------------------

class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer c) : id_(id), close_(c) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      close();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  ~Handle() { close(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now; returns the closer's status (0 when there was nothing to close).
  herr_t close() {
    herr_t r = 0;
    if (id_ >= 0 && close_)
      r = close_(id_);
    id_ = H5I_INVALID_HID;
    return r;
  }

private:
  hid_t id_ = H5I_INVALID_HID;
  Closer close_ = nullptr;
};

inline Handle checked(hid_t id, Handle::Closer c, const fs::path& file, const std::string& what) {
  if (id < 0)
    fail(file, what);
  return Handle(id, c);
}

inline void check(herr_t r, const fs::path& file, const std::string& what) {
  if (r < 0)
    fail(file, what);
}

// ---- types ----------------------------------------------------------------

// File type (little-endian standard types) and memory type of a C++ type.
template <typename T>
struct H5Types;
template <>
struct H5Types<double> {
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct H5Types<std::uint64_t> {
  static hid_t file() { return H5T_STD_U64LE; }
  static hid_t mem() { return H5T_NATIVE_UINT64; }
};
template <>
struct H5Types<std::int64_t> {
  static hid_t file() { return H5T_STD_I64LE; }
  static hid_t mem() { return H5T_NATIVE_INT64; }
};
template <>
struct H5Types<std::int32_t> {
  static hid_t file() { return H5T_STD_I32LE; }
  static hid_t mem() { return H5T_NATIVE_INT32; }
};
template <>
struct H5Types<std::uint32_t> {
  static hid_t file() { return H5T_STD_U32LE; }
  static hid_t mem() { return H5T_NATIVE_UINT32; }
};
template <>
struct H5Types<std::uint16_t> {
  static hid_t file() { return H5T_STD_U16LE; }
  static hid_t mem() { return H5T_NATIVE_UINT16; }
};
template <>
struct H5Types<std::uint8_t> {
  static hid_t file() { return H5T_STD_U8LE; }
  static hid_t mem() { return H5T_NATIVE_UINT8; }
};
// Vec3 rows are written as (N,3) arrays of doubles.
template <>
struct H5Types<Vec3> : H5Types<double> {};

template <typename T>
constexpr hsize_t columns() {
  return std::is_same_v<T, Vec3> ? 3 : 1;
}

// Strings are written fixed-length: `length` bytes of UTF-8 and a
// terminating NUL. A variable-length string lives in the file's global heap,
// which carries no checksum in any HDF5 format, and libhdf5 1.10.8 loops or
// allocates gigabytes reading a damaged one (tests/fuzz/hdf5_crashes/); a
// file with no variable-length string has no global heap. The variable-length
// strings of files written before still read (read_string_value).
inline Handle fixed_string_type(std::size_t length, const fs::path& file) {
  Handle t = checked(H5Tcopy(H5T_C_S1), H5Tclose, file, "H5Tcopy");
  check(H5Tset_size(t.get(), length + 1), file, "H5Tset_size");
  check(H5Tset_strpad(t.get(), H5T_STR_NULLTERM), file, "H5Tset_strpad");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), file, "H5Tset_cset");
  return t;
}

inline Handle variable_string_type(const fs::path& file) {
  Handle t = checked(H5Tcopy(H5T_C_S1), H5Tclose, file, "H5Tcopy");
  check(H5Tset_size(t.get(), H5T_VARIABLE), file, "H5Tset_size");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), file, "H5Tset_cset");
  return t;
}

// A scalar string of the stored `type`, fixed or variable length, read by
// `read(memory_type, buffer)` (H5Aread or H5Dread of the attribute or
// dataset). A fixed length longer than the file is damage, refused before
// anything is allocated.
template <typename Read>
std::string read_string_value(hid_t type, const fs::path& file, const std::string& what,
                              Read&& read) {
  if (H5Tis_variable_str(type) > 0) {
    Handle mt = variable_string_type(file);
    char* s = nullptr;
    check(read(mt.get(), static_cast<void*>(&s)), file, what);
    std::string out(s ? s : "");
    H5free_memory(s);
    return out;
  }
  const std::size_t size = H5Tget_size(type);
  std::error_code ec;
  const std::uintmax_t file_size = fs::file_size(file, ec);
  if (size == 0 || ec || size > file_size)
    fail(file, what + ": a string of " + std::to_string(size) + " bytes (damaged)");
  Handle mt = checked(H5Tcopy(H5T_C_S1), H5Tclose, file, "H5Tcopy");
  check(H5Tset_size(mt.get(), size), file, "H5Tset_size");
  // libhdf5 converts no character set into another.
  const H5T_cset_t cset = H5Tget_cset(type);
  if (cset != H5T_CSET_ASCII && cset != H5T_CSET_UTF8)
    fail(file, what + ": a string in an unknown character set (damaged)");
  check(H5Tset_cset(mt.get(), cset), file, "H5Tset_cset");
  std::string out(size, '\0');
  check(read(mt.get(), static_cast<void*>(out.data())), file, what);
  out.resize(std::min(out.size(), out.find('\0')));
  return out;
}

// h5py's boolean: an enum of int8 with members FALSE = 0 and TRUE = 1.
inline Handle bool_type(const fs::path& file) {
  Handle t = checked(H5Tenum_create(H5T_NATIVE_INT8), H5Tclose, file, "H5Tenum_create");
  const signed char f = 0, tr = 1;
  check(H5Tenum_insert(t.get(), "FALSE", &f), file, "H5Tenum_insert");
  check(H5Tenum_insert(t.get(), "TRUE", &tr), file, "H5Tenum_insert");
  return t;
}

// ---- attributes -----------------------------------------------------------

inline void write_attribute_raw(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type,
                                const void* data, hsize_t n, bool scalar, const fs::path& file) {
  Handle space =
      scalar ? checked(H5Screate(H5S_SCALAR), H5Sclose, file, "H5Screate")
             : checked(H5Screate_simple(1, &n, nullptr), H5Sclose, file, "H5Screate_simple");
  Handle a =
      checked(H5Acreate2(obj, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, file, "cannot create attribute '" + name + "'");
  check(H5Awrite(a.get(), mem_type, data), file, "cannot write attribute '" + name + "'");
}

template <typename T>
void write_attribute(hid_t obj, const std::string& name, const T& v, const fs::path& file) {
  write_attribute_raw(obj, name, H5Types<T>::file(), H5Types<T>::mem(), &v, 1, true, file);
}

inline void write_attribute(hid_t obj, const std::string& name, const std::string& v,
                            const fs::path& file) {
  Handle t = fixed_string_type(v.size(), file);
  write_attribute_raw(obj, name, t.get(), t.get(), v.c_str(), 1, true, file);
}

inline void write_json_attribute(hid_t obj, const std::string& name, const nlohmann::json& v,
                                 const fs::path& file) {
  using J = nlohmann::json;
  switch (v.type()) {
  case J::value_t::string:
    write_attribute(obj, name, v.get<std::string>(), file);
    return;
  case J::value_t::boolean: {
    Handle t = bool_type(file);
    const signed char b = v.get<bool>() ? 1 : 0;
    write_attribute_raw(obj, name, t.get(), t.get(), &b, 1, true, file);
    return;
  }
  case J::value_t::number_integer:
    write_attribute(obj, name, v.get<std::int64_t>(), file);
    return;
  case J::value_t::number_unsigned:
    write_attribute(obj, name, v.get<std::uint64_t>(), file);
    return;
  case J::value_t::number_float:
    write_attribute(obj, name, v.get<double>(), file);
    return;
  case J::value_t::array: {
    const bool numbers =
        !v.empty() && std::all_of(v.begin(), v.end(), [](const J& e) { return e.is_number(); });
    const bool integers =
        numbers && std::all_of(v.begin(), v.end(), [](const J& e) {
          return e.is_number_integer() &&
                 !(e.is_number_unsigned() &&
                   e.get<std::uint64_t>() >
                       static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()));
        });
    if (integers) {
      std::vector<std::int64_t> a;
      for (const J& e : v)
        a.push_back(e.get<std::int64_t>());
      write_attribute_raw(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, a.data(), a.size(), false,
                          file);
      return;
    }
    if (numbers) {
      std::vector<double> a;
      for (const J& e : v)
        a.push_back(e.get<double>());
      write_attribute_raw(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, a.data(), a.size(), false,
                          file);
      return;
    }
    break;
  }
  default:
    break;
  }
  write_attribute(obj, name, v.dump(), file); // null, empty or mixed arrays: JSON text
}

// Objects flattened: {"a": {"b": 1}} -> "a.b" = 1.
inline void flatten(const nlohmann::json& j, const std::string& prefix,
                    std::vector<std::pair<std::string, const nlohmann::json*>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object() && !it->empty())
      flatten(*it, key, out);
    else
      out.emplace_back(key, &*it);
  }
}

// The names of every attribute of `obj`.
inline std::vector<std::string> attribute_names(hid_t obj, const fs::path& file) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  check(H5Aiterate2(
            obj, H5_INDEX_NAME, H5_ITER_INC, &idx,
            [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
              static_cast<std::vector<std::string>*>(data)->emplace_back(name);
              return 0;
            },
            &names),
        file, "cannot list attributes");
  return names;
}

// A numeric attribute of `n` values as JSON: one value when the dataspace is
// scalar, else an array.
template <typename V>
nlohmann::json packed(const std::vector<V>& values, bool scalar) {
  if (scalar && values.size() == 1)
    return static_cast<V>(values[0]);
  return values;
}

// A 1-byte enum attribute: h5py's bool (int8 FALSE/TRUE), or any other as its
// integer value; null for other enums.
inline nlohmann::json read_enum_attribute(hid_t a, hid_t type, std::size_t n, bool scalar,
                                          const fs::path& file, const std::string& what) {
  if (H5Tget_size(type) != 1 || n == 0)
    return nullptr;
  Handle mt =
      checked(H5Tget_native_type(type, H5T_DIR_ASCEND), H5Tclose, file, "H5Tget_native_type");
  std::vector<signed char> raw(n);
  check(H5Aread(a, mt.get(), raw.data()), file, what);
  char member[8] = {};
  const bool is_bool = H5Tget_nmembers(type) == 2 &&
                       H5Tenum_nameof(type, &raw[0], member, sizeof member) >= 0 &&
                       (std::string(member) == "TRUE" || std::string(member) == "FALSE");
  H5Eclear2(H5E_DEFAULT);
  if (is_bool) {
    std::vector<bool> v;
    for (signed char c : raw)
      v.push_back(c != 0);
    return packed(v, scalar);
  }
  return packed(std::vector<int>(raw.begin(), raw.end()), scalar);
}

// One attribute of `obj` as JSON (null for a type we never write).
inline nlohmann::json read_attribute(hid_t obj, const std::string& name, const fs::path& file) {
  Handle a = checked(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, file,
                     "cannot open attribute '" + name + "'");
  Handle type = checked(H5Aget_type(a.get()), H5Tclose, file, "H5Aget_type");
  Handle space = checked(H5Aget_space(a.get()), H5Sclose, file, "H5Aget_space");
  const H5S_class_t sclass = H5Sget_simple_extent_type(space.get());
  if (sclass == H5S_NULL)
    return nullptr;
  const bool scalar = sclass == H5S_SCALAR;
  const hssize_t npoints = H5Sget_simple_extent_npoints(space.get());
  if (npoints < 0)
    fail(file, "attribute '" + name + "': bad dataspace");
  const auto n = static_cast<std::size_t>(npoints);
  const std::string what = "cannot read attribute '" + name + "'";
  switch (H5Tget_class(type.get())) {
  case H5T_STRING:
    if (!scalar)
      return nullptr; // arrays of strings: never written by us
    return read_string_value(type.get(), file, what,
                             [&](hid_t mt, void* buf) { return H5Aread(a.get(), mt, buf); });
  case H5T_INTEGER:
    if (H5Tget_sign(type.get()) == H5T_SGN_NONE) {
      std::vector<std::uint64_t> v(n);
      check(H5Aread(a.get(), H5T_NATIVE_UINT64, v.data()), file, what);
      return packed(v, scalar);
    } else {
      std::vector<std::int64_t> v(n);
      check(H5Aread(a.get(), H5T_NATIVE_INT64, v.data()), file, what);
      return packed(v, scalar);
    }
  case H5T_FLOAT: {
    std::vector<double> v(n);
    check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()), file, what);
    return packed(v, scalar);
  }
  case H5T_ENUM:
    return read_enum_attribute(a.get(), type.get(), n, scalar, file, what);
  default:
    return nullptr;
  }
}

// Every attribute of `obj` as flat JSON.
inline nlohmann::json read_attributes(hid_t obj, const fs::path& file) {
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& name : attribute_names(obj, file))
    out[name] = read_attribute(obj, name, file);
  return out;
}

// ---- datasets -------------------------------------------------------------

// A dataset of `rows` x `cols` elements (rank 0: a scalar, 1: cols == 1, else 2),
// shuffled and deflated in chunks of at most ~1 MiB when it has rows. Each
// deflated chunk carries a Fletcher-32 checksum, checked before it is
// inflated: libhdf5 reads a damaged deflated chunk past its buffers
// (tests/fuzz/hdf5_crashes).
inline void write_dataset_raw(hid_t group, const char* name, hid_t file_type, hid_t mem_type,
                              std::size_t element_bytes, const void* data, int rank, hsize_t rows,
                              hsize_t cols, const char* units, const fs::path& file,
                              hid_t lcpl = H5P_DEFAULT) {
  const hsize_t dims[2] = {rows, cols};
  Handle space = rank == 0 ? checked(H5Screate(H5S_SCALAR), H5Sclose, file, "H5Screate")
                           : checked(H5Screate_simple(rank, dims, nullptr), H5Sclose, file,
                                     "H5Screate_simple");
  Handle dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, file, "H5Pcreate");
  if (rank > 0 && rows > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    const hsize_t row_bytes = cols * element_bytes;
    const hsize_t chunk[2] = {std::min<hsize_t>(rows, std::max<hsize_t>(1, (1u << 20) / row_bytes)),
                              cols};
    check(H5Pset_chunk(dcpl.get(), rank, chunk), file, "H5Pset_chunk");
    check(H5Pset_shuffle(dcpl.get()), file, "H5Pset_shuffle");
    check(H5Pset_deflate(dcpl.get(), kDeflateLevel), file, "H5Pset_deflate");
    check(H5Pset_fletcher32(dcpl.get()), file, "H5Pset_fletcher32");
  }
  Handle ds =
      checked(H5Dcreate2(group, name, file_type, space.get(), lcpl, dcpl.get(), H5P_DEFAULT),
              H5Dclose, file, std::string("cannot create dataset ") + name);
  if (rank == 0 || rows > 0)
    check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), file,
          std::string("cannot write dataset ") + name);
  if (units)
    write_attribute(ds.get(), "units", std::string(units), file);
}

template <typename T>
void write_dataset(hid_t group, const char* name, const std::vector<T>& data, const char* units,
                   const fs::path& file) {
  constexpr hsize_t cols = columns<T>();
  write_dataset_raw(group, name, H5Types<T>::file(), H5Types<T>::mem(), sizeof(T) / cols,
                    data.data(), cols == 1 ? 1 : 2, data.size(), cols, units, file);
}

// The rows of a dataset are allocated before they are read: a damaged row
// count must not make that an exabyte (found by fuzz_snapshots:
// std::bad_alloc). Deflate compresses at most 1032:1 (RFC 1951), so the
// stored bytes bound the rows; 1 MiB more allows for an uncompressed
// dataset's fill. Throws naming the file and the dataset `what`.
inline void check_stored_rows(hid_t ds, hsize_t rows, std::size_t row_bytes, const fs::path& file,
                              const std::string& what) {
  const hsize_t stored = H5Dget_storage_size(ds);
  if (rows > 0 && (rows > (hsize_t(1) << 40) / row_bytes ||
                   rows * row_bytes > 1032 * stored + (hsize_t(1) << 20)))
    throw Error(file.string() + ": dataset " + what + " claims " + std::to_string(rows) +
                " rows in " + std::to_string(stored) + " stored bytes (a damaged file)");
}

// Reads dataset `name` of `group` (1-D, or (N,3) for Vec3).
template <typename T>
std::vector<T> read_dataset(hid_t group, const std::string& where, const char* name,
                            const fs::path& file) {
  const std::string what = where + "/" + name;
  Handle ds =
      checked(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose, file, "cannot open dataset " + what);
  Handle space = checked(H5Dget_space(ds.get()), H5Sclose, file, "H5Dget_space");
  constexpr hsize_t cols = columns<T>();
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 0};
  if (rank != (cols == 1 ? 1 : 2) || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 ||
      (cols > 1 && dims[1] != cols))
    throw Error(file.string() + ": dataset " + what + " has the wrong shape");
  check_stored_rows(ds.get(), dims[0], sizeof(T), file, what);
  std::vector<T> v(dims[0]);
  if (dims[0] > 0)
    check(H5Dread(ds.get(), H5Types<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), file,
          "cannot read dataset " + what);
  return v;
}

inline bool has_link(hid_t group, const char* name) {
  return H5Lexists(group, name, H5P_DEFAULT) > 0;
}

inline std::string group_name(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", index);
  return name;
}

} // namespace cemdem::hdf5_detail
