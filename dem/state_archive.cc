#include "dem/state_archive.h"

#include "base/error.h"

#include <cstring>

namespace cemdem {

const char* to_string(ArchiveKind k) {
  switch (k) {
  case ArchiveKind::f64:
    return "float64";
  case ArchiveKind::u64:
    return "uint64";
  case ArchiveKind::i32:
    return "int32";
  case ArchiveKind::u32:
    return "uint32";
  case ArchiveKind::u8:
    return "uint8";
  case ArchiveKind::u16:
    return "uint16";
  case ArchiveKind::vec3:
    return "float64 (N,3)";
  case ArchiveKind::string:
    return "string";
  }
  return "?";
}

std::size_t archive_element_size(ArchiveKind kind) {
  switch (kind) {
  case ArchiveKind::f64:
  case ArchiveKind::u64:
    return 8;
  case ArchiveKind::i32:
  case ArchiveKind::u32:
    return 4;
  case ArchiveKind::u8:
    return 1;
  case ArchiveKind::u16:
    return 2;
  case ArchiveKind::vec3:
    return sizeof(Vec3);
  case ArchiveKind::string:
    return 0;
  }
  return 0;
}

void StateArchive::missing(const std::string& name) const {
  throw Error(description() + ": no entry '" + name +
              "' (not a checkpoint of this program and case, or of another version)");
}

void StateArchive::mismatch(const std::string& name, ArchiveKind stored, bool stored_scalar,
                            ArchiveKind wanted, bool wanted_scalar) const {
  auto shape = [](ArchiveKind k, bool scalar) {
    return std::string(scalar ? "a scalar " : "an array of ") + to_string(k);
  };
  throw Error(description() + ": entry '" + name + "' is " + shape(stored, stored_scalar) +
              ", expected " + shape(wanted, wanted_scalar));
}

const MemoryArchive::Entry& MemoryArchive::entry(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end())
    missing(name);
  return it->second;
}

void MemoryArchive::write(const std::string& name, ArchiveKind kind, const void* data,
                          std::size_t n, bool scalar, std::string_view units) {
  if (entries_.count(name))
    throw Error(description() + ": entry '" + name + "' written twice");
  Entry e{kind, scalar, n, std::vector<std::byte>(n * archive_element_size(kind)),
          std::string(units)};
  if (n > 0)
    std::memcpy(e.bytes.data(), data, e.bytes.size());
  entries_[name] = std::move(e);
}

std::size_t MemoryArchive::count(const std::string& name, ArchiveKind kind, bool scalar) const {
  const Entry& e = entry(name);
  if (e.kind != kind || e.scalar != scalar)
    mismatch(name, e.kind, e.scalar, kind, scalar);
  return e.n;
}

void MemoryArchive::read(const std::string& name, ArchiveKind kind, void* data,
                         std::size_t n) const {
  const Entry& e = entry(name);
  if (e.kind != kind || e.n != n)
    mismatch(name, e.kind, e.scalar, kind, e.scalar);
  if (n > 0)
    std::memcpy(data, e.bytes.data(), e.bytes.size());
}

std::optional<StateArchive::Shape> MemoryArchive::shape(const std::string& name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end())
    return std::nullopt;
  return Shape{it->second.kind, it->second.scalar, it->second.n};
}

void MemoryArchive::read_range(const std::string& name, ArchiveKind kind, std::size_t first,
                               std::size_t n, void* data) const {
  const Entry& e = entry(name);
  if (e.kind != kind || e.scalar)
    mismatch(name, e.kind, e.scalar, kind, false);
  if (first + n > e.n)
    throw Error(description() + ": entry '" + name + "' has " + std::to_string(e.n) +
                " elements, not " + std::to_string(first + n));
  const std::size_t size = archive_element_size(kind);
  if (n > 0)
    std::memcpy(data, e.bytes.data() + first * size, n * size);
}

void MemoryArchive::write_string(const std::string& name, const std::string& s) {
  if (entries_.count(name))
    throw Error(description() + ": entry '" + name + "' written twice");
  Entry e{ArchiveKind::string, true, s.size(), std::vector<std::byte>(s.size()), ""};
  if (!s.empty())
    std::memcpy(e.bytes.data(), s.data(), s.size());
  entries_[name] = std::move(e);
}

std::string MemoryArchive::read_string(const std::string& name) const {
  const Entry& e = entry(name);
  if (e.kind != ArchiveKind::string)
    mismatch(name, e.kind, e.scalar, ArchiveKind::string, true);
  return std::string(reinterpret_cast<const char*>(e.bytes.data()), e.bytes.size());
}

std::size_t MemoryArchive::bytes() const {
  std::size_t b = 0;
  for (const auto& [name, e] : entries_)
    b += e.bytes.size();
  return b;
}

std::vector<std::string> MemoryArchive::names() const {
  std::vector<std::string> n;
  for (const auto& [name, e] : entries_)
    n.push_back(name);
  return n;
}

void MemoryArchive::copy_to(StateArchive& to) const {
  for (const auto& [name, e] : entries_) {
    if (e.kind == ArchiveKind::string)
      to.write_string(name,
                      std::string(reinterpret_cast<const char*>(e.bytes.data()), e.bytes.size()));
    else
      to.write(name, e.kind, e.bytes.data(), e.n, e.scalar, e.units);
  }
}

std::string MemoryArchive::units(const std::string& full_name) const {
  return entry(full_name).units;
}

} // namespace cemdem
