#include "distributed/decomposition.h"

#include "base/error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace cemdem::distributed {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

CutKind cut_kind(const std::string& name) {
  if (name == "slabs")
    return CutKind::slabs;
  if (name == "bisection")
    return CutKind::bisection;
  throw Error("distributed: decomposition '" + name + "' is neither 'slabs' nor 'bisection'");
}

std::string to_string(CutKind kind) {
  return kind == CutKind::slabs ? "slabs" : "bisection";
}

Decomposition::Decomposition(std::span<const Vec3> x, const Domain& domain, int ranks, CutKind kind)
    : kind_(kind), domain_(domain), ranks_(std::max(ranks, 1)) {
  build(x, true);
}

void Decomposition::recut(std::span<const Vec3> x) {
  build(x, false);
}

void Decomposition::build(std::span<const Vec3> given, bool choose_slab_axis) {
  std::vector<Vec3> wrapped;
  if (domain_.any_periodic()) {
    wrapped.reserve(given.size());
    for (const Vec3& p : given)
      wrapped.push_back(domain_.wrap(p));
  }
  const std::span<const Vec3> x = domain_.any_periodic() ? std::span<const Vec3>(wrapped) : given;
  Box root;
  for (int k = 0; k < 3; ++k) {
    root.lo[k] = domain_.periodic[k] ? domain_.lo[k] : -kInf;
    root.hi[k] = domain_.periodic[k] ? domain_.hi[k] : kInf;
  }
  std::vector<std::uint32_t> all(x.size());
  for (std::uint32_t k = 0; k < all.size(); ++k)
    all[k] = k;
  if (choose_slab_axis)
    slab_axis_ = widest(all, x, root);
  nodes_.clear();
  nodes_.reserve(2 * static_cast<std::size_t>(ranks_));
  split(all, x, root, 0, ranks_);
}

int Decomposition::split(std::vector<std::uint32_t>& subset, std::span<const Vec3> x,
                         const Box& box, int first_rank, int ranks) {
  const int self = static_cast<int>(nodes_.size());
  nodes_.push_back({box, first_rank});
  if (ranks == 1)
    return self;
  const int axis = kind_ == CutKind::slabs ? slab_axis_ : widest(subset, x, box);
  const int lower = ranks / 2;
  // The plane: the coordinate of the particle that starts the upper share,
  // in increasing order (ties go up with it); with no particle, mid-box.
  double at = 0;
  if (!subset.empty()) {
    const std::size_t n_low =
        subset.size() * static_cast<std::size_t>(lower) / static_cast<std::size_t>(ranks);
    std::vector<double> c(subset.size());
    for (std::size_t k = 0; k < subset.size(); ++k)
      c[k] = x[subset[k]][axis];
    std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n_low), c.end());
    at = c[n_low];
  } else if (std::isfinite(box.lo[axis]) && std::isfinite(box.hi[axis])) {
    at = 0.5 * (box.lo[axis] + box.hi[axis]);
  }
  std::vector<std::uint32_t> low, high;
  for (std::uint32_t k : subset)
    (x[k][axis] < at ? low : high).push_back(k);
  subset.clear();
  subset.shrink_to_fit();
  Box low_box = box, high_box = box;
  low_box.hi[axis] = at;
  high_box.lo[axis] = at;
  nodes_[self].axis = axis;
  nodes_[self].at = at;
  const int l = split(low, x, low_box, first_rank, lower);
  const int h = split(high, x, high_box, first_rank + lower, ranks - lower);
  nodes_[self].low = l;
  nodes_[self].high = h;
  return self;
}

int Decomposition::widest(const std::vector<std::uint32_t>& subset, std::span<const Vec3> x,
                          const Box& box) const {
  int axis = 0;
  double most = -1;
  for (int k = 0; k < 3; ++k) {
    double extent = 0;
    if (domain_.periodic[k] && box.lo[k] == domain_.lo[k] && box.hi[k] == domain_.hi[k]) {
      extent = domain_.hi[k] - domain_.lo[k];
    } else if (!subset.empty()) {
      double lo = kInf, hi = -kInf;
      for (std::uint32_t q : subset) {
        lo = std::min(lo, x[q][k]);
        hi = std::max(hi, x[q][k]);
      }
      extent = hi - lo;
    }
    if (extent > most) {
      most = extent;
      axis = k;
    }
  }
  return axis;
}

std::vector<Decomposition::Plane> Decomposition::planes() const {
  std::vector<Plane> out;
  for (const Node& n : nodes_)
    if (n.axis >= 0)
      out.push_back({n.axis, n.at});
  return out;
}

int Decomposition::owner(const Vec3& x) const {
  int at = 0;
  while (nodes_[at].axis >= 0)
    at = x[nodes_[at].axis] < nodes_[at].at ? nodes_[at].low : nodes_[at].high;
  return nodes_[at].first_rank;
}

double Decomposition::distance_squared(const Vec3& x, const Box& box) const {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const auto gap = [&](double c) {
      return c < box.lo[k] ? box.lo[k] - c : (c > box.hi[k] ? c - box.hi[k] : 0.0);
    };
    double d = gap(x[k]);
    if (domain_.periodic[k]) {
      const double l = domain_.hi[k] - domain_.lo[k];
      d = std::min({d, gap(x[k] - l), gap(x[k] + l)});
    }
    d2 += d * d;
  }
  return d2;
}

void Decomposition::near(int node, const Vec3& x, double width_squared, int own,
                         std::vector<int>& out) const {
  const Node& n = nodes_[node];
  if (!(distance_squared(x, n.box) < width_squared))
    return;
  if (n.axis < 0) {
    if (n.first_rank != own)
      out.push_back(n.first_rank);
    return;
  }
  near(n.low, x, width_squared, own, out);
  near(n.high, x, width_squared, own, out);
}

void Decomposition::ghost_ranks(const Vec3& x, double width, std::vector<int>& out) const {
  near(0, x, width * width, owner(x), out);
}

} // namespace cemdem::distributed
