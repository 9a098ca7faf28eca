#include "dem/particle_file_case.h"

#include "dem/atomic_file.h"
#include "dem/bond_installation.h"
#include "dem/bonded_law.h"
#include "dem/effects/registry.h"
#include "dem/energy_output.h"
#include "dem/error.h"
#include "dem/laws/registry.h"
#include "dem/particle_file.h"
#include "dem/plane_wall.h"
#include "dem/progress.h"
#include "dem/simulation.h"
#include "dem/vtk_output.h"

#include <chrono>
#include <cmath>
#include <iomanip>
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

} // namespace

void run_particle_file_case(ParameterSet& prm, const RunOptions& options) {
  // Everything is read and checked before the output directory exists.
  Simulation sim;
  {
    Subsection s(prm, "Grain material");
    sim.materials.add(parse_material_parameters(prm, "grain"));
  }
  std::uint16_t wall_material;
  {
    Subsection s(prm, "Wall material");
    wall_material = sim.materials.add(parse_material_parameters(prm, "wall"));
  }
  std::vector<GlobalId> tracked;
  double end_time, output_interval, vtk_interval;
  std::vector<ParticleRecord> records;
  std::filesystem::path path;
  {
    Subsection s(prm, "Particles from file");
    const std::string file = prm.get("particle file");
    if (file.empty())
      prm.fail("particle file", "no particle file given");
    path = file;
    if (path.is_relative())
      path = options.case_file.parent_path() / path;
    records = read_particle_file(path, sim.materials.size());
    for (std::size_t k = 0; k < records.size(); ++k) {
      const ParticleRecord& r = records[k];
      sim.particles.add(k, r.x, r.radius, sim.materials[r.material].density, r.material, r.v, r.w);
    }
    end_time = prm.get_double("end time");
    output_interval = prm.get_double("output interval");
    vtk_interval = prm.get_double("vtk interval");
    tracked = parse_ids(prm, "tracked particles", records.size());
  }
  {
    auto walls = parse_plane_wall_parameters(prm, wall_material);
    std::vector<PlaneWall*> seen;
    for (const auto& w : walls)
      seen.push_back(w.get());
    check_walls_clear(prm, seen, records, path);
    for (auto& w : walls)
      sim.add_boundary(std::move(w));
  }
  const SimulationSettings settings = parse_simulation_parameters(prm);
  // The pair law before the time step: a law's own stiffness may bound it.
  const BondParameters bp = parse_bond_parameters(prm);
  const auto effects = std::make_shared<const ActiveEffects>(parse_effects(prm));
  sim.set_pair_interaction(make_pair_law(parse_laws(prm), bp.install, effects));
  apply_simulation_settings(settings, sim, prm);

  // Cement the packing as read, at t = 0, when asked (subsection Bonds).
  // (The bonded law also serves an uncemented run whose effects act on the
  // contacts; bond outputs are for cemented runs.)
  BondCarrier* bonded = bp.install ? sim.pair_interaction().bond_carrier() : nullptr;
  nlohmann::json bond_report;
  if (bp.install) {
    const BondInstallationOptions bo = resolve_bond_options(bp, sim);
    const BondInstallationReport r = install_bonds(sim, bo, bp.cement);
    if (sim.time_step() > 0.5 * r.stable_time_step)
      sim.set_time_step(0.5 * r.stable_time_step);
    bond_report = {{"candidates", r.candidates},
                   {"installed", r.installed},
                   {"fraction", r.fraction},
                   {"cement_content", r.cement_content},
                   {"stable_time_step", r.stable_time_step}};
  }

  const double dt = sim.time_step();
  // (Bonds may have lowered the step.)
  const double steps = std::ceil(end_time / dt - 1e-9);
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
  const auto total_steps = static_cast<std::size_t>(steps);
  const std::size_t out_every = output_interval > 0
                                    ? std::max<std::size_t>(1, std::llround(output_interval / dt))
                                    : std::max<std::size_t>(1, total_steps / 200);
  const std::size_t vtk_every =
      vtk_interval > 0 ? std::max<std::size_t>(1, std::llround(vtk_interval / dt)) : 0;

  sim.initialise();
  if (!energy_finite(sim.energy()))
    throw Error(path.string() +
                ": the energy of the initial state is not finite (velocities, spins or "
                "overlaps too large for a double)");

  std::filesystem::create_directories(options.output_dir);
  VtkSeries vtk(options.output_dir / "vtk", "particles");
  VtkSeries vtk_bonds(options.output_dir / "vtk", "bonds");
  std::unique_ptr<GrowingFile> events;
  if (bonded) {
    events = std::make_unique<GrowingFile>(options.output_dir / "bond_events.csv");
    write_bond_events_header(events->stream());
  }
  auto snapshot = [&] {
    vtk.write_particles(sim.particles, sim.time());
    if (bonded) {
      write_bonds_vtu(vtk_bonds.next_file(), sim.particles, sim.domain, *bonded);
      vtk_bonds.add(sim.time());
    }
  };
  GrowingFile history(options.output_dir / "history.csv");
  std::ostream& h = history.stream();
  h << std::setprecision(12) << "step,time,contacts,";
  write_energy_header(h);
  for (const auto& b : sim.boundaries())
    h << ',' << b->name() << "_fx," << b->name() << "_fy," << b->name() << "_fz";
  if (bonded)
    h << ",bonds_intact,bonds_broken_normal,bonds_broken_shear";
  for (GlobalId id : tracked)
    for (const char* c : {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz"})
      h << ",p" << id << '_' << c;
  h << '\n';

  auto record = [&] {
    h << sim.steps_done() << ',' << sim.time() << ',' << sim.contacts() << ',';
    write_energy_row(h, sim.energy());
    for (const auto& b : sim.boundaries()) {
      const Vec3 f = b->force();
      h << ',' << f.x << ',' << f.y << ',' << f.z;
    }
    if (bonded) {
      const BondCounts c = bonded->counts();
      h << ',' << c.intact << ',' << c.broken_normal << ',' << c.broken_shear;
      for (const BondFailureEvent& e : bonded->take_events())
        write_bond_event_row(events->stream(), e);
    }
    for (GlobalId id : tracked) {
      const std::size_t k = sim.particles.find(id);
      const Particles& p = sim.particles;
      // Contact force: the total less the body force.
      const Vec3 fc = p.f[k] - p.mass[k] * sim.gravity;
      for (const Vec3& v : {p.x[k], p.v[k], p.w[k], fc})
        h << ',' << v.x << ',' << v.y << ',' << v.z;
    }
    h << '\n';
    history.flush();
    if (events)
      events->flush();
  };

  Particles last_good = sim.particles;
  const auto wall_start = std::chrono::steady_clock::now();
  Progress progress("run", options.progress);
  record();
  snapshot();
  try {
    for (std::size_t s = 1; s <= total_steps; ++s) {
      sim.step();
      if (s % out_every == 0 || s == total_steps) {
        sim.check_finite();
        if (!energy_finite(sim.energy())) {
          std::ostringstream m;
          m << "unstable at step " << s << " (t = " << sim.time()
            << " s): the energy balance is not finite (a velocity, force or work beyond the "
               "double range; dt = "
            << dt << " s)";
          throw Error(m.str());
        }
        record();
        last_good = sim.particles;
        std::ostringstream d;
        d << "t = " << std::setprecision(4) << sim.time() << " s";
        progress.update(static_cast<double>(s) / static_cast<double>(total_steps), d.str());
      }
      if (vtk_every && s % vtk_every == 0 && s != total_steps)
        snapshot();
    }
  } catch (const WriteError&) {
    throw; // nothing more is written
  } catch (const Error& e) {
    history.flush();
    write_particle_file(options.output_dir / "last_good_state.csv", last_good);
    throw Error(std::string(e.what()) + "; the last good state is in " +
                (options.output_dir / "last_good_state.csv").string());
  }
  progress.finish();
  snapshot();
  history.commit();
  if (events)
    events->commit();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  nlohmann::json summary;
  summary["scenario"] = "particles from file";
  summary["case"] = options.case_file.string();
  summary["parameters"] = options.parameters;
  summary["particles"] = sim.particles.size();
  summary["steps"] = sim.steps_done();
  summary["time_step"] = dt;
  summary["rayleigh_time_step"] = sim.rayleigh_time_step();
  summary["density_scaling"] = sim.density_scaling();
  summary["end_time"] = sim.time();
  summary["wall_time_s"] = wall;
  summary["particle_steps_per_s"] =
      wall > 0 ? static_cast<double>(sim.particles.size() * sim.steps_done()) / wall : 0.0;
  summary["neighbour_list_builds"] = sim.neighbor_builds();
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

} // namespace cemdem
