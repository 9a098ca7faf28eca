#include "triaxial/probe_system.h"

#include "base/error.h"
#include "dem/simulation.h"

#include <unordered_map>

namespace cemdem {

LocalGrains::LocalGrains(const Simulation& sim, std::vector<GlobalId> ids)
    : sim_(sim), ids_(std::move(ids)) {
  refresh();
}

void LocalGrains::update() {
  const Particles& p = sim_.particles;
  bool valid = sim_.neighbor_search().builds() == builds_ && p.size() == size_;
  for (std::size_t k = 0; valid && k < index_.size(); ++k)
    valid = p.id[index_[k]] == index_id_[k];
  if (!valid)
    refresh();
}

std::span<const std::size_t> LocalGrains::copies(std::size_t q) const {
  return {index_.data() + start_[q], start_[q + 1] - start_[q]};
}

void LocalGrains::refresh() {
  const Particles& p = sim_.particles;
  std::unordered_map<GlobalId, std::size_t> slot;
  slot.reserve(ids_.size());
  for (std::size_t q = 0; q < ids_.size(); ++q)
    slot.emplace(ids_[q], q);
  std::vector<std::vector<std::size_t>> found(ids_.size());
  owned_.assign(ids_.size(), p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    if (auto it = slot.find(p.id[k]); it != slot.end()) {
      found[it->second].push_back(k);
      if (!p.is_ghost(k))
        owned_[it->second] = k;
    }
  start_.assign(1, 0);
  index_.clear();
  index_id_.clear();
  for (std::size_t q = 0; q < found.size(); ++q) {
    index_.insert(index_.end(), found[q].begin(), found[q].end());
    index_id_.insert(index_id_.end(), found[q].size(), ids_[q]);
    start_.push_back(index_.size());
  }
  builds_ = sim_.neighbor_search().builds();
  size_ = p.size();
}

std::size_t sample_owned(LocalGrains& g, const Particles& p, std::vector<GrainSample>& out) {
  g.update();
  std::size_t n = 0;
  for (std::size_t q = 0; q < g.ids().size(); ++q)
    if (const std::size_t k = g.owned(q); k < p.size()) {
      out[q] = {p.x[k], p.v[k], p.fixed[k]};
      ++n;
    }
  return n;
}

std::vector<GrainSample> SerialProbeSystem::sample(LocalGrains& g) {
  std::vector<GrainSample> s(g.ids().size());
  if (sample_owned(g, sim_.particles, s) != s.size())
    for (std::size_t q = 0; q < s.size(); ++q)
      if (g.owned(q) >= sim_.particles.size())
        throw Error("shear-wave probe: particle " + std::to_string(g.ids()[q]) + " has gone");
  return s;
}

} // namespace cemdem
