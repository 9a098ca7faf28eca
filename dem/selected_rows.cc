#include "dem/selected_rows.h"

#include "base/error.h"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace cemdem {

void SelectedRows::select(const std::string& prefix, std::size_t length,
                          std::vector<std::size_t> rows) {
  for (std::size_t r : rows)
    if (r >= length)
      throw Error(description() + ": row " + std::to_string(r) + " of '" + prefix +
                  "' beyond its " + std::to_string(length) + " rows");
  selections_.push_back({this->prefix() + prefix, length, std::move(rows)});
}

const SelectedRows::Selection* SelectedRows::selection_of(const std::string& name) const {
  const std::optional<Shape> stored = base_.shape(name);
  if (!stored || stored->scalar || stored->kind == ArchiveKind::string)
    return nullptr;
  for (const Selection& s : selections_) {
    const bool under = s.prefix.ends_with('/') ? name.starts_with(s.prefix) : name == s.prefix;
    if (under && stored->n == s.length)
      return &s;
  }
  return nullptr;
}

std::optional<StateArchive::Shape> SelectedRows::shape(const std::string& name) const {
  if (const auto it = given_.find(name); it != given_.end())
    return Shape{it->second.kind, false, it->second.n};
  std::optional<Shape> s = base_.shape(name);
  if (const Selection* sel = selection_of(name))
    s->n = sel->rows.size();
  return s;
}

const SelectedRows::Given* SelectedRows::given(const std::string& name, ArchiveKind kind) const {
  const auto it = given_.find(name);
  if (it == given_.end())
    return nullptr;
  if (it->second.kind != kind)
    mismatch(name, it->second.kind, false, kind, false);
  return &it->second;
}

void SelectedRows::write(const std::string& name, ArchiveKind, const void*, std::size_t, bool,
                         std::string_view) {
  throw Error(description() + ": a view of rows is read-only (writing '" + name + "')");
}

void SelectedRows::write_string(const std::string& name, const std::string&) {
  throw Error(description() + ": a view of rows is read-only (writing '" + name + "')");
}

std::size_t SelectedRows::count(const std::string& name, ArchiveKind kind, bool scalar) const {
  if (!scalar)
    if (const Given* g = given(name, kind))
      return g->n;
  if (const Selection* s = selection_of(name)) {
    base_.count(name, kind, scalar); // the kind and shape asked for
    return s->rows.size();
  }
  return base_.count(name, kind, scalar);
}

void SelectedRows::read(const std::string& name, ArchiveKind kind, void* data,
                        std::size_t n) const {
  if (given(name, kind) || selection_of(name))
    read_range(name, kind, 0, n, data);
  else
    base_.read(name, kind, data, n); // scalars too
}

void SelectedRows::read_range(const std::string& name, ArchiveKind kind, std::size_t first,
                              std::size_t n, void* data) const {
  const std::size_t size = archive_element_size(kind);
  if (const Given* g = given(name, kind)) {
    if (first + n > g->n)
      throw Error(description() + ": rows beyond the end of '" + name + "'");
    if (n > 0)
      std::memcpy(data, g->bytes.data() + first * size, n * size);
    return;
  }
  const Selection* s = selection_of(name);
  if (!s) {
    base_.read_range(name, kind, first, n, data);
    return;
  }
  if (first + n > s->rows.size())
    throw Error(description() + ": rows beyond the end of '" + name + "'");
  read_rows(name, kind, std::span(s->rows).subspan(first, n), static_cast<std::byte*>(data));
}

void SelectedRows::read_rows(const std::string& name, ArchiveKind kind,
                             std::span<const std::size_t> rows, std::byte* out) const {
  // The rows in increasing order, each with its place in `out`.
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return rows[a] < rows[b] || (rows[a] == rows[b] && a < b);
  });
  const std::size_t size = archive_element_size(kind);
  std::vector<std::byte> block;
  for (std::size_t k = 0; k < order.size();) {
    const std::size_t first = rows[order[k]];
    std::size_t end = k;
    while (end < order.size() && rows[order[end]] < first + kBlock)
      ++end;
    const std::size_t span = rows[order[end - 1]] - first + 1;
    block.resize(span * size);
    base_.read_range(name, kind, first, span, block.data());
    for (; k < end; ++k)
      std::memcpy(out + order[k] * size, block.data() + (rows[order[k]] - first) * size, size);
  }
}

} // namespace cemdem
