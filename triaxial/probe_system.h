#pragma once
// What a shear-wave probe (swave_probe.h, swave_stage.h) needs of the system
// it runs on, beyond stepping it: the chosen grains' motion wherever they
// are, and the whole state for what it measures once per run.
//
// In a serial run both are the run's own state (SerialProbeSystem). In a
// distributed one (distributed/probe_system.h) every rank steps its part;
// the grains a probe drives or records are sampled from the ranks that own
// them and handed to every rank in the probe's order, so that every rank
// sums them in the serial order and takes the same decisions (the sweep's
// frequency, the retuned one) from the same numbers; the whole state is
// assembled on rank 0, and what rank 0 finds there is shared.

#include "dem/particles.h"

#include <span>
#include <vector>

namespace cemdem {

class Simulation;

// One grain as a probe reads it.
struct GrainSample {
  Vec3 x, v;          // position [m], velocity [m/s]
  std::uint8_t fixed; // Particles::fixed
};

// The local indices of a fixed list of grains by global id: every copy of
// each that this process holds (a distributed rank: the owned one and its
// ghosts, or none). Refreshed when a neighbor-list rebuild may have
// re-sorted or moved the particles.
class LocalGrains {
public:
  LocalGrains(const Simulation& sim, std::vector<GlobalId> ids);
  const std::vector<GlobalId>& ids() const { return ids_; }
  // Brings the indices up to date with the particles (cheap when they are).
  void update();
  // The copies of grain q (its position in ids()); owned() the owned one
  // (Particles::is_ghost), or none.
  std::span<const std::size_t> copies(std::size_t q) const;
  // Index of the owned copy of grain q, or Particles::size() when another
  // process owns it.
  std::size_t owned(std::size_t q) const { return owned_[q]; }

private:
  void refresh();
  const Simulation& sim_;
  std::vector<GlobalId> ids_;
  // The copies of grain q are index_[start_[q] .. start_[q + 1]); index_id_
  // their ids, to tell when the particles moved under them.
  std::vector<std::size_t> start_, index_, owned_;
  std::vector<GlobalId> index_id_;
  std::size_t builds_ = 0, size_ = 0;
};

class ProbeSystem {
public:
  virtual ~ProbeSystem() = default;
  // The simulation this process steps (a distributed rank's part).
  virtual Simulation& sim() = 0;
  // The whole state as it is now, on rank 0; null on the other ranks
  // (collective).
  virtual const Simulation* whole() = 0;
  // Rank 0's values, on every rank (collective).
  virtual void share(std::vector<double>& values) = 0;
  virtual void share(std::vector<GlobalId>& values) = 0;
  // The grains of `g`, on every rank, in the order of g.ids() (collective).
  // Throws Error naming a grain no process owns.
  virtual std::vector<GrainSample> sample(LocalGrains& g) = 0;
};

// A serial run's: its own state.
class SerialProbeSystem final : public ProbeSystem {
public:
  explicit SerialProbeSystem(Simulation& sim) : sim_(sim) {}
  Simulation& sim() override { return sim_; }
  const Simulation* whole() override { return &sim_; }
  void share(std::vector<double>&) override {}
  void share(std::vector<GlobalId>&) override {}
  std::vector<GrainSample> sample(LocalGrains& g) override;

private:
  Simulation& sim_;
};

// The samples of the grains this process owns, at their positions in g.ids()
// (the others left as they are), and how many there were.
std::size_t sample_owned(LocalGrains& g, const Particles& p, std::vector<GrainSample>& out);

} // namespace cemdem
