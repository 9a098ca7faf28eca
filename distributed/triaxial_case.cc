#include "distributed/triaxial_case.h"

#include "base/error.h"
#include "dem/interrupt.h"
#include "distributed/assemble.h"
#include "distributed/bond_installation.h"
#include "distributed/checkpoint_part.h"
#include "distributed/exchange.h"
#include "distributed/history_record.h"
#include "distributed/id_order.h"
#include "distributed/pieces.h"
#include "distributed/probe_system.h"
#include "snapshot/hdf5_archive.h"
#include "triaxial/measurements.h"
#include "triaxial/run_checkpoint.h"
#include "triaxial/specimen_growth.h"
#include "triaxial/stage_runner.h"
#include "triaxial/triaxial_cell.h"
#include "triaxial/triaxial_output.h"
#include "triaxial/triaxial_run.h"
#include "triaxial/triaxial_setup.h"

#include <chrono>
#include <cstdio>
#include <iostream>

namespace cemdem::distributed {

namespace {

// The state of `from` (simulation, cell control, gauges) into `to`, a
// system set up the same way.
void copy_state(const TriaxialSystem& from, TriaxialSystem& to) {
  MemoryArchive a;
  from.sim.save(a);
  from.run->save(a);
  to.sim.load(a);
  to.run->load(a);
}

std::unique_ptr<Exchange> decompose(Simulation& sim, const SimulationSettings& st, double width) {
  auto e = cut_space(sim.particles.x, sim.domain, st, width);
  e->decompose(sim);
  return e;
}

// The whole state on rank 0 (`whole`, null elsewhere; collective):
// particles, pairs, bonds and events, boundaries (assemble.h), the cell's
// control and the gauges.
void gather_whole(TriaxialSystem& local, TriaxialSystem* whole) {
  assemble(local.sim, whole ? &whole->sim : nullptr);
  if (whole) {
    MemoryArchive a;
    local.run->save(a);
    whole->run->load(a);
  }
}

// The specimen generated over the ranks (collective). Every rank places the
// grains as a serial run does (random sequential addition, replicated: a
// small part of the set-up, bench/RESULTS.md), decomposes them before the
// first step and steps its box through the growth and the relaxation. Rank
// 0's whole state then takes the report, the energy balance's reference and
// the time step as a serial run does; every rank takes the time step from
// it (the reference stays rank 0's: only its whole state's energy balance
// is ever read).
SpecimenReport generate_decomposed(TriaxialSystem& local, TriaxialSystem* whole,
                                   std::unique_ptr<Exchange>& exchange, ParameterSet& prm,
                                   const RunOptions& options) {
  const TriaxialCaseSettings& cs = local.cs;
  if (options.progress && whole)
    std::cerr << "cemdem: generating " << cs.specimen.particle_count() << " grains on " << ranks()
              << " ranks\n";
  grow_specimen(*local.run, cs.grain, cs.specimen, [&](double r_max) {
    // What the steps do not change (time step settings, energy reference,
    // the search's parameters) into rank 0's whole state, once.
    if (whole)
      copy_state(local, *whole);
    exchange = decompose(local.sim, cs.simulation, ghost_width(local.sim, r_max));
  });
  local.run->gauge().zero();
  gather_whole(local, whole);
  double time_step = 0; // [s]
  SpecimenReport rep;
  if (whole) {
    whole->sim.rebase_energy();
    rep = specimen_report(*whole->run, cs.specimen);
    apply_time_step(cs.simulation, whole->sim, prm);
    time_step = whole->sim.time_step();
  }
  // An error above is rank 0's alone: it stops every rank (fail_all) while
  // they wait here.
  Bytes b;
  put(b, time_step);
  local.sim.set_time_step(Reader(broadcast(std::move(b))).get<double>());
  return rep;
}

// The stage loop's outputs and checkpoints on rank 0, on the whole state
// assembled from the ranks whenever one of them reads it; every call is
// collective.
class DistributedSink final : public StageSink {
public:
  // `whole`, `out`, `checkpoints`: rank 0's (null elsewhere).
  DistributedSink(TriaxialSystem& local, std::unique_ptr<Exchange>& exchange, TriaxialSystem* whole,
                  TriaxialOutput* out, RunCheckpoints* checkpoints)
      : local_(local), exchange_(exchange), whole_(whole), out_(out), checkpoints_(checkpoints),
        probes_(local.sim,
                [this]() -> const Simulation* {
                  sync();
                  return whole_ ? &whole_->sim : nullptr;
                }),
        lateral_start_(lateral_times()), last_good_(local.sim) {}

  void sync() {
    const auto t0 = std::chrono::steady_clock::now();
    gather_whole(local_, whole_);
    ++assemblies_;
    assembly_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  void begin_stage(std::size_t number, const Stage& g) override {
    if (out_)
      out_->begin_stage(number, g);
  }
  void end_stage(std::size_t number) override {
    sync();
    ended_at_ = local_.sim.steps_done();
    if (out_)
      out_->end_stage(number);
  }
  void begin_shear() override {
    sync();
    if (out_)
      out_->begin_shear();
  }
  // The ranks' sums, not their whole state: the row, and the check that
  // the state is good, which a serial run's checkpoints make at the next
  // iteration (RunCheckpoints::recorded) on the whole state.
  void record(std::size_t stage) override {
    const HistoryRecord r = reduced_history_record(local_, whole_);
    if (out_)
      out_->write_record(stage, r);
    std::optional<Instability> here;
    if (!last_good_.check(local_, here))
      stop_unstable(here);
  }

  // Every rank, at the same step: rank 0 stops the run with the last good
  // parts (PartLastGood::stop).
  [[noreturn]] void stop_unstable(const std::optional<Instability>& here) {
    if (whole_)
      whole_->sim.set_clock(local_.sim.time(), local_.sim.steps_done());
    last_good_.stop(here, out_);
  }
  // Every rank: rank 0's output takes the parts of the last good record as
  // its last good state, the one a serial run's output holds.
  void hand_last_good() { last_good_.hand_to(out_); }
  void snapshot() override {
    // The stage loop snapshots a stage's end right after end_stage(), on
    // the state it has just assembled.
    if (ended_at_ != local_.sim.steps_done())
      sync();
    ended_at_ = kNever;
    if (out_)
      out_->snapshot();
    else
      write_own_pieces(local_.sim, {}, {});
  }
  void set_bond_installation(const nlohmann::json& report) override {
    if (out_)
      out_->set_bond_installation(report);
  }
  void add_summary(const std::string& key, const nlohmann::json& value) override {
    if (out_)
      out_->add_summary(key, value);
  }
  std::size_t probe_snapshot(int id, double time, std::size_t reference) override {
    sync();
    Bytes b;
    if (out_)
      put(b, static_cast<std::uint64_t>(out_->probe_snapshot(id, time, reference)));
    return Reader(broadcast(std::move(b))).get<std::uint64_t>();
  }
  ProbeSystem& probe_system() override { return probes_; }
  std::unique_ptr<StatePoint> state_point() override {
    return std::make_unique<PartRestorePoint>(*local_.run, exchange_,
                                              whole_ ? whole_->run.get() : nullptr);
  }

  void top_of_iteration() override {
    // Rank 0's signal and checkpoint decision for every rank: one broadcast.
    struct Decision {
      int sig;
      std::uint8_t looks, stops;
    } d{};
    if (checkpoints_) {
      d.sig = interrupt_signal();
      d.looks = checkpoints_->looks_at_state(d.sig, local_.sim.steps_done());
      d.stops = checkpoints_->stops(d.sig, local_.sim.steps_done());
    }
    Bytes b;
    put(b, d);
    d = Reader(broadcast(std::move(b))).get<Decision>();
    if (d.looks)
      sync();
    if (d.stops)
      add_traffic(); // the stopped run's summary accounts for it too
    if (checkpoints_)
      checkpoints_->top_of_iteration(d.sig, local_.sim.steps_done()); // throws when it stops
    else if (d.stops)
      throw Interrupted("stopped at step " + std::to_string(local_.sim.steps_done()),
                        d.sig != 0 ? 4 : 3);
  }

  // Every rank's share of the sums, added exactly: the whole state's ratio
  // without assembling it.
  double unbalanced_force_ratio() override {
    std::vector<std::int64_t> w;
    unbalanced_force_sums(local_.sim).append_words(w);
    std::size_t at = 0;
    return UnbalancedForceSums::read_words(sum(w), at).ratio();
  }

  CaseBonds install_bonds(Simulation& sim, const BondParameters& bp) override {
    return install_case_bonds(sim, *exchange_, whole_ ? &whole_->sim : nullptr, bp);
  }

  // The end of the stages: the final state checked and written, with the
  // ranks' traffic over the run.
  void finish() {
    add_traffic();
    sync();
    if (checkpoints_)
      checkpoints_->finish();
  }

private:
  // The ranks' traffic and times so far into summary.json ("distributed").
  void add_traffic() {
    const StepTimes lateral = lateral_times();
    const StepTimes times{
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(),
        lateral.lateral - lateral_start_.lateral,
        lateral.sleeve_steps - lateral_start_.sleeve_steps, assemblies_, assembly_};
    const nlohmann::json traffic = traffic_report(*exchange_, times);
    if (out_)
      out_->add_summary("distributed", traffic);
  }
  // This rank's lateral boundary's wall times since the process started.
  StepTimes lateral_times() const {
    const nlohmann::json r = local_.cell->lateral().report();
    return {0, r.value("wall_time_s", 0.0), r.value("wall_time_shell_steps_s", 0.0)};
  }

  TriaxialSystem& local_;
  std::unique_ptr<Exchange>& exchange_;
  TriaxialSystem* whole_;
  TriaxialOutput* out_;
  RunCheckpoints* checkpoints_;
  DistributedProbeSystem probes_;
  StepTimes lateral_start_;
  PartLastGood last_good_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  static constexpr std::uint64_t kNever = ~std::uint64_t{0};
  std::uint64_t ended_at_ = kNever; // the step of the last end_stage()
  std::uint64_t assemblies_ = 0;
  double assembly_ = 0; // [s]
};

// A whole checkpoint: each rank's part of it into its system (load_part),
// particles in id order, and the whole into rank 0's whole system (null
// elsewhere). Returns the exchange that cuts the space for the
// decomposition.
std::unique_ptr<Exchange> load_checkpoint(const Hdf5Archive& a, TriaxialSystem& local,
                                          TriaxialSystem* whole, StageLoop& loop) {
  auto exchange = load_part(a, local.sim, local.cs.simulation);
  local.run->load(a);
  loop.load(a);
  put_in_id_order(local.sim);
  // The stores in the order a decomposition keeps them.
  exchange->keep_near(local.sim);
  if (whole) {
    whole->sim.load(a);
    whole->run->load(a);
    put_in_id_order(whole->sim);
  }
  return exchange;
}

// The stage loop on every rank (collective): rank 0's outputs and
// checkpoints (`whole`, `out`, `checkpoints`, `swave`: null elsewhere) on
// the state assembled or reduced from the ranks (DistributedSink).
void run_stages(TriaxialSystem& local, std::unique_ptr<Exchange>& exchange, TriaxialSystem* whole,
                TriaxialOutput* out, RunCheckpoints* checkpoints, StageLoop& loop,
                SwaveOutput* swave) {
  DistributedSink sink(local, exchange, whole, out, checkpoints);
  StageRunner stages(*local.run, sink, loop, local.cs.run, swave);
  try {
    stages.run();
  } catch (const UnstableEverywhere& e) {
    sink.stop_unstable(e.here);
  } catch (const ErrorEverywhere&) {
    sink.hand_last_good();
    throw;
  }
  sink.finish();
  stages.write_probe_results();
}

[[noreturn]] void fail_all(const std::exception& e, TriaxialOutput* out,
                           RunCheckpoints* checkpoints) {
  // std::fprintf: the other ranks' std::cerr is silenced (apps/main.cc).
  if (out && dynamic_cast<const Error*>(&e)) {
    try {
      out->fail(e.what(), checkpoints ? checkpoints->keep_last_good() : "");
    } catch (const std::exception& f) {
      std::fprintf(stderr, "cemdem: error: %s\n", f.what());
    }
  } else {
    std::fprintf(stderr, "cemdem: error (rank %d): %s\n", rank(), e.what());
  }
  abort_all(1);
}

} // namespace

void run_triaxial_case(ParameterSet& prm, const RunOptions& options,
                       const membrane::MembraneParameters& sleeve) {
  // Every rank reads and checks the case and sets the whole system up as a
  // serial run does, its particles kept in id order; rank 0 a second one,
  // the whole state its outputs are written from.
  TriaxialSystem local(prm, options, sleeve);
  local.sim.neighbor_search().set_sort_interval(0);
  const bool root = rank() == 0;
  std::unique_ptr<TriaxialSystem> whole;
  if (root) {
    whole = std::make_unique<TriaxialSystem>(prm, options, sleeve);
    whole->sim.neighbor_search().set_sort_interval(0);
  }
  // A checkpoint holds the whole state: every rank reads it, whatever the
  // number of ranks that wrote it.
  const std::unique_ptr<Hdf5Archive> resume = open_resume(options);
  const std::string obstacle = checkpoints_possible(prm, local.sim, local.cs, options);
  const std::filesystem::path checkpoint_file = options.output_dir / "checkpoint.h5";
  StageLoop loop;
  std::unique_ptr<Exchange> exchange;
  if (resume)
    exchange = load_checkpoint(*resume, local, whole.get(), loop);
  // The probes so far on every rank, so that a checkpoint that cannot give
  // them stops every rank alike; rank 0's writes.
  SwaveOutput swave(options.output_dir);
  if (resume)
    swave.load(*resume);
  std::unique_ptr<TriaxialOutput> out;
  if (root) {
    std::filesystem::create_directories(options.output_dir);
    remove_temporaries(checkpoint_file);
    if (!resume)
      std::filesystem::remove(checkpoint_file);
    out = std::make_unique<TriaxialOutput>(options.output_dir, whole->sim, *whole->cell,
                                           whole->run->gauge(), resume.get());
    out->paraview().write_in_pieces(ranks(), [&](const std::filesystem::path& particle_dir,
                                                 const std::filesystem::path& bond_dir) {
      write_own_pieces(local.sim, particle_dir, bond_dir);
    });
  }
  const InterruptGuard interrupt_guard;
  const auto wall_start = std::chrono::steady_clock::now();
  std::unique_ptr<RunCheckpoints> checkpoints;
  try {
    if (!resume) {
      const SpecimenReport rep = generate_decomposed(local, whole.get(), exchange, prm, options);
      if (whole)
        first_output(*out, rep);
      else
        write_own_pieces(local.sim, {}, {});
    } else {
      if (root)
        std::cerr << "cemdem: restarting from " << options.restart.string() << " at step "
                  << local.sim.steps_done() << " (stage " << loop.stage + 1 << ") on " << ranks()
                  << " ranks\n";
      exchange->decompose(local.sim);
    }
    if (root)
      checkpoints = std::make_unique<RunCheckpoints>(
          RunCheckpoints::Setup{checkpoint_file, local.cs.checkpoint.interval,
                                options.stop_after_steps, obstacle,
                                restart_command(options, checkpoint_file), resume != nullptr},
          whole->sim, *whole->cell, *out, [&](StateArchive& a) {
            put_case_identity(a, options.parameters, options.case_file);
            whole->sim.save(a);
            whole->run->save(a);
            loop.save(a);
            out->save(a);
            swave.save(a);
          });
    run_stages(local, exchange, whole.get(), out.get(), checkpoints.get(), loop,
               root ? &swave : nullptr);
  } catch (const Interrupted&) {
    throw; // on every rank at the same step
  } catch (const ErrorEverywhere& e) {
    // On every rank alike: rank 0 writes the failure and reports it as a
    // serial run does (TriaxialOutput::fail throws), the others end with it.
    if (out)
      out->fail(e.what(), checkpoints ? checkpoints->keep_last_good() : "");
    throw;
  } catch (const std::exception& e) {
    fail_all(e, out.get(), checkpoints.get());
  }
  if (root) {
    try {
      const double wall_time =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      out->finish(options, wall_time);
    } catch (const std::exception& e) {
      fail_all(e, nullptr, nullptr);
    }
  }
}

} // namespace cemdem::distributed
