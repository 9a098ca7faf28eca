#pragma once
// The stage loop of a triaxial run (the stages are triaxial/stages.h): one
// handler per stage type, all stepping the system through TriaxialRun::step()
// and meeting the checkpoints (RunCheckpoints) at the top of each iteration.

#include "dem/bond_installation.h"
#include "triaxial/restore_point.h"
#include "triaxial/stages.h"
#include "triaxial/swave_output.h"
#include "triaxial/swave_stage.h"

#include <filesystem>
#include <vector>

namespace cemdem {

class Progress;
class RunCheckpoints;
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

class StageRunner {
public:
  // `loop`: where the run is (fresh, or loaded from a checkpoint).
  StageRunner(TriaxialRun& run, TriaxialOutput& out, RunCheckpoints& checkpoints, StageLoop& loop,
              const StageRunSettings& settings, const std::filesystem::path& output_dir);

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
  TriaxialOutput& out_;
  RunCheckpoints& checkpoints_;
  StageLoop& loop_;
  const StageRunSettings& s_;
  SwaveOutput swave_;
  RestorePoint before_probe_, rested_;
};

} // namespace cemdem
