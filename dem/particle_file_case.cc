#include "dem/particle_file_case.h"

#include "base/error.h"
#include "dem/atomic_file.h"
#include "dem/bond_carrier.h"
#include "dem/bond_installation.h"
#include "dem/effects/registry.h"
#include "dem/energy_output.h"
#include "dem/grain_series.h"
#include "dem/laws/registry.h"
#include "dem/particle_file.h"
#include "dem/plane_wall.h"
#include "dem/progress.h"
#include "dem/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>

namespace cemdem {

void declare_particle_file_case(ParameterSet& prm) {
  Subsection s(prm, "Particles from file");
  prm.declare_string("particle file", "",
                     "CSV of spheres, one per line: x,y,z,radius,vx,vy,vz,wx,wy,wz[,material] "
                     "[m, m/s, rad/s; material 0 = grain, 1 = wall material]; a path relative "
                     "to the parameter file. Particle global ids are the 0-based line order.");
  prm.declare_double("end time", 1e-3, 0.0, 1e300, "Simulated time to run [s].");
  prm.declare_double("output interval", 0.0, 0.0, 1e300,
                     "Time between rows of history.csv [s]; 0: 200 rows over the run.");
  prm.declare_double("vtk interval", 0.0, 0.0, 1e300,
                     "Time between ParaView snapshots [s]; 0: the first and last state only.");
  prm.declare_string("tracked particles", "",
                     "Comma-separated global ids whose position, velocity, spin and contact "
                     "force go to history.csv every output step.");
}

namespace {

std::vector<GlobalId> parse_ids(ParameterSet& prm, const std::string& name, std::size_t n) {
  std::vector<GlobalId> ids;
  std::stringstream ss(prm.get(name));
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    if (b == std::string::npos)
      continue;
    std::size_t used = 0;
    long v = -1;
    try {
      v = std::stol(item.substr(b), &used);
    } catch (...) {
      prm.fail(name, "'" + item + "' is not a particle id");
    }
    if (v < 0 || static_cast<std::size_t>(v) >= n)
      prm.fail(name,
               "particle id " + item.substr(b) + " is not in [0, " + std::to_string(n - 1) + "]");
    ids.push_back(static_cast<GlobalId>(v));
  }
  return ids;
}

// A wall must start on the particles' side of every sphere: one that cuts a
// sphere by more than half its radius (or has it behind) pushes it out with
// forces no contact law was written for.
void check_walls_clear(const ParameterSet& prm, const std::vector<PlaneWall*>& walls,
                       const std::vector<ParticleRecord>& records,
                       const std::filesystem::path& file) {
  for (std::size_t w = 0; w < walls.size(); ++w)
    for (const ParticleRecord& r : records) {
      const double overlap = r.radius - dot(r.x - walls[w]->point(), walls[w]->normal());
      if (overlap > 0.5 * r.radius) {
        const bool behind = overlap > r.radius;
        std::ostringstream s;
        s << prm.source() << ": Walls/Wall " << w + 1 << " (point, normal): the sphere on line "
          << r.line << " of " << file.string() << " is "
          << (behind ? "behind the wall by " : "cut by the wall by ")
          << (behind ? overlap - r.radius : overlap)
          << " m (the normal points towards the particles; a wall may start cutting a sphere by "
             "at most half its radius)";
        throw Error(s.str());
      }
    }
}

// Every term of the energy balance is finite, or the run is not to be trusted.
bool energy_finite(const EnergyBalance& e) {
  for (double v : {e.kinetic_translational, e.kinetic_rotational, e.strain_pairs,
                   e.strain_boundaries, e.dissipated_damping, e.dissipated_friction,
                   e.released_bonds, e.work_boundaries, e.work_gravity})
    if (!std::isfinite(v))
      return false;
  return true;
}

// The most steps a run may take: beyond it the time step is not physical for
// the end time (a denormal density or a nanometre sphere), and a count of
// size_t would overflow long before.
constexpr double kMostSteps = 1e12;

// Grain material first (index 0), then the walls'; returns the walls' index.
std::uint16_t add_materials(ParameterSet& prm, Simulation& sim) {
  {
    Subsection s(prm, "Grain material");
    sim.materials.add(parse_material_parameters(prm, "grain"));
  }
  Subsection s(prm, "Wall material");
  return sim.materials.add(parse_material_parameters(prm, "wall"));
}

// Reads the subsection and adds the file's spheres to sim; `records`
// receives the file's lines, for the walls' check.
FileCase read_particles_section(ParameterSet& prm, const RunOptions& options, Simulation& sim,
                                std::vector<ParticleRecord>& records) {
  Subsection s(prm, "Particles from file");
  FileCase fc;
  const std::string file = prm.get("particle file");
  if (file.empty())
    prm.fail("particle file", "no particle file given");
  fc.path = file;
  if (fc.path.is_relative())
    fc.path = options.case_file.parent_path() / fc.path;
  records = read_particle_file(fc.path, sim.materials.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    const ParticleRecord& r = records[k];
    sim.particles.add(k, r.x, r.radius, sim.materials[r.material].density, r.material, r.v, r.w);
  }
  fc.end_time = prm.get_double("end time");
  fc.output_interval = prm.get_double("output interval");
  fc.vtk_interval = prm.get_double("vtk interval");
  fc.tracked = parse_ids(prm, "tracked particles", records.size());
  return fc;
}

void add_walls(ParameterSet& prm, Simulation& sim, std::uint16_t wall_material, const FileCase& fc,
               const std::vector<ParticleRecord>& records) {
  auto walls = parse_plane_wall_parameters(prm, wall_material);
  std::vector<PlaneWall*> seen;
  for (const auto& w : walls)
    seen.push_back(w.get());
  check_walls_clear(prm, seen, records, fc.path);
  for (auto& w : walls)
    sim.add_boundary(std::move(w));
}

StepPlan plan_steps(ParameterSet& prm, const FileCase& fc, double dt) {
  const double steps = std::ceil(fc.end_time / dt - 1e-9);
  if (!(steps >= 1) || !(steps <= kMostSteps)) {
    Subsection s(prm, "Particles from file");
    std::ostringstream why;
    if (steps >= 1)
      why << "with the time step " << dt << " s the run takes " << steps
          << " steps, more than 1e12 (is the time step physical?)";
    else
      why << "a run of no step (the time step is " << dt << " s)";
    prm.fail("end time", why.str());
  }
  StepPlan plan;
  plan.dt = dt;
  plan.total = static_cast<std::size_t>(steps);
  plan.out_every = fc.output_interval > 0
                       ? std::max<std::size_t>(1, std::llround(fc.output_interval / dt))
                       : std::max<std::size_t>(1, plan.total / 200);
  plan.vtk_every =
      fc.vtk_interval > 0 ? std::max<std::size_t>(1, std::llround(fc.vtk_interval / dt)) : 0;
  return plan;
}

// The files that grow with the run: history.csv, ParaView series of the
// particles (and bonds), bond_events.csv for a cemented run.
class RunOutput {
public:
  RunOutput(const std::filesystem::path& dir, Simulation& sim, BondCarrier* bonded,
            const std::vector<GlobalId>& tracked)
      : sim_(sim), bonded_(bonded), tracked_(tracked), paraview_(dir / "vtk"),
        events_(bonded ? std::make_unique<GrowingFile>(dir / "bond_events.csv") : nullptr),
        history_(dir / "history.csv") {
    if (events_)
      write_bond_events_header(events_->stream());
    write_history_header();
  }

  GrainSeries& paraview() { return paraview_; }
  void snapshot() { paraview_.write(sim_, bonded_); }

  // One row of history.csv (and the bond failures since the last row).
  void record() {
    std::ostream& h = history_.stream();
    h << sim_.steps_done() << ',' << sim_.time() << ',' << sim_.contacts() << ',';
    write_energy_row(h, sim_.energy());
    for (const auto& b : sim_.boundaries()) {
      const Vec3 f = b->force();
      h << ',' << f.x << ',' << f.y << ',' << f.z;
    }
    if (bonded_) {
      const BondCounts c = bonded_->counts();
      h << ',' << c.intact << ',' << c.broken_normal << ',' << c.broken_shear;
      for (const BondFailureEvent& e : bonded_->take_events())
        write_bond_event_row(events_->stream(), e);
    }
    for (GlobalId id : tracked_) {
      const std::size_t k = sim_.particles.find(id);
      const Particles& p = sim_.particles;
      // Contact force: the total less the body force.
      const Vec3 fc = p.f[k] - p.mass[k] * sim_.gravity;
      for (const Vec3& v : {p.x[k], p.v[k], p.w[k], fc})
        h << ',' << v.x << ',' << v.y << ',' << v.z;
    }
    h << '\n';
    history_.flush();
    if (events_)
      events_->flush();
  }

  void flush_history() { history_.flush(); }

  void commit() {
    history_.commit();
    if (events_)
      events_->commit();
  }

private:
  void write_history_header() {
    std::ostream& h = history_.stream();
    h << std::setprecision(12) << "step,time,contacts,";
    write_energy_header(h);
    for (const auto& b : sim_.boundaries())
      h << ',' << b->name() << "_fx," << b->name() << "_fy," << b->name() << "_fz";
    if (bonded_)
      h << ",bonds_intact,bonds_broken_normal,bonds_broken_shear";
    for (GlobalId id : tracked_)
      for (const char* c : {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz"})
        h << ",p" << id << '_' << c;
    h << '\n';
  }

  Simulation& sim_;
  BondCarrier* bonded_;
  const std::vector<GlobalId>& tracked_;
  GrainSeries paraview_;
  std::unique_ptr<GrowingFile> events_;
  GrowingFile history_;
};

// Runs the planned steps, recording and checking the state every out_every
// steps; an unstable state stops the run with the last good one written.
// Returns the wall time of the loop and its output [s].
double run_steps(CaseStepper& stepper, const StepPlan& plan, std::size_t first_step,
                 std::unique_ptr<RunOutput>& out, const RunOptions& options) {
  const double dt = plan.dt;
  Simulation* whole = stepper.whole();
  Particles last_good;
  if (whole)
    last_good = whole->particles;
  const auto wall_start = std::chrono::steady_clock::now();
  Progress progress("run", options.progress && whole);
  // Rank 0 writes a snapshot while the other ranks write their pieces of it.
  const auto snapshot_now = [&] {
    if (out)
      out->snapshot();
    else
      stepper.write_pieces({}, {});
  };
  if (out)
    out->record();
  snapshot_now();
  try {
    for (std::size_t s = first_step; s <= plan.total; ++s) {
      stepper.step();
      const bool snapshot = plan.vtk_every && s % plan.vtk_every == 0 && s != plan.total;
      if (s % plan.out_every == 0 || s == plan.total || snapshot)
        whole = stepper.whole();
      if (whole && (s % plan.out_every == 0 || s == plan.total)) {
        whole->check_finite();
        if (!energy_finite(whole->energy())) {
          std::ostringstream m;
          m << "unstable at step " << s << " (t = " << whole->time()
            << " s): the energy balance is not finite (a velocity, force or work beyond the "
               "double range; dt = "
            << dt << " s)";
          throw Error(m.str());
        }
        out->record();
        last_good = whole->particles;
        std::ostringstream d;
        d << "t = " << std::setprecision(4) << whole->time() << " s";
        progress.update(static_cast<double>(s) / static_cast<double>(plan.total), d.str());
      }
      if (snapshot)
        snapshot_now();
    }
  } catch (const WriteError&) {
    throw; // nothing more is written
  } catch (const Interrupted&) {
    out.reset(); // the files stay as they are (.part), the checkpoint continues them
    throw;
  } catch (const Error& e) {
    if (!out)
      throw;
    out->flush_history();
    write_particle_file(options.output_dir / "last_good_state.csv", last_good);
    throw Error(std::string(e.what()) + "; the last good state is in " +
                (options.output_dir / "last_good_state.csv").string());
  }
  progress.finish();
  snapshot_now();
  if (!out)
    return 0;
  out->commit();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

// The particles sorted by global id: a final state that does not depend on
// how the run ordered them.
Particles in_id_order(const Particles& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  Particles sorted = p;
  sorted.reorder(order);
  return sorted;
}

void write_summary(const Simulation& sim, const StepPlan& plan, const RunOptions& options,
                   const BondCarrier* bonded, const nlohmann::json& bond_report,
                   const std::vector<GlobalId>& tracked, double wall,
                   const nlohmann::json& distributed) {
  nlohmann::json summary;
  summary["scenario"] = "particles from file";
  summary["case"] = options.case_file.string();
  summary["parameters"] = options.parameters;
  summary["particles"] = sim.particles.size();
  summary["steps"] = sim.steps_done();
  summary["time_step"] = plan.dt;
  summary["rayleigh_time_step"] = sim.rayleigh_time_step();
  summary["density_scaling"] = sim.density_scaling();
  summary["end_time"] = sim.time();
  summary["wall_time_s"] = wall;
  summary["particle_steps_per_s"] =
      wall > 0 ? static_cast<double>(sim.particles.size() * sim.steps_done()) / wall : 0.0;
  summary["neighbor_list_builds"] = sim.neighbor_builds();
  summary["contacts"] = sim.contacts();
  summary["energy"] = energy_json(sim.energy());
  if (bonded) {
    const BondCounts c = bonded->counts();
    summary["bonds"] = {{"installation", bond_report},
                        {"intact", c.intact},
                        {"broken_normal", c.broken_normal},
                        {"broken_shear", c.broken_shear}};
  }
  for (const auto& b : sim.boundaries()) {
    const Vec3 f = b->force();
    summary["boundaries"][b->name()] = {
        {"force", {f.x, f.y, f.z}}, {"work", b->work()}, {"contacts", b->contacts()}};
  }
  if (!distributed.is_null())
    summary["distributed"] = distributed;
  for (GlobalId id : tracked) {
    const std::size_t k = sim.particles.find(id);
    const Particles& p = sim.particles;
    summary["tracked"][std::to_string(id)] = {{"position", {p.x[k].x, p.x[k].y, p.x[k].z}},
                                              {"velocity", {p.v[k].x, p.v[k].y, p.v[k].z}},
                                              {"angular_velocity", {p.w[k].x, p.w[k].y, p.w[k].z}}};
  }
  write_atomically(options.output_dir / "summary.json",
                   [&](std::ostream& o) { o << summary.dump(2) << '\n'; });
}

} // namespace

ParticleFileSetup read_particle_file_case(ParameterSet& prm, const RunOptions& options,
                                          bool id_order) {
  ParticleFileSetup setup;
  Simulation& sim = *setup.sim;
  const std::uint16_t wall_material = add_materials(prm, sim);
  std::vector<ParticleRecord> records;
  setup.file = read_particles_section(prm, options, sim, records);
  add_walls(prm, sim, wall_material, setup.file, records);
  const SimulationSettings settings = parse_simulation_parameters(prm);
  // The pair law before the time step: a law's own stiffness may bound it.
  setup.bonds = parse_bond_parameters(prm);
  const auto effects = std::make_shared<const ActiveEffects>(parse_effects(prm));
  // (The bonded law also serves an uncemented run whose effects act on the
  // contacts; bond outputs are for cemented runs.)
  sim.set_pair_interaction(
      make_pair_law(parse_laws(prm), setup.bonds.install, effects, !sim.boundaries().empty()));
  apply_simulation_settings(settings, sim, prm);
  if (id_order)
    sim.neighbor_search().set_sort_interval(0);
  return setup;
}

nlohmann::json bond_installation_json(const BondInstallationReport& r) {
  return {{"candidates", r.candidates},
          {"installed", r.installed},
          {"fraction", r.fraction},
          {"cement_content", r.cement_content},
          {"stable_time_step", r.stable_time_step}};
}

void plan_particle_file_steps(ParameterSet& prm, ParticleFileSetup& setup) {
  setup.plan = plan_steps(prm, setup.file, setup.sim->time_step());
}

void check_initial_energy(const Simulation& sim, const FileCase& fc) {
  if (!energy_finite(sim.energy()))
    throw Error(fc.path.string() +
                ": the energy of the initial state is not finite (velocities, spins or "
                "overlaps too large for a double)");
}

ParticleFileSetup set_up_particle_file_case(ParameterSet& prm, const RunOptions& options,
                                            bool id_order) {
  ParticleFileSetup setup = read_particle_file_case(prm, options, id_order);
  Simulation& sim = *setup.sim;
  // Cement the packing as read, at t = 0, when asked (subsection Bonds); the
  // installation halves the time step below the bonds' stable one.
  if (setup.bonds.install)
    setup.bond_report = bond_installation_json(install_case_bonds(sim, setup.bonds).report);
  // After the bonds: they may have lowered the step.
  plan_particle_file_steps(prm, setup);
  sim.initialise();
  check_initial_energy(sim, setup.file);
  return setup;
}

void run_particle_file_steps(const ParticleFileSetup& setup, CaseStepper& stepper,
                             const RunOptions& options) {
  Simulation* whole = stepper.whole();
  std::unique_ptr<RunOutput> out;
  BondCarrier* bonded = nullptr;
  if (whole) {
    bonded = setup.bonds.install ? whole->pair_interaction().bond_carrier() : nullptr;
    std::filesystem::create_directories(options.output_dir);
    out = std::make_unique<RunOutput>(options.output_dir, *whole, bonded, setup.file.tracked);
    if (stepper.pieces() > 0)
      out->paraview().write_in_pieces(
          stepper.pieces(),
          [&](const std::filesystem::path& particle_dir, const std::filesystem::path& bond_dir) {
            stepper.write_pieces(particle_dir, bond_dir);
          });
  }
  // From the step after the state's (a restarted run's is not 0).
  const double wall = run_steps(stepper, setup.plan, setup.sim->steps_done() + 1, out, options);
  const nlohmann::json distributed = stepper.distributed_report();
  if (!whole)
    return;
  write_summary(*whole, setup.plan, options, bonded, setup.bond_report, setup.file.tracked, wall,
                distributed);
  write_particle_file(options.output_dir / "final_state.csv", in_id_order(whole->particles));
}

namespace {
class SerialStepper final : public CaseStepper {
public:
  explicit SerialStepper(Simulation& sim) : sim_(sim) {}
  void step() override { sim_.step(); }
  Simulation* whole() override { return &sim_; }

private:
  Simulation& sim_;
};
} // namespace

void run_particle_file_case(ParameterSet& prm, const RunOptions& options) {
  // Everything is read and checked before the output directory exists.
  ParticleFileSetup setup = set_up_particle_file_case(prm, options, false);
  SerialStepper stepper(*setup.sim);
  run_particle_file_steps(setup, stepper, options);
}

} // namespace cemdem
