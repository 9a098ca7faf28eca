#pragma once
// Named, typed arrays and scalars: the form in which every part of a run
// (particles, pair list, bonds, boundaries, stage loop, output) saves its
// state and takes it back, bit for bit.
//
// Types: double, uint64, int32, uint32, uint8, uint16, Vec3, strings.
// Names are paths ("simulation/particles/x"); `ArchiveScope` prefixes a
// component's names with its own. A value is read back with the type it was
// written with; a missing entry or one of another type throws Error naming
// the entry, so a foreign or older archive cannot be read as if it fitted.
//
// Two back ends: `MemoryArchive` (here; e.g. to resume from the exact state
// before a probe) and the HDF5 checkpoint file (coupling/checkpoint_file.h),
// which writes each entry as a dataset with a "units" attribute.

#include "dem/vec3.h"

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace cemdem {

enum class ArchiveKind : std::uint8_t { f64, u64, i32, u32, u8, u16, vec3, string };

const char* to_string(ArchiveKind k);

template <typename T>
constexpr ArchiveKind archive_kind() {
  if constexpr (std::is_same_v<T, double>)
    return ArchiveKind::f64;
  else if constexpr (std::is_same_v<T, std::uint64_t>)
    return ArchiveKind::u64;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return ArchiveKind::i32;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return ArchiveKind::u32;
  else if constexpr (std::is_same_v<T, std::uint8_t>)
    return ArchiveKind::u8;
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return ArchiveKind::u16;
  else if constexpr (std::is_same_v<T, Vec3>)
    return ArchiveKind::vec3;
  else
    static_assert(!sizeof(T), "type cannot be archived");
}

class StateArchive {
public:
  virtual ~StateArchive() = default;

  // Arrays. `units` is stored with the entry (e.g. "m", "m/s", "1" for a pure
  // number, "" for indices and flags).
  template <typename T>
  void put(std::string_view name, std::span<const T> v, std::string_view units = "") {
    write(full(name), archive_kind<T>(), v.data(), v.size(), false, units);
  }
  template <typename T>
  void put(std::string_view name, const std::vector<T>& v, std::string_view units = "") {
    put(name, std::span<const T>(v), units);
  }
  template <typename T>
  std::vector<T> get_array(std::string_view name) const {
    const std::string n = full(name);
    std::vector<T> v(count(n, archive_kind<T>(), false));
    read(n, archive_kind<T>(), v.data(), v.size());
    return v;
  }
  // Elements [first, first + n) of the array `name`: a long array read in
  // blocks.
  template <typename T>
  std::vector<T> get_range(std::string_view name, std::size_t first, std::size_t n) const {
    std::vector<T> v(n);
    read_range(full(name), archive_kind<T>(), first, n, v.data());
    return v;
  }
  template <typename T>
  void get(std::string_view name, std::vector<T>& v) const {
    v = get_array<T>(name);
  }

  // Scalars. bool and size_t are stored as u8 and u64.
  template <typename T>
  void put_scalar(std::string_view name, T v, std::string_view units = "") {
    if constexpr (std::is_same_v<T, bool>) {
      const std::uint8_t b = v ? 1 : 0;
      write(full(name), ArchiveKind::u8, &b, 1, true, units);
    } else if constexpr (std::is_same_v<T, std::size_t> && !std::is_same_v<T, std::uint64_t>) {
      const std::uint64_t u = v;
      write(full(name), ArchiveKind::u64, &u, 1, true, units);
    } else {
      write(full(name), archive_kind<T>(), &v, 1, true, units);
    }
  }
  template <typename T>
  T get_scalar(std::string_view name) const {
    const std::string n = full(name);
    if constexpr (std::is_same_v<T, bool>) {
      std::uint8_t b = 0;
      count(n, ArchiveKind::u8, true);
      read(n, ArchiveKind::u8, &b, 1);
      return b != 0;
    } else if constexpr (std::is_same_v<T, std::size_t> && !std::is_same_v<T, std::uint64_t>) {
      std::uint64_t u = 0;
      count(n, ArchiveKind::u64, true);
      read(n, ArchiveKind::u64, &u, 1);
      return static_cast<T>(u);
    } else {
      T v{};
      count(n, archive_kind<T>(), true);
      read(n, archive_kind<T>(), &v, 1);
      return v;
    }
  }

  void put_string(std::string_view name, const std::string& s) { write_string(full(name), s); }
  std::string get_string(std::string_view name) const { return read_string(full(name)); }

  bool contains(std::string_view name) const { return has(full(name)); }
  // Element count of the array `name` of T, without reading it.
  template <typename T>
  std::size_t size_of(std::string_view name) const {
    return count(full(name), archive_kind<T>(), false);
  }

  // The prefix every name is resolved under ("" or "a/b/").
  const std::string& prefix() const { return prefix_; }
  void set_prefix(std::string p) { prefix_ = std::move(p); }

  // What errors name the archive by (a file name, "memory archive").
  virtual std::string description() const = 0;

protected:
  // `data` holds `n` elements of `kind`; a scalar has n = 1.
  virtual void write(const std::string& name, ArchiveKind kind, const void* data, std::size_t n,
                     bool scalar, std::string_view units) = 0;
  // Element count of `name`; throws Error when it is absent or not of this
  // kind and shape.
  virtual std::size_t count(const std::string& name, ArchiveKind kind, bool scalar) const = 0;
  // Copies the `n` elements (n as count() gave) into `data`.
  virtual void read(const std::string& name, ArchiveKind kind, void* data, std::size_t n) const = 0;
  // Copies elements [first, first + n) of the array `name` into `data`;
  // throws Error beyond its end.
  virtual void read_range(const std::string& name, ArchiveKind kind, std::size_t first,
                          std::size_t n, void* data) const = 0;
  virtual void write_string(const std::string& name, const std::string& s) = 0;
  virtual std::string read_string(const std::string& name) const = 0;
  virtual bool has(const std::string& name) const = 0;
  // The kind, shape and element count of `name`; nullopt when it is absent
  // or of a type no archive writes.
  struct Shape {
    ArchiveKind kind;
    bool scalar;
    std::size_t n;
  };
  virtual std::optional<Shape> shape(const std::string& name) const = 0;

  [[noreturn]] void missing(const std::string& name) const;
  [[noreturn]] void mismatch(const std::string& name, ArchiveKind stored, bool stored_scalar,
                             ArchiveKind wanted, bool wanted_scalar) const;

private:
  friend class MemoryArchive; // copy_to() writes into another archive
  friend class SelectedRows;  // reads the archive it shows
  std::string full(std::string_view name) const { return prefix_ + std::string(name); }
  std::string prefix_;
};

// Resolves names under prefix/NAME/ for its lifetime.
class ArchiveScope {
public:
  ArchiveScope(const StateArchive& a, std::string_view name)
      : a_(const_cast<StateArchive&>(a)), saved_(a.prefix()) {
    a_.set_prefix(saved_ + std::string(name) + "/");
  }
  ~ArchiveScope() { a_.set_prefix(saved_); }
  ArchiveScope(const ArchiveScope&) = delete;
  ArchiveScope& operator=(const ArchiveScope&) = delete;

private:
  StateArchive& a_;
  std::string saved_;
};

// Everything in memory: the exact bytes, nothing converted. An entry is
// written once (a second write of a name throws, as in the HDF5 file); clear()
// before saving a new state into the same archive.
class MemoryArchive : public StateArchive {
public:
  std::string description() const override { return "memory archive"; }
  std::size_t entries() const { return entries_.size(); }
  // Total payload [bytes].
  std::size_t bytes() const;
  // Names of all entries, sorted.
  std::vector<std::string> names() const;
  // Units of an entry as stored ("" for strings).
  std::string units(const std::string& full_name) const;
  void clear() { entries_.clear(); }
  // Writes every entry, as it is, into `to` (e.g. a kept state into a file).
  void copy_to(StateArchive& to) const;

protected:
  void write(const std::string& name, ArchiveKind kind, const void* data, std::size_t n,
             bool scalar, std::string_view units) override;
  std::size_t count(const std::string& name, ArchiveKind kind, bool scalar) const override;
  void read(const std::string& name, ArchiveKind kind, void* data, std::size_t n) const override;
  void read_range(const std::string& name, ArchiveKind kind, std::size_t first, std::size_t n,
                  void* data) const override;
  void write_string(const std::string& name, const std::string& s) override;
  std::string read_string(const std::string& name) const override;
  bool has(const std::string& name) const override { return entries_.count(name) > 0; }
  std::optional<Shape> shape(const std::string& name) const override;

private:
  struct Entry {
    ArchiveKind kind;
    bool scalar;
    std::size_t n;
    std::vector<std::byte> bytes;
    std::string units;
  };
  const Entry& entry(const std::string& name) const;
  std::map<std::string, Entry> entries_;
};

// Bytes of one element of `kind` (0 for strings).
std::size_t archive_element_size(ArchiveKind kind);

} // namespace cemdem
