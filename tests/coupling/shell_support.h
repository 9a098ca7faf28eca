#pragma once
// What the FE-shell tests share: a laboratory-like latex sleeve (E = 1.4 MPa,
// t / R = 0.01, as cases/triaxial_fe/ scale it) and grains of Table 1's quartz
// stiffness (G = 2.9 GPa, nu = 0.31).

#include "dem/material.h"
#include "fem_membrane/membrane.h"

namespace cemdem::test {

inline membrane::MembraneParameters sleeve(double radius, double height, unsigned around,
                                           unsigned along) {
  membrane::MembraneParameters m;
  m.radius = radius;
  m.height = height;
  m.cells_around = around;
  m.cells_along = along;
  m.youngs_modulus = 1.4e6;
  m.thickness = 0.01 * radius;
  m.density = 1000;
  return m;
}

inline Material grain_material() {
  Material g;
  g.shear_modulus = 2.9e9;
  g.poisson_ratio = 0.31;
  g.friction = 0.3;
  return g;
}

} // namespace cemdem::test
