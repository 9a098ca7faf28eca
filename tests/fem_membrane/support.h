// Helpers of the membrane tests.
#pragma once

#include "fem_membrane/membrane.h"

#include <array>
#include <cmath>

namespace cemdem::membrane::testing {

// MPI (needed by the Trilinos solver) is initialised once per test process,
// on first use, and finalised at exit.
void ensure_mpi();

// A thin pure-membrane tube: R = 1 m, t = 0.01 m, E = 1e7 Pa.
inline MembraneParameters tube(unsigned int around, unsigned int along, MaterialModel model) {
  MembraneParameters p;
  p.radius = 1.0;
  p.height = 1.0;
  p.cells_around = around;
  p.cells_along = along;
  p.model = model;
  p.youngs_modulus = 1e7;
  p.poisson_ratio = 0.3;
  p.thickness = 0.01;
  p.density = 1000;
  p.bending = false;
  return p;
}

// Mean radial stretch of the ring of nodes j.
inline double ring_stretch(const Membrane& m, unsigned int j) {
  double r = 0;
  for (unsigned int i = 0; i < m.cells_around(); ++i) {
    const Vec3& x = m.positions()[m.node(i, j)];
    r += std::hypot(x[0], x[1]);
  }
  return r / m.cells_around() / m.parameters().radius;
}

// Plane-stress compressible neo-Hookean stress for C = diag(l1^2, l2^2), by
// bisection on S33 = 0 (independent of the Newton iteration in the code).
inline std::array<double, 2> nh_biaxial(double l1, double l2, double E, double nu) {
  const double mu = E / (2 * (1 + nu)), lam = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double ln_det = 2 * std::log(l1) + 2 * std::log(l2);
  double lo = 1e-6, hi = 10;
  for (int it = 0; it < 200; ++it) {
    const double c = 0.5 * (lo + hi);
    const double f = mu * (c - 1) + 0.5 * lam * (ln_det + std::log(c));
    (f > 0 ? hi : lo) = c;
  }
  const double c = 0.5 * (lo + hi);
  const double lnJ = 0.5 * (ln_det + std::log(c));
  return {mu * (1 - 1 / (l1 * l1)) + lam * lnJ / (l1 * l1),
          mu * (1 - 1 / (l2 * l2)) + lam * lnJ / (l2 * l2)};
}

inline std::array<double, 2> svk_biaxial(double l1, double l2, double E, double nu) {
  const double e1 = 0.5 * (l1 * l1 - 1), e2 = 0.5 * (l2 * l2 - 1), Ep = E / (1 - nu * nu);
  return {Ep * (e1 + nu * e2), Ep * (e2 + nu * e1)};
}

// Exact hoop stretch of a long open-ended cylinder (N_z = 0) under pressure p:
// S22(l1, l2) = 0 and t S11 / l2 = p R (from N_theta = t l1^2 S11/(l1 l2) = p l1 R),
// by nested bisection on the closed-form stresses above.
inline double open_end_stretch(MaterialModel model, double p, double R, double t, double E,
                               double nu) {
  auto stress = [&](double l1, double l2) {
    return model == MaterialModel::neo_hookean ? nh_biaxial(l1, l2, E, nu)
                                               : svk_biaxial(l1, l2, E, nu);
  };
  auto axial = [&](double l1) {
    double lo = 0.5, hi = 1.5;
    for (int it = 0; it < 200; ++it) {
      const double m = 0.5 * (lo + hi);
      (stress(l1, m)[1] > 0 ? hi : lo) = m;
    }
    return 0.5 * (lo + hi);
  };
  double lo = 1.0, hi = 3.0;
  for (int it = 0; it < 200; ++it) {
    const double l1 = 0.5 * (lo + hi), l2 = axial(l1);
    (t * stress(l1, l2)[0] / l2 - p * R > 0 ? hi : lo) = l1;
  }
  return 0.5 * (lo + hi);
}

} // namespace cemdem::membrane::testing
