#pragma once
// The stages of a triaxial test as data: each is a target, a control law and
// an end condition, run one after the other by the same step loop.
//
//   consolidate    all boundaries under stress servo to `confining stress`;
//                  ends when every boundary is within the stress tolerance and
//                  the unbalanced-force ratio is below its threshold
//   install bonds  cement the contacts as they are (LBC at the current stress,
//                  CBL when followed by more consolidation); instantaneous
//   shear          platens at `axial strain rate`, lateral boundary at the last
//                  confining stress; ends at `axial strain`; pauses for a
//                  shear-wave probe at each of `probe at axial strains`
//   shear wave probe
//                  one probe (triaxial/swave_stage.h) from the current state,
//                  which is restored after it; with `cement for probe` the
//                  bonds are installed for the probe only (LBC at this stress)
//
// The specimen is always generated first; a sequence must consolidate before it
// shears or cements.

#include "dem/state_archive.h"

#include <cmath>
#include <string>
#include <vector>

namespace cemdem {

class ParameterSet;

// Inertial number I = rate d sqrt(density / p) of a shear at strain rate
// `rate` [1/s], grain size d [m], grain density [kg/m^3] and mean stress p [Pa]:
// quasi-static below ~1e-3.
inline double inertial_number(double rate, double d, double density, double p) {
  return rate * d * std::sqrt(density / p);
}

struct Stage {
  enum class Type { consolidate, install_bonds, shear, probe };
  Type type = Type::consolidate;
  double confining_stress = 100e3;   // [Pa]
  double axial_strain = 0.1;         // end of shear [-]
  double strain_rate = 0.01;         // [1/s]
  std::size_t max_steps = 0;         // 0: no limit
  std::vector<double> probe_strains; // shear: probe at these axial strains [-], ascending
  bool cement_for_probe = false;     // probe: install bonds for this probe only (LBC)
  std::string name() const;
};

void declare_stage_parameters(ParameterSet& prm, int max_stages = 24);
// Reads and checks the sequence (order, stresses, strains).
std::vector<Stage> parse_stage_parameters(ParameterSet& prm);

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

} // namespace cemdem
