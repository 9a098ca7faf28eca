#pragma once
// Installing parallel bonds (cement) in a packing, and the cement content.
//
// Which pairs. The candidates are the particle pairs whose surfaces touch or
// are closer than a gap tolerance (surface gap g = |x_b - x_a| - R_a - R_b <
// tol; tol = 0: touching pairs only) and that carry no bond yet. A fraction f
// of them is bonded, chosen uniformly at random and reproducibly: the
// candidates are sorted by (smaller global id, larger global id), shuffled
// with a hand-written Fisher–Yates on std::mt19937_64(seed) (whose output the
// standard fixes), and the first round(f N) are bonded. The result does not
// depend on the thread count, the local order of the particles or the
// platform. Each bond is oriented from the smaller global id (a) to the
// larger (b), aligned with the current normal and stress-free (parallel_bond.h).
// The bond store holds them in the order of the pair list at installation.
//
// Bond radius: R̄ = λ min(R_a, R_b) (PC2004), or one R̄ for every bond (the
// reference paper keeps the bond radius fixed), or the R̄ that a cement content
// requires (below). A bond wider than the smaller of its spheres is refused.
//
// Cement content (mass balance). Cement content cc is the mass of cement over
// the mass of the dry grains, both from their volumes and specific gravities
// (cement Gc = 3.15, quartz grains Gs = 2.65; reference paper §4):
//   cc = Gc Σ_bonds V_b / (Gs Σ_grains V_grain).
// The cement of one bond is the part of the cylinder of radius R̄ on the line
// of centres, between the two centres, that lies outside both grains: per
// sphere k (radius R_k, contact plane at h_k = R_k + g/2 from its centre)
//   V_k = π R̄² h_k - ∫_0^R̄ 2π r min(h_k, sqrt(R_k² - r²)) dr,
// evaluated in closed form (bond_cement_volume; it also handles overlap,
// h_k < R_k). For touching spheres (g = 0) it is
//   V_k = π R̄² R_k - (2π/3)(R_k³ - (R_k² - R̄²)^(3/2)) ≈ (π/4) R̄⁴/R_k  (R̄ << R_k),
// and V_b = V_a + V_b.
// Mean field (paper §4, "from D50 and CN"): equal spheres of diameter D50 in
// contact, CN contacts per particle, each bond shared by two particles, all
// contacts bonded (f = 1):
//   cc(R̄) = (CN/2) V_b(R̄; D50/2, D50/2, g = 0) Gc / (Gs π D50³/6),
// solved for R̄ by bisection (bond_radius_for_cement_content). The paper fixes
// R̄ from 5 % at f = 1 and then bonds f = 0.5 and 0.2 of the contacts for 2.5
// and 1 %; generally we take the R̄ that gives cc/f at f = 1, so that a
// fraction f of the contacts carries cc. On a real (polydisperse, slightly
// overlapping) packing the mean field differs from the specimen's sum by a few
// per cent, so by default R̄ is solved on the specimen itself: the R̄ for which
// the candidates, all bonded, hold cc/f exactly (calibrate_bond_radius). The
// realised content of the installed bonds is reported (realised_cement_content).
//
// Stiffness. The law uses stiffness per unit area k̄ [Pa/m] (PFC). Table 1 of
// the reference paper prints the bond stiffness as 5e8 and 1e9 "N/m". Two
// readings are offered (parameter 'stiffness unit', see parallel_bond.h for the
// estimate that decides between them): 'per area' (default) takes the numbers
// as PFC's k̄ in Pa/m; 'per bond' takes them as K in N/m and converts with the
// reference bond area, k̄ = K / (π R̄_ref²), R̄_ref = the bond radius of a D50
// pair (R̄ itself when all bonds have one radius), so a bond of the reference
// radius has exactly that stiffness. The S-wave issue checks the choice
// against the paper's +20 % Vs at 5 % cement.
//
// Installation needs a packing: particles and a current pair list (it rebuilds
// the neighbor list first). The gap tolerance must not exceed the Verlet skin,
// or pairs beyond the list would be missed. Bonds change the stable time step:
// the report gives the new one; the driver must lower its step if needed.

#include "dem/bond_carrier.h"
#include "dem/simulation.h"

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace cemdem {

struct CementProperties {
  double specific_gravity_cement = 3.15; // Gc [-]
  double specific_gravity_grains = 2.65; // Gs [-]
};

// Cement volume of one bond of radius `bond_radius` between spheres of radii
// ra, rb whose centres are `dist` apart (the cylinder outside both grains) [m^3].
double bond_cement_volume(double bond_radius, double ra, double rb, double dist);

// Mean-field cement content (by mass) of equal spheres of diameter d50 with cn
// bonded contacts per particle, bond radius R̄ [-].
double cement_content_mean_field(double bond_radius, double d50, double cn,
                                 const CementProperties& c = {});
// The R̄ [m] for which the mean field gives cement content cc at f = 1 (paper
// §4). Throws Error when cc needs R̄ > D50/2.
double bond_radius_for_cement_content(double cc, double d50, double cn,
                                      const CementProperties& c = {});

// Median grain diameter by mass of the particles [m].
double median_diameter_by_mass(const Particles& p);
// The same of grains of these radii [m] (any order).
double median_diameter_by_mass(std::span<const double> radii);
// Volume of the spheres of these radii [m], summed in their order [m^3].
double grain_volume(std::span<const double> radii);

struct BondInstallationOptions {
  enum class Radius { multiplier, absolute };
  Radius radius_mode = Radius::multiplier;
  double radius_multiplier = 0.5; // λ in R̄ = λ min(Ra, Rb) [-], (0, 1]
  double radius = 0;              // R̄ when radius_mode == absolute [m]
  double kn = 0;                  // k̄n, normal stiffness per unit area [Pa/m]
  double ks = 0;                  // k̄s, shear stiffness per unit area [Pa/m]
  double sigma_c = 5e6;           // σ̄c, tensile strength [Pa]
  double tau_c = 5e6;             // τ̄c, shear strength [Pa]
  double moment_factor = 1;       // β̄, the moments' share in σ and τ [-], [0, 1]
  double gap_tolerance = 0;       // bond pairs with surface gap below this [m]
  double fraction = 1;            // f, fraction of the candidates bonded [-]
  std::uint64_t seed = 1;
};

// Throws Error naming the option when a value is out of range.
void validate(const BondInstallationOptions& o);

struct BondInstallationReport {
  std::size_t candidates = 0;  // pairs within the gap tolerance, unbonded
  std::size_t installed = 0;   // bonds created
  double fraction = 0;         // installed / candidates
  double coordination = 0;     // 2 candidates / particles
  double cement_volume = 0;    // of the new bonds [m^3]
  double cement_content = 0;   // realised, of all bonds of the law [-]
  double stable_time_step = 0; // of the system with the bonds [s]
};

// Candidate pairs (global ids, a < b) of the current pair list.
struct BondCandidate {
  GlobalId a, b;
  std::size_t pair; // index in the pair list
};
std::vector<BondCandidate> bond_candidates(const Simulation& sim, double gap_tolerance);

// What a candidate's cement volume depends on: the radii of a and b and their
// centre distance [m].
struct CandidateGeometry {
  double ra, rb, dist;
};
CandidateGeometry candidate_geometry(const Simulation& sim, const BondCandidate& c);

// The candidates bonded, as indices into the n candidates sorted by ids, in
// increasing order: the first round(f n) of the Fisher–Yates shuffle on
// mt19937_64(seed). `fraction`: f [-].
std::vector<std::size_t> chosen_candidates(std::size_t n, double fraction, std::uint64_t seed);

// R̄ [m] of a bond between particles a and b of radii ra, rb [m]; throws
// Error when it is wider than the smaller sphere.
double bond_radius(const BondInstallationOptions& o, GlobalId a, GlobalId b, double ra, double rb);
// The bond a -> b of the options, stress-free and aligned with d, the centre
// of b minus the centre of a (minimum image) [m]; throws as bond_radius.
Bond new_bond(const BondInstallationOptions& o, GlobalId a, GlobalId b, double ra, double rb,
              const Vec3& d);

// What install_bonds refuses before it changes anything: bad options, an
// empty packing, a law without bonds, a gap tolerance above the skin.
void check_installation(const Simulation& sim, const BondInstallationOptions& o);
// The report's counts of `installed` bonds on `candidates` among `particles`.
void set_counts(BondInstallationReport& r, std::size_t candidates, std::size_t installed,
                std::size_t particles);

// Installs bonds on the simulation, whose pair law must carry bonds
// (PairInteraction::bond_carrier()). Throws Error (changing nothing) on bad options, an
// empty packing, a gap tolerance above the skin, or a bond wider than its spheres.
BondInstallationReport install_bonds(Simulation& sim, const BondInstallationOptions& o,
                                     const CementProperties& c = {});

// Cement content by mass of all bonds (intact or broken: broken cement stays
// in the specimen) of the simulation's bonded law [-].
double realised_cement_content(const Simulation& sim, const CementProperties& c = {});

// Specimen calibration: the one bond radius R̄ [m] (radius_mode absolute) for
// which bonds on all candidates within `gap_tolerance` hold cement content cc
// exactly. Throws Error when cc needs bonds wider than the smallest spheres.
double calibrate_bond_radius(const Simulation& sim, double gap_tolerance, double cc,
                             const CementProperties& c = {});
// The same from the geometry of the candidates, in the order of their ids,
// and the volume of the grains [m^3].
double calibrate_bond_radius(std::span<const CandidateGeometry> candidates, double grain_volume,
                             double cc, const CementProperties& c = {});

// k̄ = K / (π R̄_ref²): stiffness per unit area from a bond stiffness [Pa/m].
inline double stiffness_per_area(double k_bond, double reference_radius) {
  return k_bond / parallel_bond::area(reference_radius);
}

// ---- Parameters: subsection "Bonds" -------------------------------------

struct BondParameters {
  bool install = false; // install bonds at all
  // "cement content": R̄ from cc/f (calibration below); "radius multiplier": λ;
  // "radius": one R̄.
  std::string radius_from = "cement content";
  double cement_content = 0.05;            // by mass [-]
  std::string calibration = "specimen";    // "specimen" | "mean field"
  double radius_multiplier = 0.5;          // λ [-]
  double radius = 0;                       // R̄ [m]
  std::string stiffness_unit = "per area"; // "per area" (Pa/m) | "per bond" (N/m)
  double normal_stiffness = 5e8;           // [N/m] or [Pa/m]
  double shear_stiffness = 1e9;            // [N/m] or [Pa/m]
  double normal_strength = 5e6;            // [Pa]
  double shear_strength = 5e6;             // [Pa]
  double moment_factor = 1;                // β̄ [-]
  double gap_tolerance = 0;                // [m]
  double fraction = 1;                     // [-]
  long seed = 1;
  CementProperties cement;
};

void declare_bond_parameters(ParameterSet& prm);
// Reads subsection "Bonds"; throws Error naming the parameter on bad values.
BondParameters parse_bond_parameters(ParameterSet& prm);

// Turns the parameters into installation options for this specimen (bond
// radius from the cement content, stiffness per unit area from N/m).
// Rebuilds the pair list first, as install_bonds does.
BondInstallationOptions resolve_bond_options(const BondParameters& bp, Simulation& sim);

// What the options depend on in the specimen, asked for only when the
// parameters need it.
struct SpecimenForBonds {
  double d50 = 0;                             // median diameter by mass [m]
  std::function<double()> coordination;       // 2 candidates / particles [-]
  std::function<double(double cc)> calibrate; // R̄ holding cc on all candidates [m]
};
BondInstallationOptions resolve_bond_options(const BondParameters& bp, const SpecimenForBonds& s);

// A case's bonds on the simulation: the options for it, the bonds installed,
// and the time step lowered as limit_time_step_to_bonds does.
struct CaseBonds {
  BondInstallationOptions options;
  BondInstallationReport report;
};
CaseBonds install_case_bonds(Simulation& sim, const BondParameters& bp);
// Stiff bonds may need a shorter step than the contacts alone. Their limit
// 2/omega_max is a stability bound (not the Rayleigh wave criterion the
// safety factor is for): half of it is margin enough. `stable_time_step`:
// of the system with the bonds [s].
void limit_time_step_to_bonds(Simulation& sim, double stable_time_step);

} // namespace cemdem
