#pragma once
// What the step loop needs of anything that bounds the particles: rigid walls
// now; cylindrical rings and FE-shell facets behind the same interface later.
//
// A boundary adds its contact forces to the particles (and keeps the equal and
// opposite force on itself), moves when asked, and accounts for the work it
// does on the particles.

#include "dem/error.h"
#include "dem/material.h"
#include "dem/particles.h"
#include "dem/state_archive.h"

#include <string>

namespace cemdem {

struct EnergyTally {
  double damping = 0;  // dissipated by dashpots [J]
  double friction = 0; // dissipated by Coulomb slip [J]

  EnergyTally& operator+=(const EnergyTally& o) {
    damping += o.damping;
    friction += o.friction;
    return *this;
  }
};

class Boundary {
public:
  virtual ~Boundary() = default;

  virtual std::string name() const = 0;

  // Adds the contact forces and torques on the particles for this step and
  // records the reaction on the boundary itself.
  virtual void add_forces(Particles& p, const MaterialTable& materials, double dt,
                          EnergyTally& dissipated) = 0;

  // Moves the boundary over one step (prescribed motion, or a servo law).
  virtual void advance(double time, double dt) = 0;

  // Force the particles exert on the boundary in the last add_forces [N].
  virtual Vec3 force() const = 0;
  // Work done on the particles by the boundary since the start [J].
  virtual double work() const = 0;
  // Elastic energy stored in its contacts now [J].
  virtual double strain_energy(const Particles& p, const MaterialTable& materials) const = 0;
  // Number of particles touching it.
  virtual std::size_t contacts() const = 0;
  // Adds its contacts' share of the Love–Weber stress sum, -f (x) (x_c - x_p)
  // over its contacts (f on the particle, x_c the contact point): compression
  // positive, to be divided by the volume [N m].
  virtual void add_contact_stress(Tensor3& sum) const = 0;

  // Its whole state (position, motion, servo, contact histories, work), for a
  // checkpoint or an exact resumption; load() restores it into a boundary
  // constructed the same way, so that the next step is bit-identical. A
  // boundary that cannot do this keeps these defaults, which refuse.
  virtual void save(StateArchive&) const {
    throw Error("boundary '" + name() + "' is not checkpointable (it cannot save its state)");
  }
  virtual void load(const StateArchive&) {
    throw Error("boundary '" + name() + "' is not checkpointable (it cannot restore its state)");
  }
};

} // namespace cemdem
