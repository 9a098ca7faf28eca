#pragma once
// The quasi-static peer of the shear-wave probe: the small-strain shear
// modulus G of the specimen's centre from a tiny simple shear, and the
// long-wavelength shear-wave speed sqrt(G/ρ) it implies. It is the answer the
// travel-time picks (travel_time.h) should find when the pulse is long against
// the grains (no dispersion) and short against the specimen (no near field,
// no reflections): the reference the probe's two picks are judged by.
//
// From the rested state, over `time` T:
//  - ramp (T/2): the grains within `grip` of either end (the whole
//    cross-section) move with the velocity of the simple shear
//    v_x = (γ/(T/2)) (z - z_mid) (Particles::fixed, no spin); the others start
//    with it and their velocity relative to it is damped (time constant T/10),
//    so that the contacts' tangential springs take the shear as it happens;
//  - hold (T/2): the grips stop where they are, the others relax under the same
//    damping of their velocities.
// The same run with γ = 0 from the same state is subtracted, so that what the
// specimen does anyway cancels. The boundaries are held throughout.
//
// In a central region (radius `region` x the cell radius, clear of the grips by
// one D50), with V its volume:
//   strain  γ_xz = ∂u_x/∂z + ∂u_z/∂x of the least-squares displacement
//           gradient of its grains;
//   stress  σ_xz = -(S_xz + S_zx)/(2V), tension positive, with the Love–Weber
//           sum S = Σ w f ⊗ l over the force-carrying pairs (f on j, l from i
//           to j; w = 1 with both grains in the region, 1/2 with one);
//   density ρ = M/V, M the mass of its grains.
// G = Δσ_xz/Δγ_xz and Vs = sqrt(G/ρ) = sqrt(-ΔS̄_xz/(M Δγ_xz)): V cancels.
// In a homogeneous linear medium σ = C ε holds at every point and so for the
// averages over any region: the end effects of the grips and the bending of a
// short specimen between frictionless walls enter stress and strain alike. The
// modulus measured is the x-z one (c44), that of an S-wave along z polarised
// along x, the probe's.

#include "dem/particles.h"
#include "triaxial/probe_system.h"

#include <functional>

namespace cemdem {

class Simulation;

struct StaticShearSettings {
  double strain = 0;    // engineering shear strain γ imposed by the grips [-]; 0: none
  double time = 0.05;   // T, ramp then hold [s]
  double grip = 0;      // thickness of each grip [m]
  double region = 0.5;  // radius of the measuring region over the cell radius [-]
  double clearance = 0; // the region's distance from the grips [m]
};

struct StaticShear {
  double strain = 0;      // γ_xz measured in the region [-]
  double modulus = 0;     // G [Pa]
  double density = 0;     // ρ of the region [kg/m^3]
  double vs = 0;          // sqrt(G/ρ) [m/s] (0 when G <= 0)
  std::size_t grains = 0; // in the region
};

// Runs the shear and its γ = 0 twin on the specimen between z_bottom and z_top
// in a cell of radius `cell_radius` [m] about the z axis. `step` advances the
// whole system one step with the boundaries held; `restore` returns to the
// state the runs start from (both runs start from it and it is restored after
// each). Throws Error when the region holds fewer than 10 grains.
// Collective: the region and the grips are chosen, and the displacements
// and pair sums read, on the whole state (ProbeSystem::whole); every rank
// moves its own grains and gets the result.
StaticShear run_static_shear(ProbeSystem& sys, double z_bottom, double z_top, double cell_radius,
                             const StaticShearSettings& s, const std::function<void()>& step,
                             const std::function<void()>& restore);
// The same on a serial simulation.
StaticShear run_static_shear(Simulation& sim, double z_bottom, double z_top, double cell_radius,
                             const StaticShearSettings& s, const std::function<void()>& step,
                             const std::function<void()>& restore);

// `steps` calls of `step`, each followed by the damping v -> v_ref + keep (v -
// v_ref) of every particle's velocity (spins: w -> keep w), v_ref = reference(k)
// or zero when empty.
void damped_steps(Simulation& sim, std::size_t steps, double keep,
                  const std::function<void()>& step,
                  const std::function<Vec3(std::size_t)>& reference = {});

} // namespace cemdem
