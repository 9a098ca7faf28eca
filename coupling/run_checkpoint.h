#pragma once
// Checkpoint and restart of a triaxial run: the "Checkpoint" parameters, the
// identity of the case a checkpoint belongs to, the position of the stage
// loop, and the instability check that decides which states are good.
//
// DIR/checkpoint.h5 (coupling/hdf5_archive.h) holds
//   case/        parameter_hash (FNV-1a 64 of every parameter but the
//                Checkpoint section), parameters (their JSON), case_file
//   simulation/  Simulation::save (particles, pairs, bonds, boundaries, ...)
//   cell/        TriaxialCell::save (control law and targets)
//   loop/        StageLoop (stage, steps done in it, shear targets)
//   output/      TriaxialOutput::save (how far each output file had got)
// and is replaced atomically every `interval` steps, at the end of the run,
// at the step after a SIGINT or SIGTERM (dem/interrupt.h), and, when a run
// goes unstable, by the last good state if that is newer.

#include "dem/state_archive.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>

namespace cemdem {

class ParameterSet;
class Simulation;
class TriaxialCell;
class Hdf5Archive;

struct CheckpointSettings {
  std::uint64_t interval = 0; // steps between checkpoints; 0: at the end and on failure only
};
void declare_checkpoint_parameters(ParameterSet& prm);
CheckpointSettings parse_checkpoint_parameters(ParameterSet& prm);

// FNV-1a 64 of the parameters' JSON (sorted keys) without the Checkpoint
// section, which may change between a run and its restart.
std::uint64_t parameter_hash(const nlohmann::json& parameters);
// Stores the case identity under case/.
void put_case_identity(StateArchive& a, const nlohmann::json& parameters,
                       const std::filesystem::path& case_file);
// Opens `path` for a restart of the case with these parameters. Throws one
// Error for a missing file, a file that is not a checkpoint, or a checkpoint
// of another case (naming the first parameter that differs).
std::unique_ptr<Hdf5Archive> open_checkpoint(const std::filesystem::path& path,
                                             const nlohmann::json& parameters);

// Where the stage loop of a triaxial run is: saved at the top of a loop
// iteration, so that the restarted loop re-enters at the same iteration.
struct StageLoop {
  std::size_t stage = 0;       // index of the current stage
  bool started = false;        // its control law is set (resume without setting it again)
  std::size_t stage_steps = 0; // steps done in the current stage
  std::size_t steps = 0;       // steps since the specimen was generated
  double confining_stress = 0; // of the last consolidation [Pa]
  double next_vtk_strain = 0;  // axial strain of the next ParaView snapshot in a shear [-]
  double sigma_bonded = -1;    // confining stress when the bonds went in (< 0: none) [Pa]
  std::size_t next_probe = 0;  // next of the shear stage's probe strains

  void save(StateArchive& a) const;
  void load(const StateArchive& a);
};

// Throws Error naming the first particle whose position or velocity is not
// finite, or that has left the cell (its centre beyond a platen face, or
// outside the lateral boundary's largest radius by more than its diameter),
// with the step, where it is, and the likely cause.
void check_stable(const Simulation& sim, const TriaxialCell& cell);

} // namespace cemdem
