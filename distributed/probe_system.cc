#include "distributed/probe_system.h"

#include "base/error.h"
#include "dem/simulation.h"

namespace cemdem::distributed {

namespace {

template <typename T>
void share_vector(std::vector<T>& values) {
  Bytes b;
  if (rank() == 0)
    put_span<T>(b, values);
  b = broadcast(std::move(b));
  values = Reader(b).get_vector<T>();
}

} // namespace

void DistributedProbeSystem::share(std::vector<double>& values) {
  share_vector(values);
}

void DistributedProbeSystem::share(std::vector<GlobalId>& values) {
  share_vector(values);
}

std::vector<GrainSample> DistributedProbeSystem::sample(LocalGrains& g) {
  struct Slot {
    std::uint64_t q;
    GrainSample s;
  };
  const std::size_t n = g.ids().size();
  std::vector<GrainSample> all(n);
  sample_owned(g, local_.particles, all);
  Bytes mine;
  for (std::size_t q = 0; q < n; ++q)
    if (g.owned(q) < local_.particles.size()) {
      Slot slot{}; // its padding too: the bytes travel
      slot.q = q;
      slot.s = all[q];
      put(mine, slot);
    }
  std::vector<bool> found(n, false);
  std::size_t count = 0;
  for (const Bytes& part : all_gather(mine)) {
    Reader r(part);
    while (!r.done()) {
      const auto slot = r.get<Slot>();
      all.at(slot.q) = slot.s;
      count += !found[slot.q];
      found[slot.q] = true;
    }
  }
  if (count != n)
    for (std::size_t q = 0; q < n; ++q)
      if (!found[q])
        throw Error("shear-wave probe: particle " + std::to_string(g.ids()[q]) + " has gone");
  return all;
}

PartRestorePoint::PartRestorePoint(TriaxialRun& local, std::unique_ptr<Exchange>& exchange,
                                   TriaxialRun* whole)
    : local_(local), exchange_(exchange) {
  if (whole)
    whole_ = std::make_unique<RestorePoint>(*whole);
}

void PartRestorePoint::save() {
  local_.save();
  saved_ = std::make_unique<Exchange>(exchange_->saved());
  if (whole_)
    whole_->save();
}

void PartRestorePoint::restore() {
  if (!saved_)
    throw Error("restore: no state saved");
  local_.restore();
  exchange_->restore(*saved_);
  if (whole_)
    whole_->restore();
}

} // namespace cemdem::distributed
