// The pinched cylinder with rigid end diaphragms (MacNeal & Harder 1985, Finite
// Elements in Analysis and Design 1, 3-20; Belytschko et al. 1985 "shell
// obstacle course"): R = 300, L = 600, t = 3, E = 3e6, nu = 0.3, two opposite
// radial loads P = 1 at mid-length; the diaphragms hold the radial and
// tangential displacement of the end rings, the axial one is free. Reference
// displacement under the load: 1.8248e-5. We model the whole cylinder (no
// symmetry planes); one axial support at mid-length removes the axial rigid
// motion.
#pragma once

#include "support.h"

namespace cemdem::membrane::testing {

// Returns the displacement under the load divided by the reference value.
inline double pinched_cylinder_ratio(unsigned int around, unsigned int along,
                                     bool verbose = false) {
  ensure_mpi();
  MembraneParameters p;
  p.radius = 300;
  p.height = 600;
  p.cells_around = around;
  p.cells_along = along;
  p.model = MaterialModel::st_venant_kirchhoff;
  p.youngs_modulus = 3e6;
  p.poisson_ratio = 0.3;
  p.thickness = 3;
  p.density = 1;
  p.bending = true;
  Membrane m(p);
  const auto zero = [](double) { return Vec3{0, 0, 0}; };
  m.prescribe_end_ring(EndRing::bottom, zero, {true, true, false});
  m.prescribe_end_ring(EndRing::top, zero, {true, true, false});
  const unsigned int jm = along / 2, q = around / 4;
  m.fix_node_component(m.node(q, jm), 2);
  m.add_nodal_force(m.node(0, jm), {-1.0, 0, 0});
  m.add_nodal_force(m.node(2 * q, jm), {1.0, 0, 0});
  StaticOptions opt;
  opt.verbose = verbose;
  m.solve_static(opt);
  const double w = m.reference_positions()[m.node(0, jm)][0] - m.positions()[m.node(0, jm)][0];
  return w / 1.8248e-5;
}

} // namespace cemdem::membrane::testing
