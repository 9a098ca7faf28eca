// Inflation of a thin cylinder against closed-form membrane solutions.
//
// Small strain (SVK and neo-Hookean, open ends: sigma_z = 0): hoop resultant
// N = p R and radial displacement u = p R^2/(E t) (Timoshenko, Theory of plates
// and shells, ch. 15), checked against the exact finite-strain SVK solution
// t E (lambda^2 - 1)/2 = p R lambda_z, lambda_z^2 = 1 - nu (lambda^2 - 1), for
// the convergence order (for the neo-Hookean law, the same equilibrium with its
// plane-stress stresses, solved by bisection in support.h). The discrete error is the facet error 1
// - cos(pi/n), so the order must be 2.
//
// Large strain (incompressible neo-Hookean, axial stretch 1):
// p R0/(mu t0) = 1 - lambda^-4, reached here with nu = 0.4999.
#include "support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

using namespace cemdem::membrane;
using namespace cemdem::membrane::testing;

namespace {
void open_ends(Membrane& m) {
  m.prescribe_end_ring(EndRing::bottom, [](double) { return Vec3{0, 0, 0}; }, {false, false, true});
  m.fix_in_plane_rigid_modes();
}

// Mean hoop Cauchy resultant over the cells of the middle row.
double mid_hoop_resultant(const Membrane& m) {
  const auto states = m.point_states();
  const unsigned int j = m.cells_along() / 2, n = m.cells_around();
  double N = 0;
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int q = 0; q < 4; ++q)
      N += states[4 * (j * n + i) + q].N[0] / (4.0 * n);
  return N;
}
} // namespace

TEST_CASE("small-strain inflation: hoop stress pR/t and displacement pR^2/(Et) with order 2",
          "[membrane][inflation]") {
  ensure_mpi();
  const double p = 10.0; // hoop strain 1e-4
  for (const MaterialModel model :
       {MaterialModel::st_venant_kirchhoff, MaterialModel::neo_hookean}) {
    std::vector<double> errors;
    for (const unsigned int n : {16u, 32u, 64u, 128u}) {
      const MembraneParameters prm = tube(n, 2, model);
      Membrane m(prm);
      open_ends(m);
      m.set_pressure(p);
      StaticOptions opt;
      m.solve_static(opt);
      const double E = prm.youngs_modulus, t = prm.thickness, R = prm.radius;
      const double lambda = ring_stretch(m, 1);
      const double u = (lambda - 1) * R;
      const double u_exact = (open_end_stretch(model, p, R, t, E, prm.poisson_ratio) - 1) * R;
      const double u_linear = p * R * R / (E * t);
      const double N = mid_hoop_resultant(m);
      const double err = std::abs(u - u_exact) / u_exact;
      errors.push_back(err);
      std::cout << "inflation " << (model == MaterialModel::neo_hookean ? "NH " : "SVK") << " n "
                << n << ": u/u_lin " << u / u_linear << ", error vs exact " << err
                << ", hoop stress / (pR/t) " << N / (p * R) << std::endl;
      if (n == 128) {
        CHECK(std::abs(u / u_linear - 1) < 5e-3);
        CHECK(std::abs(N / (p * R) - 1) < 5e-3);
        CHECK(err < 5e-3);
      }
    }
    for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
      const double order = std::log2(errors[k] / errors[k + 1]);
      CHECK(order > 1.9);
      CHECK(order < 2.1);
    }
  }
}

TEST_CASE("large-strain neo-Hookean inflation at axial stretch 1: pR/(mu t) = 1 - lambda^-4",
          "[membrane][inflation]") {
  ensure_mpi();
  MembraneParameters prm = tube(128, 2, MaterialModel::neo_hookean);
  prm.youngs_modulus = 3e6;
  prm.poisson_ratio = 0.4999;
  Membrane m(prm);
  const auto zero = [](double) { return Vec3{0, 0, 0}; };
  m.prescribe_end_ring(EndRing::bottom, zero, {false, false, true});
  m.prescribe_end_ring(EndRing::top, zero, {false, false, true});
  m.fix_in_plane_rigid_modes();
  const double mu = prm.youngs_modulus / (2 * (1 + prm.poisson_ratio));
  const double scale = mu * prm.thickness / prm.radius;
  for (const double target : {1.1, 1.2, 1.3, 1.4, 1.5}) {
    const double p = scale * (1 - std::pow(target, -4));
    m.set_pressure(p);
    StaticOptions opt;
    opt.load_steps = 3;
    m.solve_static(opt);
    const double lambda = ring_stretch(m, 1);
    const double lhs = p / scale, rhs = 1 - std::pow(lambda, -4);
    std::cout << "neo-Hookean inflation: lambda " << lambda << " (target " << target
              << "), pR/(mu t) " << lhs << " vs 1 - lambda^-4 " << rhs << ", rel. diff "
              << rhs / lhs - 1 << std::endl;
    CHECK(std::abs(rhs / lhs - 1) < 0.01);
  }
}

TEST_CASE("explicit dynamic relaxation and implicit Newton agree on a quasi-static inflation",
          "[membrane][inflation][explicit]") {
  ensure_mpi();
  MembraneParameters prm = tube(32, 4, MaterialModel::neo_hookean);
  const double p = 1e3; // hoop strain ~1 %
  double u_implicit = 0;
  {
    Membrane m(prm);
    open_ends(m);
    m.set_pressure(p);
    m.solve_static();
    u_implicit = ring_stretch(m, 2) - 1;
  }
  // Breathing mode omega = c/R; damp it critically.
  const double c = std::sqrt(prm.youngs_modulus / (prm.density * (1 - 0.09)));
  prm.damping = 2 * c / prm.radius;
  Membrane m(prm);
  open_ends(m);
  const double ramp = 10 * prm.radius / c;
  m.set_pressure([=](double t) { return p * std::min(1.0, t / ramp); });
  long steps = 0;
  while (m.time() < 6 * ramp) {
    m.step(m.stable_time_step()); // the stable step shrinks as the tube inflates
    ++steps;
  }
  const double u_explicit = ring_stretch(m, 2) - 1;
  std::cout << "explicit vs implicit inflation: u_exp/u_imp - 1 = " << u_explicit / u_implicit - 1
            << " after " << steps << " steps" << std::endl;
  CHECK(std::abs(u_explicit / u_implicit - 1) < 5e-3);
}
