#pragma once
// The stage loop of a triaxial run (the stages are triaxial/stages.h): one
// handler per stage type, all stepping the system through TriaxialRun::step()
// and meeting the checkpoints (RunCheckpoints) at the top of each iteration.

#include "dem/bond_installation.h"
#include "triaxial/probe_system.h"
#include "triaxial/restore_point.h"
#include "triaxial/stages.h"
#include "triaxial/swave_output.h"
#include "triaxial/swave_stage.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace cemdem {

class Progress;
class RunCheckpoints;
class Simulation;
class TriaxialOutput;
class TriaxialRun;

// What the stage loop reads from the case.
struct StageRunSettings {
  std::vector<Stage> stages;
  double stress_tolerance = 0.01;       // consolidation: largest boundary stress error [-]
  double unbalanced_force_ratio = 0.01; // consolidation: mean net over contact force [-]
  std::size_t output_every = 500;       // steps between rows of history.csv [-]
  double vtk_strain = 0.01;             // axial strain between shear snapshots [-]
  SwaveSettings swave;                  // the shear-wave probes
  double d50 = 0;                       // of the specimen, for the probe's zones [m]
  BondParameters bonds;                 // what an install-bonds stage puts in
  bool progress = true;                 // progress lines on stderr
};

// Where the stage loop's rows, snapshots, reports and checkpoints go, and
// what it decides by that needs the whole state: in a serial run the run's
// TriaxialOutput and RunCheckpoints on its own state (SerialStageSink); in
// a distributed run rank 0's, on the state assembled from the ranks
// (distributed/triaxial_case.cc).
class StageSink {
public:
  virtual ~StageSink() = default;
  virtual void begin_stage(std::size_t number, const Stage& g) = 0;
  virtual void end_stage(std::size_t number) = 0;
  virtual void begin_shear() = 0;
  // A row of history.csv, which the next checkpoint check looks at.
  virtual void record(std::size_t stage) = 0;
  virtual void snapshot() = 0;
  virtual void set_bond_installation(const nlohmann::json& report) = 0;
  virtual void add_summary(const std::string& key, const nlohmann::json& value) = 0;
  // A snapshot of a probe's state (TriaxialOutput::probe_snapshot): its index,
  // on every rank.
  virtual std::size_t probe_snapshot(int id, double time, std::size_t reference) = 0;
  // What a probe runs on, and a state it returns to (a new one per call).
  virtual ProbeSystem& probe_system() = 0;
  virtual std::unique_ptr<StatePoint> state_point() = 0;
  // RunCheckpoints::top_of_iteration.
  virtual void top_of_iteration() = 0;
  // unbalanced_force_ratio (triaxial/measurements.h) of the whole state.
  virtual double unbalanced_force_ratio() = 0;
  // The bonds of `bp` on the run's simulation `sim`, as install_case_bonds
  // (dem/bond_installation.h) installs them on a serial run.
  virtual CaseBonds install_bonds(Simulation& sim, const BondParameters& bp) = 0;
};

class SerialStageSink final : public StageSink {
public:
  SerialStageSink(TriaxialRun& run, TriaxialOutput& out, RunCheckpoints& checkpoints);
  void begin_stage(std::size_t number, const Stage& g) override;
  void end_stage(std::size_t number) override;
  void begin_shear() override;
  void record(std::size_t stage) override;
  void snapshot() override;
  void set_bond_installation(const nlohmann::json& report) override;
  void add_summary(const std::string& key, const nlohmann::json& value) override;
  std::size_t probe_snapshot(int id, double time, std::size_t reference) override;
  ProbeSystem& probe_system() override { return probes_; }
  std::unique_ptr<StatePoint> state_point() override;
  void top_of_iteration() override;
  double unbalanced_force_ratio() override;
  CaseBonds install_bonds(Simulation& sim, const BondParameters& bp) override {
    return install_case_bonds(sim, bp);
  }

private:
  TriaxialRun& run_;
  const Simulation& sim_;
  SerialProbeSystem probes_;
  TriaxialOutput& out_;
  RunCheckpoints& checkpoints_;
};

class StageRunner {
public:
  // `loop`: where the run is (fresh, or loaded from a checkpoint).
  // `swave`: the probes' results, with those of the run before a restart;
  // null: this process writes none (a distributed run's ranks but 0).
  StageRunner(TriaxialRun& run, StageSink& out, StageLoop& loop, const StageRunSettings& settings,
              SwaveOutput* swave);

  // Runs the stages from loop.stage to the last.
  void run();
  // The probes' entry of summary.json and their plots, when there were any.
  void write_probe_results();

private:
  // One step of the stage loop, with a row of history.csv when due.
  void advance(std::size_t number);
  void consolidate(std::size_t number, const Stage& g, Progress& progress);
  void shear(std::size_t number, const Stage& g, Progress& progress);
  // The probes of a shear whose strain has reached them (`slack` below it).
  void probes_due(std::size_t number, const Stage& g, double slack);
  void install_bonds(std::size_t number);
  // A shear-wave probe from the current state, which is restored after it;
  // with `cement`, on bonds installed for the probe only.
  void probe(std::size_t number, bool during_shear, bool cement);

  TriaxialRun& run_;
  StageSink& out_;
  StageLoop& loop_;
  const StageRunSettings& s_;
  SwaveOutput* swave_;
  std::unique_ptr<StatePoint> before_probe_, rested_;
};

} // namespace cemdem
