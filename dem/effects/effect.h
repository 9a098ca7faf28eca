#pragma once
// Optional physical effects: named, parameterised parts of the model that are
// off by default, so that the sim-to-real gap tool can switch "unmodelled
// physics" on and fit its magnitude. Each effect lives in one file of this
// folder and is listed once in registry.cc; see README.md here.
//
// An effect declares its parameters in subsection `Effects/<name>` and has
// one "magnitude" parameter (the one a fit varies) with a unit, a prior range
// and the value that switches it off. It acts through hooks the laws call:
//  - at bond installation (bond_installation.cc), on every new bond, in the
//    order of the bonds' global ids, with the case's seed (Bonds/seed): it may
//    change a bond's stiffness or strength;
//  - in the pair force loop (bonded_law.cc), on every touching pair the effect
//    claims (pair_scope()): the friction coefficient of the contact, and an
//    added moment with its own per-pair history (MomentHistory).
// The force loop sends a pair to the hooks only when some active effect
// claims it; every other pair stays in the vectorised kernel, and with no
// effect active the loop is the one without effects, bit for bit.

#include "dem/material.h"
#include "dem/parallel_bond.h"
#include "dem/vec3.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cemdem {

class ParameterSet;

// What the gap tool needs to know of an effect without building a case.
struct EffectInfo {
  std::string name;      // e.g. "cement friction"; the subsection is Effects/<name>
  std::string summary;   // one line
  std::string reference; // the source of its physics
  // The magnitude: its parameter's path as `--set` takes it
  // ("Effects/cement friction/friction increase"), unit, prior range and the
  // value that switches the effect off.
  std::string magnitude_path;
  std::string unit;
  double prior_low = 0, prior_high = 0;
  double off = 0;
  bool binary = false; // magnitude 0 or 1 only
  // It acts through the cement alone (bonds, or contacts that carry or
  // carried one): an uncemented run is the same with it on, so the gap tool
  // reuses the baseline's uncemented runs.
  bool cement_only = false;
};

// Which pairs an effect acts on in the force loop.
enum class PairScope : std::uint8_t {
  none = 0,     // no pair hook (installation or case-level effects)
  cemented = 1, // pairs that carry or carried a bond
  all = 2,      // every touching pair
};

// A touching pair in one step, as the force-loop hooks see it, in the pair's
// frame by global id: a is the particle with the smaller id, n points from a
// to b, a moment returned acts on a (b gets its negative).
struct ContactSite {
  const PairMaterial* material = nullptr;
  Vec3 n;                // unit normal a -> b
  Vec3 spin_a, spin_b;   // [rad/s]
  double twist_rate = 0; // mean spin of the two about n [rad/s]
  double r_eff = 0;      // R* [m]
  double overlap = 0;    // [m]
  double dt = 0;         // [s]
  bool bonded = false;   // an intact bond acts on the pair in this step
  bool cemented = false; // a bond was installed on the pair (intact or broken)
  // This step's contact normal force (>= 0) [N] and shear stiffness 8 G* a
  // [N/m]: set for the moment hooks, 0 for the friction hook (which comes
  // before the contact law).
  double normal_force = 0;
  double shear_stiffness = 0;

  bool debris() const { return cemented && !bonded; }
};

// Per-pair history of an effect's moment: the moment on a, the normal it was
// last aligned with (zero before the first step) and the stiffness it was
// stored with (its elastic energy is 0.5 |m|^2 / k).
struct MomentHistory {
  Vec3 m;       // [N m]
  Vec3 n;       // unit normal a -> b
  double k = 0; // [N m/rad]
};

// One new bond at installation: the pair it joins (a, b by global id).
struct BondSite {
  const PairMaterial* material = nullptr;
  double radius_a = 0, radius_b = 0; // [m]
  // The bond's place among all the installation's new bonds in the order of
  // their global ids: a draw keyed by it is the same however the bonds are
  // split (a distributed run's ranks each pass their own).
  std::uint64_t place = 0;
};

class Effect {
public:
  virtual ~Effect() = default;

  virtual EffectInfo info() const = 0;
  // Declares the parameters in the current subsection (Effects/<name>).
  virtual void declare(ParameterSet& prm) const = 0;
  // Reads them back in the same subsection; a bad value is prm.fail().
  virtual void parse(ParameterSet& prm) = 0;
  virtual double magnitude() const = 0;
  bool active() const { return magnitude() != info().off; }

  // The `section/sub/name=value` overrides that switch the effect on at
  // `magnitude` (its other parameters at their defaults). The default writes
  // the magnitude parameter.
  virtual std::vector<std::string> settings(double magnitude) const;

  // ---- Hooks; the defaults do nothing. ----

  virtual PairScope pair_scope() const { return PairScope::none; }
  // Friction coefficient of a claimed contact, from the one the materials give.
  virtual double contact_friction(const ContactSite&, double mu) const { return mu; }
  // True when the effect adds a moment (and so uses the pair's MomentHistory).
  virtual bool has_moment() const { return false; }
  // Advances `h` by one step of the site and returns true when it acts on
  // the pair; adds what the step dissipated to `dissipated` [J].
  virtual bool contact_moment(const ContactSite&, MomentHistory&, double& dissipated) const {
    (void)dissipated;
    return false;
  }
  // New bonds, in the order of their global ids (a, then b), with the sites
  // they join; `seed` is the installation's (Bonds/seed). Called before the
  // bonds enter the store, so they are still checked after the change. A
  // distributed run passes each rank's own bonds: a change that depends on
  // a bond's rank among all of them takes it from BondSite::place.
  virtual void on_bonds_installed(std::span<Bond>, std::span<const BondSite>,
                                  std::uint64_t seed) const {
    (void)seed;
  }
};

// Helpers for the effects' files.
namespace effects {
// Declares the magnitude parameter: any double (a negative one is refused
// by read_magnitude with the parameter's name), default `info.off`.
void declare_magnitude(ParameterSet& prm, const EffectInfo& info, const std::string& doc);
// Reads it; a negative or non-finite value is prm.fail().
double read_magnitude(ParameterSet& prm, const EffectInfo& info);
// The last component of info.magnitude_path.
std::string magnitude_name(const EffectInfo& info);
// A number at full precision, and "path=value" with it.
std::string format(double value);
std::string setting(const std::string& path, double value);
} // namespace effects

} // namespace cemdem
