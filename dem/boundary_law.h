#pragma once
// The boundary form of a pair law: what the contact of a grain with a rigid
// or deformable surface (a plane wall, a ring of the stacked-wall boundary, a
// facet of the FE sleeve) needs of the law. The surface is flat on the grain
// scale and infinitely massive, so R* = R and m* = m; the boundary's material
// against the grain's gives the friction and, for Hertz–Mindlin, the elastic
// constants.
//
// A pair law hands its boundary form out (PairInteraction::boundary_law());
// Simulation gives it to every boundary, whose BoundaryContacts evaluate it.
// One `Contact/law` thus sets the pairs' and the boundaries' contacts alike.
//
// The time step needs nothing of it: the pair law's bound covers its
// boundary form (a surface's contact on a grain has m* = m, two equal grains
// of it m/2; Hertz–Mindlin's Rayleigh step is that of the grains).

#include "dem/hertz_mindlin.h"
#include "dem/material.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace cemdem {

struct BoundaryLaneArgs;
class Particles;
enum class KernelIsa;

class BoundaryLaw {
public:
  virtual ~BoundaryLaw() = default;
  virtual std::string name() const = 0;

  // One step of one contact: `k` with the particle as body b and the surface
  // as body a; `m` the surface's material against the grain's; `h` the
  // contact's history, updated. The force is the one on the particle.
  virtual ContactResult force(const ContactKinematics& k, const PairMaterial& m, double dt,
                              ShearHistory& h) const = 0;
  // A batch of contacts (BoundaryContacts::apply_all): for each request,
  // force() on its kinematics, bit for bit. The default does exactly that; a
  // law may evaluate lanes of contacts at a time.
  virtual void forces(const BoundaryLaneArgs& args, KernelIsa isa) const;

  // Elastic energy of a contact with overlap `overlap` [m] and history `h`
  // on a grain of radius `radius` [m] [J].
  virtual double strain_energy(const PairMaterial& m, double radius, double overlap,
                               const ShearHistory& h) const = 0;
  // dF_n/dδ of the elastic normal force at that overlap [N/m].
  virtual double normal_stiffness(const PairMaterial& m, double radius, double overlap) const = 0;
  // The normal dashpot's coefficient on a grain of mass `mass` [kg] there [N s/m].
  virtual double normal_damping(const PairMaterial& m, double radius, double mass,
                                double overlap) const = 0;
};

// The rigid surface's contact kinematics of a grain (R* = R, m* = m; the
// contact point's velocity against the surface's), as every BoundaryLaw
// receives them.
ContactKinematics boundary_kinematics(const Particles& p, std::size_t k, const Vec3& n,
                                      double overlap, const Vec3& branch, const Vec3& v_surface);

} // namespace cemdem
