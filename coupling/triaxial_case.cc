#include "coupling/triaxial_case.h"

#include "coupling/fe_shell.h"
#include "coupling/hdf5_archive.h"
#include "coupling/measurements.h"
#include "coupling/restore_point.h"
#include "coupling/run_checkpoint.h"
#include "coupling/specimen.h"
#include "coupling/stacked_walls.h"
#include "coupling/stages.h"
#include "coupling/swave_output.h"
#include "coupling/swave_stage.h"
#include "coupling/triaxial_cell.h"
#include "coupling/triaxial_output.h"
#include "dem/bond_installation.h"
#include "dem/bonded_law.h"
#include "dem/effects/registry.h"
#include "dem/error.h"
#include "dem/interrupt.h"
#include "dem/laws/registry.h"
#include "dem/progress.h"
#include "dem/simulation.h"
#include "dem/vtk_output.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>

namespace cemdem {

void declare_triaxial_case(ParameterSet& prm) {
  declare_checkpoint_parameters(prm);
  Subsection s(prm, "Triaxial");
  prm.declare_selection("lateral boundary", "stacked walls", "stacked walls|fe shell",
                        "The membrane: 'stacked walls' (rigid rings, each under its own stress "
                        "servo, as in the reference study) or 'fe shell' (the deal.II "
                        "finite-element sleeve under the cell pressure, coupled to the grains "
                        "every step; its material is the 'Membrane' subsection, its mesh and "
                        "coupling the 'FE shell' subsection below).");
  prm.declare_integer("number of rings", 20, 1, 100000,
                      "Rings of the stacked-wall membrane [-]; ring height H/N should be of the "
                      "order of D50.");
  prm.declare_double("servo gain", 0.5, 1e-6, 1.0,
                     "Fraction alpha of the stress error a servo removes per step [-].");
  prm.declare_double("servo integral gain", 0.005, 0.0, 1.0,
                     "Integral action of the rings' servos in shear: the fraction beta of "
                     "the proportional speed added to a ring's integral speed per step [-] "
                     "(coupling/servo.h). Without it (0) a ring lags behind the dilating "
                     "specimen and holds more than the cell pressure. Too large, the loop rings "
                     "where grains yield under a ring (0.02 did at paper scale; keep it well "
                     "below servo gain / 4). In consolidation the rings' servos, like the "
                     "platens', are proportional.");
  prm.declare_double("servo max speed", 0.2, 1e-12, 1e6,
                     "Largest speed of a servo-controlled platen or ring [m/s]; at most a small "
                     "fraction of a contact overlap per step, or the boundary chatters.");
  prm.declare_double("stress tolerance", 0.01, 1e-6, 1.0,
                     "A consolidation is done when every boundary stress is within this "
                     "fraction of the target [-]...");
  prm.declare_double("unbalanced force ratio", 0.01, 1e-9, 1.0,
                     "...and the mean net force on a particle over the mean contact force is "
                     "below this [-].");
  prm.declare_integer("output interval", 500, 1, 2000000000,
                      "Steps between rows of history.csv [-].");
  prm.declare_double("vtk strain interval", 0.01, 0.0, 1.0,
                     "Axial strain between ParaView snapshots during shear [-] (0: the "
                     "stage ends only).");
  declare_specimen_parameters(prm);
  declare_stage_parameters(prm);
  declare_fe_shell_parameters(prm);
  declare_swave_parameters(prm);
}

namespace {

struct CaseSettings {
  bool fe_shell;
  FeShellSettings shell;
  int rings;
  ServoGain gain;
  double stress_tol, ufr_tol;
  std::size_t output_every;
  double vtk_strain;
  SpecimenOptions specimen;
  std::vector<Stage> stages;
  SwaveSettings swave;
};

// The sleeve on the specimen: its radius and height, cells of about the
// chosen size (a multiple of 4 around, as the mesh requires).
membrane::MembraneParameters sleeve_on_specimen(membrane::MembraneParameters m,
                                                const SpecimenOptions& sp, double element_size,
                                                double thickness_over_radius) {
  m.radius = 0.5 * sp.diameter();
  m.height = sp.height();
  if (thickness_over_radius > 0)
    m.thickness = thickness_over_radius * m.radius;
  const double h = element_size * sp.d50;
  m.element_size = 0;
  m.cells_around =
      4 *
      std::max(1u, static_cast<unsigned int>(std::lround(2 * std::numbers::pi * m.radius / h / 4)));
  m.cells_along = std::max(2u, static_cast<unsigned int>(std::lround(m.height / h)));
  return m;
}

// What a run killed while writing (kill -9, a power loss) may leave: the
// checkpoint being written and the copy of the snapshots a restart makes.
void remove_temporaries(const std::filesystem::path& checkpoint_file) {
  std::error_code ec;
  std::filesystem::path part = checkpoint_file;
  part += ".part";
  std::filesystem::remove(part, ec);
  std::filesystem::remove(checkpoint_file.parent_path() / "snapshots.h5.part.resume", ec);
}

} // namespace

void run_triaxial_case(ParameterSet& prm, const RunOptions& options,
                       const membrane::MembraneParameters& sleeve) {
  // Read and check everything before the output directory exists.
  Simulation sim;
  std::uint16_t grain, wall;
  {
    Subsection s(prm, "Grain material");
    grain = sim.materials.add(parse_material_parameters(prm, "grain"));
  }
  {
    Subsection s(prm, "Wall material");
    wall = sim.materials.add(parse_material_parameters(prm, "wall"));
  }
  SimulationSettings settings = parse_simulation_parameters(prm);
  const BondParameters bond_parameters = parse_bond_parameters(prm);
  const auto effects = std::make_shared<const ActiveEffects>(parse_effects(prm));
  const LawChoice laws = parse_laws(prm);
  CaseSettings cs;
  {
    Subsection s(prm, "Triaxial");
    cs.fe_shell = prm.get("lateral boundary") == "fe shell";
    cs.shell = parse_fe_shell_parameters(prm);
    cs.rings = static_cast<int>(prm.get_integer("number of rings"));
    cs.gain.alpha = prm.get_double("servo gain");
    cs.gain.max_speed = prm.get_double("servo max speed");
    cs.gain.beta = prm.get_double("servo integral gain");
    cs.stress_tol = prm.get_double("stress tolerance");
    cs.ufr_tol = prm.get_double("unbalanced force ratio");
    cs.output_every = static_cast<std::size_t>(prm.get_integer("output interval"));
    cs.vtk_strain = prm.get_double("vtk strain interval");
    cs.specimen = parse_specimen_parameters(prm);
    cs.stages = parse_stage_parameters(prm);
    cs.swave = parse_swave_parameters(prm);
  }
  bool probes = false;
  for (const Stage& g : cs.stages)
    probes = probes || g.type == Stage::Type::probe || !g.probe_strains.empty();
  if (probes && settings.density_scaling != 1.0) {
    // A wave's speed depends on the true inertia.
    Subsection s(prm, "Integration");
    prm.fail("density scaling", "must be 1 in a run with shear-wave probes");
  }
  const Material& gm = sim.materials[grain];
  {
    // The inertial number of each shear at its cell pressure.
    Subsection s(prm, "Triaxial");
    Subsection st(prm, "Stages");
    double sigma = 0;
    for (std::size_t k = 0; k < cs.stages.size(); ++k) {
      const Stage& g = cs.stages[k];
      if (g.type == Stage::Type::consolidate)
        sigma = g.confining_stress;
      if (g.type != Stage::Type::shear)
        continue;
      const double in = inertial_number(g.strain_rate, cs.specimen.d50, gm.density, sigma);
      Subsection sk(prm, "Stage " + std::to_string(k + 1));
      if (in > 1e-2)
        prm.fail("axial strain rate", "inertial number " + std::to_string(in) +
                                          " > 1e-2: the shear would not be quasi-static");
      if (in > 1e-3)
        std::cerr << "cemdem: warning: stage " << k + 1 << ": inertial number " << in
                  << " > 1e-3; the response may depend on the strain rate\n";
    }
  }
  if (settings.time_step > 0) {
    const double limit =
        rayleigh_time_step(0.5 * cs.specimen.gsd.d_min, gm.density * settings.density_scaling, gm);
    if (settings.time_step > limit) {
      Subsection s(prm, "Integration");
      prm.fail("time step",
               "above the Rayleigh step " + std::to_string(limit) + " s of the smallest grain");
    }
  }
  if (settings.skin == 0)
    settings.skin = 0.1 * cs.specimen.gsd.d_min;
  bool cemented = false;
  for (const Stage& g : cs.stages)
    cemented = cemented || g.type == Stage::Type::install_bonds || g.cement_for_probe;
  sim.set_pair_interaction(make_pair_law(laws, cemented, effects));
  // Also without cement when an effect acts on the contacts.
  BondedHertzMindlinLaw* bonded = dynamic_cast<BondedHertzMindlinLaw*>(&sim.pair_interaction());
  if (cemented) {
    if (bond_parameters.gap_tolerance > settings.skin) {
      Subsection s(prm, "Bonds");
      prm.fail("gap tolerance",
               "must not exceed the Verlet skin " + std::to_string(settings.skin) + " m");
    }
  }
  apply_simulation_settings(settings, sim, prm, false);

  std::unique_ptr<LateralBoundary> lateral;
  if (cs.fe_shell) {
    const membrane::MembraneParameters mp = sleeve_on_specimen(
        sleeve, cs.specimen, cs.shell.element_size, cs.shell.thickness_over_radius);
    try {
      mp.validate();
    } catch (const std::invalid_argument& e) {
      throw Error(prm.source() + ": subsection Membrane: " + e.what());
    }
    lateral = std::make_unique<FeShell>(mp, wall, cs.shell);
  } else {
    lateral = std::make_unique<StackedWalls>(cs.rings, 0.5 * cs.specimen.diameter(), 0.0,
                                             cs.specimen.height(), wall, cs.gain);
  }
  TriaxialCell cell(sim, cs.specimen.height(), std::move(lateral), wall, cs.gain);

  const CheckpointSettings checkpoint = parse_checkpoint_parameters(prm);
  std::unique_ptr<Hdf5Archive> resume;
  if (!options.restart.empty()) {
    resume = open_checkpoint(options.restart, options.parameters);
    namespace fs = std::filesystem;
    if (fs::weakly_canonical(fs::absolute(options.restart).parent_path()) !=
        fs::weakly_canonical(fs::absolute(options.output_dir)))
      throw Error("--restart " + options.restart.string() +
                  ": a run continues in the directory of its checkpoint, not in " +
                  options.output_dir.string() + " (omit --output or give that directory)");
  }
  // A boundary that cannot save its state is found before any output.
  bool checkpoints = true;
  std::string no_checkpoint_reason;
  try {
    MemoryArchive probe;
    for (std::size_t k = 0; k < sim.boundaries().size(); ++k) {
      ArchiveScope sb(probe, std::to_string(k));
      sim.boundaries()[k]->save(probe);
    }
  } catch (const Error& e) {
    if (checkpoint.interval > 0 || options.stop_after_steps > 0 || resume) {
      Subsection s(prm, "Checkpoint");
      prm.fail("interval", e.what());
    }
    checkpoints = false;
    no_checkpoint_reason = e.what();
    std::cerr << "cemdem: note: no checkpoints for this case: " << e.what() << '\n';
  }

  std::filesystem::create_directories(options.output_dir);
  const std::filesystem::path checkpoint_file = options.output_dir / "checkpoint.h5";
  remove_temporaries(checkpoint_file);
  StageLoop loop;
  if (resume) {
    sim.load(*resume);
    cell.load(*resume);
    loop.load(*resume);
  } else {
    std::filesystem::remove(checkpoint_file); // an earlier run's, whose outputs are replaced
  }
  TriaxialOutput out(options.output_dir, sim, cell, resume.get());
  // From here on SIGINT and SIGTERM stop the run at the next step of the
  // stage loop (a specimen being generated is finished first) with a checkpoint.
  const InterruptGuard interrupt_guard;
  const auto wall_start = std::chrono::steady_clock::now();

  if (!resume) {
    if (options.progress)
      std::cerr << "cemdem: generating " << cs.specimen.particle_count() << " grains\n";
    const SpecimenReport rep = generate_specimen(sim, cell, grain, cs.specimen);
    out.set_specimen(rep);
    apply_time_step(settings, sim, prm);
    out.reference_state();
    try {
      out.snapshot();
    } catch (const WriteError& e) {
      throw out.write_failed(e, "", "");
    }
  } else {
    std::cerr << "cemdem: restarting from " << options.restart.string() << " at step "
              << sim.steps_done() << " (stage " << loop.stage + 1 << ")\n";
  }

  bool recorded = !resume; // the state the loop starts from is checked and kept
  auto advance = [&](std::size_t stage) {
    if (bonded)
      bonded->set_loading_state(out.axial_strain());
    cell.before_step();
    sim.step();
    cell.after_step();
    ++loop.steps;
    if (loop.steps % cs.output_every == 0) {
      out.record(stage);
      recorded = true;
    }
  };

  // Checkpoints are taken at the top of a loop iteration, where the loop
  // state is complete. Between them the last state that passed the
  // stability check is kept in memory, to be written when the run fails.
  constexpr std::uint64_t kNone = ~std::uint64_t{0};
  MemoryArchive good;
  std::uint64_t good_step = kNone, file_step = resume ? sim.steps_done() : kNone;
  bool skip_top = resume != nullptr; // the state just loaded is that checkpoint
  auto save_state = [&](StateArchive& a) {
    put_case_identity(a, options.parameters, options.case_file);
    sim.save(a);
    cell.save(a);
    loop.save(a);
    out.save(a);
  };
  std::size_t checkpoint_writes = 0;
  double checkpoint_seconds = 0;
  auto write_checkpoint = [&](const std::function<void(StateArchive&)>& fill, std::uint64_t at) {
    const auto t0 = std::chrono::steady_clock::now();
    auto a = Hdf5Archive::create(checkpoint_file);
    fill(*a);
    a->commit();
    file_step = at;
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++checkpoint_writes;
    checkpoint_seconds += dt;
    out.set_checkpoint_report({{"file", checkpoint_file.string()},
                               {"writes", checkpoint_writes},
                               {"write_time_s_total", checkpoint_seconds},
                               {"write_time_s_last", dt},
                               {"bytes", std::filesystem::file_size(checkpoint_file)},
                               {"step", at}});
  };
  // What continues the run, in the words of the command line.
  const std::string restart_command = [&] {
    std::string c = "cemdem run " + options.case_file.string();
    for (const std::string& s : options.overrides)
      c += " --set \"" + s + "\"";
    return c + " --restart " + checkpoint_file.string();
  }();
  auto stop_on_signal = [&](int sig, std::uint64_t now) {
    const std::string name = signal_name(sig);
    out.interrupted(name, checkpoints ? restart_command : "", no_checkpoint_reason);
    const std::string at = "interrupted by " + name + " at step " + std::to_string(now);
    if (!checkpoints)
      throw Interrupted(
          at + "; no checkpoint: this case cannot be restarted (" + no_checkpoint_reason + ")", 4);
    throw Interrupted(at + "; checkpoint written; continue with: " + restart_command, 4);
  };
  // A full disk or a file-size limit: nothing more is written but the
  // summary, if it fits; the last checkpoint is intact.
  auto write_failed = [&](const WriteError& e) {
    return out.write_failed(e,
                            file_step == kNone ? ""
                                               : checkpoint_file.string() + " (step " +
                                                     std::to_string(file_step) + ")",
                            checkpoints ? restart_command : "");
  };
  auto top_of_iteration = [&] {
    if (skip_top) {
      skip_top = false;
      return;
    }
    const std::uint64_t now = sim.steps_done();
    const int sig = interrupt_signal();
    const bool due = checkpoints && checkpoint.interval > 0 && now % checkpoint.interval == 0;
    const bool stop = sig != 0 || (options.stop_after_steps > 0 && now >= options.stop_after_steps);
    if (!recorded && !due && !stop)
      return;
    check_stable(sim, cell);
    recorded = false;
    if (checkpoints && (due || stop)) {
      write_checkpoint(save_state, now);
    } else if (checkpoints) {
      good.clear();
      save_state(good);
      good_step = now;
    }
    if (sig != 0)
      stop_on_signal(sig, now);
    if (stop)
      throw Interrupted("stopped after step " + std::to_string(now) +
                        " as asked (--stop-after-steps); continue with --restart " +
                        checkpoint_file.string());
  };

  auto install = [&](std::size_t stage) {
    const BondInstallationOptions bo = resolve_bond_options(bond_parameters, sim);
    const BondInstallationReport r = install_bonds(sim, bo, bond_parameters.cement);
    // Stiff bonds may need a shorter step than the contacts alone. Their
    // limit 2/omega_max is a stability bound (not the Rayleigh wave
    // criterion the safety factor is for): half of it is margin enough.
    if (sim.time_step() > 0.5 * r.stable_time_step)
      sim.set_time_step(0.5 * r.stable_time_step);
    out.set_bond_installation(
        {{"stage", stage},
         {"candidates", r.candidates},
         {"installed", r.installed},
         {"fraction", r.fraction},
         {"bond_radius",
          bo.radius_mode == BondInstallationOptions::Radius::absolute ? bo.radius : 0.0},
         {"cement_content", r.cement_content},
         {"requested_cement_content", bond_parameters.cement_content},
         {"time_step", sim.time_step()}});
    if (options.progress)
      std::cerr << "cemdem: " << r.installed << " bonds on " << r.candidates
                << " candidate contacts, cement content " << 100.0 * r.cement_content << " %\n";
    loop.sigma_bonded = loop.confining_stress;
  };

  // Shear-wave probes: from the current state, which is restored after them.
  SwaveOutput swave(options.output_dir);
  RestorePoint before_probe, rested;
  auto probe = [&](std::size_t stage, bool during_shear, bool cement) {
    ProbeInfo info;
    info.stage = stage;
    info.during_shear = during_shear;
    info.state = cell.state();
    info.axial_strain = out.axial_strain();
    info.time = sim.time();
    before_probe.save(sim, cell);
    if (cement)
      install(stage);
    const bool bonds = bonded && bonded->counts().total() > 0;
    info.history =
        !bonds ? "uncemented" : (loop.sigma_bonded == loop.confining_stress ? "LBC" : "CBL");
    info.cement_content = bonds ? bond_parameters.cement_content : 0.0;
    const int id = swave.next_id();
    ProbeHooks hooks;
    hooks.step = [&] {
      if (bonded)
        bonded->set_loading_state(out.axial_strain());
      cell.before_step();
      sim.step();
      cell.after_step();
    };
    hooks.save = [&] { rested.save(sim, cell); };
    hooks.restore = [&] { rested.restore(sim, cell); };
    hooks.snapshot = [&](double t, std::size_t ref) { return out.probe_snapshot(id, t, ref); };
    const ProbeOutcome o = run_swave_probe(sim, cell, cs.swave, cs.specimen.d50, hooks);
    before_probe.restore(sim, cell);
    if (cement)
      loop.sigma_bonded = -1;
    swave.add(info, o);
    if (options.progress)
      std::cerr << "cemdem: probe " << id << " (" << info.history
                << ", p = " << info.state.p() / 1e3 << " kPa, axial strain "
                << 100 * info.axial_strain << " %): Vs = " << o.analysis.vs
                << " m/s cross-correlation, " << o.analysis.vs_sts_ls << " m/s start-to-start at "
                << o.frequency << " Hz\n";
  };
  try {
    for (; loop.stage < cs.stages.size(); ++loop.stage, loop.started = false) {
      const std::size_t k = loop.stage;
      const Stage& g = cs.stages[k];
      out.begin_stage(k + 1, g);
      Progress progress("stage " + std::to_string(k + 1) + " " + g.name(), options.progress);
      switch (g.type) {
      case Stage::Type::consolidate: {
        if (!loop.started) {
          loop.confining_stress = g.confining_stress;
          cell.isotropic(g.confining_stress);
          loop.stage_steps = 0;
          loop.started = true;
        }
        for (;;) {
          top_of_iteration();
          advance(k + 1);
          const std::size_t n = ++loop.stage_steps;
          if (n % 100 == 0) {
            const double err = cell.stress_error();
            if (err < cs.stress_tol && unbalanced_force_ratio(sim) < cs.ufr_tol)
              break;
            std::ostringstream d;
            d << "stress error " << std::setprecision(3) << err;
            progress.update(std::min(0.99, cs.stress_tol / std::max(err, cs.stress_tol)), d.str());
          }
          if (g.max_steps && n >= g.max_steps) {
            std::ostringstream m;
            m << "stage " << k + 1 << " (consolidate to " << g.confining_stress
              << " Pa) did not converge in " << n << " steps: stress error " << cell.stress_error()
              << ", unbalanced force ratio " << unbalanced_force_ratio(sim);
            throw Error(m.str());
          }
        }
        break;
      }
      case Stage::Type::install_bonds:
        install(k + 1);
        break;
      case Stage::Type::probe:
        probe(k + 1, false, g.cement_for_probe);
        break;
      case Stage::Type::shear: {
        if (!loop.started) {
          out.begin_shear();
          cell.shear(g.strain_rate, loop.confining_stress);
          loop.next_vtk_strain = out.axial_strain() + cs.vtk_strain;
          loop.next_probe = 0;
          loop.stage_steps = 0;
          loop.started = true;
        }
        // Probes at the start of shear (axial strain 0) come before its first step.
        while (loop.next_probe < g.probe_strains.size() &&
               out.axial_strain() >= g.probe_strains[loop.next_probe] - 1e-12)
          probe(k + 1, true, false), ++loop.next_probe;
        while (out.axial_strain() < g.axial_strain) {
          top_of_iteration();
          advance(k + 1);
          ++loop.stage_steps;
          while (loop.next_probe < g.probe_strains.size() &&
                 out.axial_strain() >= g.probe_strains[loop.next_probe])
            probe(k + 1, true, false), ++loop.next_probe;
          if (cs.vtk_strain > 0 && out.axial_strain() >= loop.next_vtk_strain) {
            out.snapshot();
            loop.next_vtk_strain += cs.vtk_strain;
          }
          if (loop.steps % 200 == 0) {
            std::ostringstream d;
            d << "axial strain " << std::setprecision(3) << 100.0 * out.axial_strain() << " %";
            progress.update(out.axial_strain() / g.axial_strain, d.str());
          }
        }
        break;
      }
      }
      progress.finish();
      // Installing bonds rebuilds the pair list: the last step's pair forces no
      // longer match it until the next step, so there is nothing new to record.
      if (g.type != Stage::Type::install_bonds && g.type != Stage::Type::probe) {
        out.record(k + 1);
        out.end_stage(k + 1);
        out.snapshot();
        recorded = true;
      }
    }
    check_stable(sim, cell);
    if (checkpoints)
      write_checkpoint(save_state, sim.steps_done());
  } catch (const Interrupted&) {
    throw;
  } catch (const WriteError& e) {
    throw write_failed(e);
  } catch (const Error& e) {
    std::string kept;
    if (checkpoints) {
      try {
        if (good_step != kNone && (file_step == kNone || good_step > file_step))
          write_checkpoint([&](StateArchive& a) { good.copy_to(a); }, good_step);
        if (file_step != kNone)
          kept = checkpoint_file.string() + " (step " + std::to_string(file_step) + ")";
      } catch (const Error& w) {
        std::cerr << "cemdem: warning: the last good checkpoint could not be written: " << w.what()
                  << '\n';
      }
    }
    out.fail(e.what(), kept);
  }
  try {
    if (!swave.empty()) {
      out.add_summary("swave", swave.summary());
      swave.write_plots();
    }
    const double wall_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    out.finish(options, wall_time);
  } catch (const WriteError& e) {
    throw write_failed(e);
  }
}

} // namespace cemdem
