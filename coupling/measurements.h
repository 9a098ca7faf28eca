#pragma once
// Specimen-scale quantities computed from the particles and their contacts.

#include "dem/simulation.h"

#include <array>
#include <vector>

namespace cemdem {

using Tensor3 = std::array<std::array<double, 3>, 3>;

// Touching pairs per particle.
std::vector<int> contact_counts(const Simulation& sim);

struct ContactStatistics {
  double coordination = 0;     // 2 x touching pairs / particles [-]
  std::size_t floaters = 0;    // particles with fewer than 3 touching pairs
  double mean_overlap = 0;     // mean overlap of touching pairs / their mean diameter [-]
  double mean_normal_force = 0; // [N]
};
ContactStatistics contact_statistics(const Simulation& sim);

// Love–Weber average stress of the particle contacts (and bonds) in `volume`:
// sigma_ij = (1/V) sum_c f_i l_j over the pair forces of the last step, with
// l the branch vector from centre i to centre j and f the force on j, so that
// compression is positive, as in soil mechanics [Pa].
Tensor3 love_weber_stress(const Simulation& sim, double volume);

// Mean magnitude of the net force on the particles over the mean magnitude of
// the pair forces [-]: ~0 in static equilibrium.
double unbalanced_force_ratio(const Simulation& sim);

// Solid volume of the particles [m^3].
double solid_volume(const Particles& p);

} // namespace cemdem
