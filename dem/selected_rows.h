#pragma once
// A read-only view of an archive in which chosen arrays show only some of
// their rows and others read as given values: how a rank of a distributed
// run loads its part of a whole checkpoint (distributed/checkpoint_part.h)
// through the serial loaders, never holding the whole.
//
// The rows of a selected array are read from the archive in blocks of at
// most kBlock elements, each block spanning the chosen rows it holds, so a
// read costs the rows it gives and one block, not the array.

#include "dem/state_archive.h"

#include <cstring>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace cemdem {

class SelectedRows final : public StateArchive {
public:
  static constexpr std::size_t kBlock = 1 << 16;

  // Names resolve under the prefix `base` has now.
  explicit SelectedRows(const StateArchive& base) : base_(base) { set_prefix(base.prefix()); }

  // Every array named `prefix` (or under it, when it ends in '/') that has
  // `length` elements shows the elements `rows` of it, in that order;
  // arrays of another length and scalars show as they are.
  void select(const std::string& prefix, std::size_t length, std::vector<std::size_t> rows);
  // The array `name` reads as `values`, present or not.
  template <typename T>
  void replace(const std::string& name, const std::vector<T>& values) {
    Given& g = given_[prefix() + name];
    g.kind = archive_kind<T>();
    g.n = values.size();
    g.bytes.resize(values.size() * sizeof(T));
    if (!values.empty())
      std::memcpy(g.bytes.data(), values.data(), g.bytes.size());
  }

  std::string description() const override { return base_.description(); }

protected:
  void write(const std::string& name, ArchiveKind, const void*, std::size_t, bool,
             std::string_view) override;
  std::size_t count(const std::string& name, ArchiveKind kind, bool scalar) const override;
  void read(const std::string& name, ArchiveKind kind, void* data, std::size_t n) const override;
  void read_range(const std::string& name, ArchiveKind kind, std::size_t first, std::size_t n,
                  void* data) const override;
  void write_string(const std::string& name, const std::string&) override;
  std::string read_string(const std::string& name) const override {
    return base_.read_string(name);
  }
  bool has(const std::string& name) const override {
    return given_.count(name) > 0 || base_.has(name);
  }
  std::optional<Shape> shape(const std::string& name) const override;

private:
  struct Selection {
    std::string prefix;
    std::size_t length;
    std::vector<std::size_t> rows;
  };
  struct Given {
    ArchiveKind kind;
    std::size_t n;
    std::vector<std::byte> bytes;
  };
  // The selection that applies to `name`, if any: an array under its
  // prefix with its length.
  const Selection* selection_of(const std::string& name) const;
  const Given* given(const std::string& name, ArchiveKind kind) const;
  // The elements `rows` of the base's array `name`, in that order, into `out`.
  void read_rows(const std::string& name, ArchiveKind kind, std::span<const std::size_t> rows,
                 std::byte* out) const;

  const StateArchive& base_;
  std::vector<Selection> selections_;
  std::map<std::string, Given> given_;
};

} // namespace cemdem
