#include "coupling/sleeve_facets.h"

#include "dem/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cemdem {

std::vector<Facet> split_cells(const std::vector<std::array<unsigned int, 4>>& cells) {
  std::vector<Facet> f;
  f.reserve(2 * cells.size());
  for (const auto& c : cells) {
    f.push_back({{c[0], c[1], c[3]}});
    f.push_back({{c[0], c[3], c[2]}});
  }
  return f;
}

void FacetGrid::build(const std::vector<Facet>& facets, const std::vector<std::array<double, 3>>& x,
                      double reach) {
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi = -1.0 * lo;
  double extent = 0;
  range_.resize(facets.size());
  std::vector<std::array<Vec3, 2>>& box = box_;
  box.resize(facets.size());
  for (std::size_t f = 0; f < facets.size(); ++f) {
    Vec3 a = to_vec3(x[facets[f].node[0]]), b = a;
    for (int k = 1; k < 3; ++k) {
      const Vec3 q = to_vec3(x[facets[f].node[k]]);
      a = {std::min(a.x, q.x), std::min(a.y, q.y), std::min(a.z, q.z)};
      b = {std::max(b.x, q.x), std::max(b.y, q.y), std::max(b.z, q.z)};
    }
    box[f] = {a, b};
    extent = std::max({extent, b.x - a.x, b.y - a.y, b.z - a.z});
    lo = {std::min(lo.x, a.x), std::min(lo.y, a.y), std::min(lo.z, a.z)};
    hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
  }
  if (facets.empty()) {
    dims_ = {0, 0, 0};
    return;
  }
  // A cell as wide as the largest grown facet box: each facet then enters at
  // most 2 x 2 x 2 cells.
  const double cell = extent + 2.0 * reach;
  inv_cell_ = 1.0 / cell;
  origin_ = lo - Vec3{reach, reach, reach};
  const Vec3 span = hi - lo + Vec3{2 * reach, 2 * reach, 2 * reach};
  dims_ = {static_cast<long>(span.x * inv_cell_) + 1, static_cast<long>(span.y * inv_cell_) + 1,
           static_cast<long>(span.z * inv_cell_) + 1};
  auto cell_of = [&](double v, double o, long d) {
    return std::clamp(static_cast<long>((v - o) * inv_cell_), 0L, d - 1);
  };
  const std::size_t n_cells = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
  start_.assign(n_cells + 1, 0);
  for (std::size_t f = 0; f < facets.size(); ++f) {
    const Vec3 a = box[f][0] - Vec3{reach, reach, reach}, b = box[f][1] + Vec3{reach, reach, reach};
    auto& r = range_[f];
    r = {cell_of(a.x, origin_.x, dims_[0]), cell_of(b.x, origin_.x, dims_[0]),
         cell_of(a.y, origin_.y, dims_[1]), cell_of(b.y, origin_.y, dims_[1]),
         cell_of(a.z, origin_.z, dims_[2]), cell_of(b.z, origin_.z, dims_[2])};
    for (long k = r[4]; k <= r[5]; ++k)
      for (long j = r[2]; j <= r[3]; ++j)
        for (long i = r[0]; i <= r[1]; ++i)
          ++start_[static_cast<std::size_t>((k * dims_[1] + j) * dims_[0] + i) + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c)
    start_[c + 1] += start_[c];
  items_.resize(start_[n_cells]);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  // Facets enter their cells in increasing index: candidates come out sorted.
  for (std::size_t f = 0; f < facets.size(); ++f) {
    const auto& r = range_[f];
    for (long k = r[4]; k <= r[5]; ++k)
      for (long j = r[2]; j <= r[3]; ++j)
        for (long i = r[0]; i <= r[1]; ++i)
          items_[fill[static_cast<std::size_t>((k * dims_[1] + j) * dims_[0] + i)]++] =
              static_cast<std::uint32_t>(f);
  }
}

std::pair<const std::uint32_t*, const std::uint32_t*>
FacetGrid::candidates(const Vec3& point) const {
  const Vec3 d = point - origin_;
  const long i = static_cast<long>(std::floor(d.x * inv_cell_)),
             j = static_cast<long>(std::floor(d.y * inv_cell_)),
             k = static_cast<long>(std::floor(d.z * inv_cell_));
  if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2])
    return {nullptr, nullptr};
  const std::size_t c = static_cast<std::size_t>((k * dims_[1] + j) * dims_[0] + i);
  return {items_.data() + start_[c], items_.data() + start_[c + 1]};
}

bool FacetNeighbors::stale(const std::vector<std::array<double, 3>>& x, const Particles& p,
                           double skin, const ParticleDrift* drift) const {
  if (builds_ == 0 || p.size() != ids_.size() || x.size() != x_nodes_.size())
    return true;
  double dn = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    dn = std::max(dn, norm2(to_vec3(x[k]) - to_vec3(x_nodes_[k])));
  // Within the epoch of the build the particles are the build's, in its order.
  if (drift)
    if (const double a = mark_.approach(*drift); std::isfinite(a))
      return a + std::sqrt(dn) >= skin;
  // A rank's grain that was a ghost at the build has no candidates: the
  // same ids with another owner are another list (distributed/).
  if (!std::equal(ids_.begin(), ids_.end(), p.id.begin()) || p.ghost != ghosts_)
    return true;
  // A growing radius (specimen generation) eats into the skin like motion.
  // Maxima are exact in any order: the same answer on any number of threads.
  double dp = 0, dr = 0;
  const long n = static_cast<long>(p.size());
#pragma omp parallel for schedule(static) reduction(max                                            \
                                                    : dp, dr) if (p.size() >= parallel_min_items)
  for (long k = 0; k < n; ++k) {
    dp = std::max(dp, norm2(p.x[k] - x_particles_[k]));
    dr = std::max(dr, p.radius[k] - radii_[k]);
  }
  return std::sqrt(dp) + std::sqrt(dn) + dr >= skin;
}

void FacetNeighbors::update(const std::vector<Facet>& facets,
                            const std::vector<std::array<double, 3>>& x, const Particles& p,
                            double skin, const ParticleDrift* drift) {
  if (!stale(x, p, skin, drift))
    return;
  double r_max = 0;
  for (double r : p.radius)
    r_max = std::max(r_max, r);
  grid_.build(facets, x, r_max + skin);
  // Every particle against the grid, in chunks of particles on all threads
  // (a build every few dozen steps, each a sweep of every particle), then
  // joined in chunk order: the lists are those of one sweep in particle order.
  const std::size_t n = p.size();
  const std::size_t n_chunks = n >= parallel_min_items ? chunks_.size() : 1;
  start_.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic) if (n_chunks > 1)
  for (std::size_t chunk = 0; chunk < n_chunks; ++chunk) {
    std::vector<std::uint32_t>& items = chunks_[chunk];
    items.clear();
    for (std::size_t k = n * chunk / n_chunks; k < n * (chunk + 1) / n_chunks; ++k) {
      // A ghost's owner finds its contacts (dem/particles.h).
      if (p.is_ghost(k)) {
        start_[k + 1] = static_cast<std::uint32_t>(items.size());
        continue;
      }
      const double reach = p.radius[k] + skin, reach2 = reach * reach;
      const auto [first, last] = grid_.candidates(p.x[k]);
      for (const std::uint32_t* f = first; f != last; ++f) {
        if (grid_.box_distance2(*f, p.x[k]) >= reach2)
          continue;
        const auto& nd = facets[*f].node;
        if (closest_point_on_triangle(p.x[k], to_vec3(x[nd[0]]), to_vec3(x[nd[1]]),
                                      to_vec3(x[nd[2]]))
                .distance2 < reach2)
          items.push_back(*f);
      }
      start_[k + 1] = static_cast<std::uint32_t>(items.size()); // within the chunk, for now
    }
  }
  items_.clear();
  near_.clear();
  for (std::size_t chunk = 0; chunk < n_chunks; ++chunk) {
    const std::uint32_t offset = static_cast<std::uint32_t>(items_.size());
    for (std::size_t k = n * chunk / n_chunks; k < n * (chunk + 1) / n_chunks; ++k) {
      start_[k + 1] += offset;
      if (start_[k + 1] > start_[k])
        near_.push_back(static_cast<std::uint32_t>(k));
    }
    items_.insert(items_.end(), chunks_[chunk].begin(), chunks_[chunk].end());
  }
  ids_ = p.id;
  ghosts_ = p.ghost;
  x_particles_ = p.x;
  radii_ = p.radius;
  x_nodes_ = x;
  mark_ = drift ? DriftMark::at(*drift) : DriftMark{};
  ++builds_;
}

} // namespace cemdem
