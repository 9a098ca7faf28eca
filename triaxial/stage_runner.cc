#include "triaxial/stage_runner.h"

#include "base/error.h"
#include "dem/bond_carrier.h"
#include "dem/progress.h"
#include "dem/simulation.h"
#include "triaxial/measurements.h"
#include "triaxial/run_checkpoint.h"
#include "triaxial/triaxial_output.h"
#include "triaxial/triaxial_run.h"

#include <iomanip>
#include <iostream>
#include <sstream>

namespace cemdem {

SerialStageSink::SerialStageSink(TriaxialRun& run, TriaxialOutput& out, RunCheckpoints& checkpoints)
    : run_(run), sim_(run.sim()), probes_(run.sim()), out_(out), checkpoints_(checkpoints) {}

void SerialStageSink::begin_stage(std::size_t number, const Stage& g) {
  out_.begin_stage(number, g);
}
void SerialStageSink::end_stage(std::size_t number) {
  out_.end_stage(number);
}
void SerialStageSink::begin_shear() {
  out_.begin_shear();
}
void SerialStageSink::record(std::size_t stage) {
  out_.record(stage);
  checkpoints_.recorded();
}
void SerialStageSink::snapshot() {
  out_.snapshot();
}
void SerialStageSink::set_bond_installation(const nlohmann::json& report) {
  out_.set_bond_installation(report);
}
void SerialStageSink::add_summary(const std::string& key, const nlohmann::json& value) {
  out_.add_summary(key, value);
}
std::size_t SerialStageSink::probe_snapshot(int id, double time, std::size_t reference) {
  return out_.probe_snapshot(id, time, reference);
}
std::unique_ptr<StatePoint> SerialStageSink::state_point() {
  return std::make_unique<RestorePoint>(run_);
}
void SerialStageSink::top_of_iteration() {
  checkpoints_.top_of_iteration();
}
double SerialStageSink::unbalanced_force_ratio() {
  return cemdem::unbalanced_force_ratio(sim_);
}

StageRunner::StageRunner(TriaxialRun& run, StageSink& out, StageLoop& loop,
                         const StageRunSettings& settings, SwaveOutput* swave)
    : run_(run), out_(out), loop_(loop), s_(settings), swave_(swave) {}

void StageRunner::run() {
  for (; loop_.stage < s_.stages.size(); ++loop_.stage, loop_.started = false) {
    const std::size_t number = loop_.stage + 1;
    const Stage& g = s_.stages[loop_.stage];
    out_.begin_stage(number, g);
    Progress progress("stage " + std::to_string(number) + " " + g.name(), s_.progress);
    switch (g.type) {
    case Stage::Type::consolidate:
      consolidate(number, g, progress);
      break;
    case Stage::Type::install_bonds:
      install_bonds(number);
      break;
    case Stage::Type::probe:
      probe(number, false, g.cement_for_probe);
      break;
    case Stage::Type::shear:
      shear(number, g, progress);
      break;
    }
    progress.finish();
    // Installing bonds rebuilds the pair list: the last step's pair forces no
    // longer match it until the next step, so there is nothing new to record.
    if (g.type != Stage::Type::install_bonds && g.type != Stage::Type::probe) {
      out_.record(number);
      out_.end_stage(number);
      out_.snapshot();
    }
  }
}

void StageRunner::advance(std::size_t number) {
  run_.step();
  ++loop_.steps;
  if (loop_.steps % s_.output_every == 0)
    out_.record(number);
}

void StageRunner::consolidate(std::size_t number, const Stage& g, Progress& progress) {
  TriaxialCell& cell = run_.cell();
  if (!loop_.started) {
    loop_.confining_stress = g.confining_stress;
    cell.isotropic(g.confining_stress);
    loop_.stage_steps = 0;
    loop_.started = true;
  }
  for (;;) {
    out_.top_of_iteration();
    advance(number);
    const std::size_t n = ++loop_.stage_steps;
    if (n % 100 == 0) {
      const double err = cell.stress_error();
      if (err < s_.stress_tolerance && out_.unbalanced_force_ratio() < s_.unbalanced_force_ratio)
        return;
      std::ostringstream d;
      d << "stress error " << std::setprecision(3) << err;
      progress.update(std::min(0.99, s_.stress_tolerance / std::max(err, s_.stress_tolerance)),
                      d.str());
    }
    if (g.max_steps && n >= g.max_steps) {
      std::ostringstream m;
      m << "stage " << number << " (consolidate to " << g.confining_stress
        << " Pa) did not converge in " << n << " steps: stress error " << cell.stress_error()
        << ", unbalanced force ratio " << out_.unbalanced_force_ratio();
      throw Error(m.str());
    }
  }
}

void StageRunner::shear(std::size_t number, const Stage& g, Progress& progress) {
  if (!loop_.started) {
    if (run_.gauge().begin_shear())
      out_.begin_shear();
    run_.cell().shear(g.strain_rate, loop_.confining_stress);
    loop_.next_vtk_strain = run_.axial_strain() + s_.vtk_strain;
    loop_.next_probe = 0;
    loop_.stage_steps = 0;
    loop_.started = true;
  }
  // Probes at the start of shear (axial strain 0) come before its first step.
  probes_due(number, g, 1e-12);
  while (run_.axial_strain() < g.axial_strain) {
    out_.top_of_iteration();
    advance(number);
    ++loop_.stage_steps;
    probes_due(number, g, 0.0);
    if (s_.vtk_strain > 0 && run_.axial_strain() >= loop_.next_vtk_strain) {
      out_.snapshot();
      loop_.next_vtk_strain += s_.vtk_strain;
    }
    if (loop_.steps % 200 == 0) {
      std::ostringstream d;
      d << "axial strain " << std::setprecision(3) << 100.0 * run_.axial_strain() << " %";
      progress.update(run_.axial_strain() / g.axial_strain, d.str());
    }
  }
}

void StageRunner::probes_due(std::size_t number, const Stage& g, double slack) {
  while (loop_.next_probe < g.probe_strains.size() &&
         run_.axial_strain() >= g.probe_strains[loop_.next_probe] - slack) {
    probe(number, true, false);
    ++loop_.next_probe;
  }
}

void StageRunner::install_bonds(std::size_t number) {
  Simulation& sim = run_.sim();
  const CaseBonds installed = out_.install_bonds(sim, s_.bonds);
  const BondInstallationOptions& bo = installed.options;
  const BondInstallationReport& r = installed.report;
  out_.set_bond_installation(
      {{"stage", number},
       {"candidates", r.candidates},
       {"installed", r.installed},
       {"fraction", r.fraction},
       {"bond_radius",
        bo.radius_mode == BondInstallationOptions::Radius::absolute ? bo.radius : 0.0},
       {"cement_content", r.cement_content},
       {"requested_cement_content", s_.bonds.cement_content},
       {"time_step", sim.time_step()}});
  if (s_.progress)
    std::cerr << "cemdem: " << r.installed << " bonds on " << r.candidates
              << " candidate contacts, cement content " << 100.0 * r.cement_content << " %\n";
  loop_.sigma_bonded = loop_.confining_stress;
}

void StageRunner::probe(std::size_t number, bool during_shear, bool cement) {
  ProbeSystem& sys = out_.probe_system();
  if (!before_probe_) {
    before_probe_ = out_.state_point();
    rested_ = out_.state_point();
  }
  ProbeInfo info;
  info.stage = number;
  info.during_shear = during_shear;
  info.state = run_.cell().state();
  info.axial_strain = run_.axial_strain();
  info.time = run_.sim().time();
  before_probe_->save();
  if (cement)
    install_bonds(number);
  std::vector<double> bonds{0.0};
  if (const Simulation* whole = sys.whole())
    if (const BondCarrier* carrier = whole->pair_interaction().bond_carrier())
      bonds[0] = static_cast<double>(carrier->counts().total());
  sys.share(bonds);
  info.history =
      bonds[0] == 0 ? "uncemented" : (loop_.sigma_bonded == loop_.confining_stress ? "LBC" : "CBL");
  info.cement_content = bonds[0] > 0 ? s_.bonds.cement_content : 0.0;
  const int id = swave_ ? swave_->next_id() : 0; // rank 0 names the probes it writes
  std::size_t steps = 0;
  ProbeHooks hooks;
  hooks.step = [&] {
    run_.step();
    ++steps;
  };
  hooks.save = [&] { rested_->save(); };
  hooks.restore = [&] { rested_->restore(); };
  hooks.snapshot = [&](double t, std::size_t ref) { return out_.probe_snapshot(id, t, ref); };
  ProbeOutcome o = run_swave_probe(sys, run_.cell(), s_.swave, s_.d50, hooks);
  o.steps = steps;
  before_probe_->restore();
  if (cement)
    loop_.sigma_bonded = -1;
  if (swave_)
    swave_->add(info, o);
  if (s_.progress)
    std::cerr << "cemdem: probe " << id << " (" << info.history << ", p = " << info.state.p() / 1e3
              << " kPa, axial strain " << 100 * info.axial_strain << " %): Vs = " << o.analysis.vs
              << " m/s cross-correlation, " << o.analysis.vs_sts_ls << " m/s start-to-start at "
              << o.frequency << " Hz\n";
}

void StageRunner::write_probe_results() {
  if (!swave_ || swave_->empty())
    return;
  out_.add_summary("swave", swave_->summary());
  swave_->write_plots();
}

} // namespace cemdem
