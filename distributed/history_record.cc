#include "distributed/history_record.h"

#include "dem/bond_carrier.h"
#include "distributed/communicator.h"
#include "distributed/exchange.h"
#include "triaxial/run_checkpoint.h"
#include "triaxial/triaxial_run.h"

#include <algorithm>
#include <limits>

namespace cemdem::distributed {

namespace {

// What is summed in rank order or picked on rank 0, not added exactly.
struct RankShare {
  StepTallies tallies;
  double released = 0;              // the bonds' released energy on this rank [J]
  GlobalId first_id = 0;            // the lowest owned id (max: none)
  std::uint64_t first_material = 0; // 64 bits: no padding travels
};

RankShare rank_share(const Simulation& sim) {
  RankShare s;
  s.tallies = sim.tallies();
  s.released = sim.pair_interaction().energy_released();
  s.first_id = std::numeric_limits<GlobalId>::max();
  const Particles& p = sim.particles;
  // Local order is id order (distributed/exchange.h).
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.is_ghost(k)) {
      s.first_id = p.id[k];
      s.first_material = p.material[k];
      break;
    }
  return s;
}

} // namespace

HistoryRecord reduced_history_record(const TriaxialSystem& local, const TriaxialSystem* whole) {
  const Simulation& sim = local.sim;
  std::vector<std::int64_t> w;
  specimen_sums(sim).append_words(w);
  // The failures since the last assembly, by mode: the whole state's store
  // holds the earlier ones.
  std::int64_t normal = 0, shear = 0;
  const BondCarrier* law = sim.pair_interaction().bond_carrier();
  if (law)
    for (const BondFailureEvent& e : law->events())
      (e.mode == BondState::broken_normal ? normal : shear) += 1;
  w.insert(w.end(), {normal, shear});
  const std::vector<std::int64_t> total = sum(w);

  Bytes b;
  put(b, rank_share(sim));
  const std::vector<Bytes> shares = gather(std::move(b));

  HistoryRecord r;
  std::size_t at = 0;
  r.sums = SpecimenSums::read_words(total, at);
  if (!whole)
    return r;
  StepTallies tallies;
  double released = 0;
  RankShare first;
  first.first_id = std::numeric_limits<GlobalId>::max();
  for (const Bytes& s : shares) {
    const auto x = Reader(s).get<RankShare>();
    tallies.dissipated += x.tallies.dissipated;
    tallies.work_gravity += x.tallies.work_gravity;
    released += x.released;
    if (x.first_id < first.first_id)
      first = x;
  }
  r.step = sim.steps_done();
  r.time = sim.time();
  r.cell = local.cell->state();
  const StrainGauge& gauge = local.run->gauge();
  r.axial_strain = gauge.axial_strain();
  r.volumetric_strain = gauge.volumetric_strain();
  r.shearing = gauge.shearing();
  // Every rank's boundaries carry the whole reaction, and so its work.
  r.energy = energy_balance(r.sums.energy, tallies, released, sim.work_boundaries(),
                            whole->sim.energy_initial());
  if (law) {
    const BondCounts before = whole->sim.pair_interaction().bond_carrier()->counts();
    r.bonds = BondCounts{static_cast<std::size_t>(r.sums.intact_bonds),
                         before.broken_normal + static_cast<std::size_t>(read_count(total, at)),
                         before.broken_shear + static_cast<std::size_t>(read_count(total, at))};
  }
  if (first.first_id != std::numeric_limits<GlobalId>::max())
    r.density = whole->sim.materials[static_cast<std::uint16_t>(first.first_material)].density;
  return r;
}

void PartLastGood::keep(const Simulation& local) {
  const Particles& p = local.particles;
  kept_.clear();
  // Exactly the owned grains' room: this is kept beside the state all run long.
  const std::size_t owned =
      p.size() -
      static_cast<std::size_t>(std::count(p.ghost.begin(), p.ghost.end(), std::uint8_t{1}));
  if (kept_.capacity() > 2 * owned * sizeof(Migrant))
    Bytes().swap(kept_);
  kept_.reserve(owned * sizeof(Migrant));
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.is_ghost(k))
      put(kept_, migrant(p, k));
}

bool PartLastGood::check(const TriaxialSystem& local, std::optional<Instability>& here) {
  here = find_instability(local.sim, *local.cell);
  if (any(here.has_value()))
    return false;
  keep(local.sim);
  return true;
}

void PartLastGood::hand_to(TriaxialOutput* out) const {
  const std::vector<Bytes> parts = gather(kept_);
  if (!out)
    return;
  std::vector<Migrant> grains;
  for (const Bytes& part : parts) {
    Reader r(part);
    while (!r.done())
      grains.push_back(r.get<Migrant>());
  }
  std::sort(grains.begin(), grains.end(),
            [](const Migrant& a, const Migrant& c) { return a.id < c.id; });
  Particles last;
  for (const Migrant& m : grains)
    append_attributes(last, m);
  out->set_last_good(std::move(last));
}

void PartLastGood::stop(const std::optional<Instability>& here, TriaxialOutput* out) {
  Bytes b;
  put(b, static_cast<std::uint8_t>(here.has_value()));
  if (here) {
    put(b, here->id);
    put_span<char>(b, std::span<const char>(here->message.data(), here->message.size()));
  }
  const std::vector<Bytes> found = gather(std::move(b));
  hand_to(out);
  if (!out) {
    broadcast(Bytes{}); // rank 0 never sends: it ends every rank once it has written
    abort_all(1);
  }
  GlobalId first = std::numeric_limits<GlobalId>::max();
  std::string message;
  for (const Bytes& f : found) {
    Reader r(f);
    if (r.get<std::uint8_t>() == 0)
      continue;
    const auto id = r.get<GlobalId>();
    const std::vector<char> m = r.get_vector<char>();
    if (id < first) {
      first = id;
      message.assign(m.begin(), m.end());
    }
  }
  throw Error(message);
}

} // namespace cemdem::distributed
