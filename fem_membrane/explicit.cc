// Explicit central-difference integration with lumped mass.
//
//   M a_n = f_ext - f_int(x_n) + f_p(x_n) - alpha M v
//   v_{n+1/2} = [(1 - alpha dt/2) v_{n-1/2} + dt a_n] / (1 + alpha dt/2)
//   x_{n+1}   = x_n + dt v_{n+1/2}
// with the first step started as v_{1/2} = v_0 + dt/2 a_0. Prescribed
// components follow X + d(t) and get the velocity of d.
//
// Critical time step. The undamped scheme is stable for dt <= 2/omega_max.
// omega_max^2 is bounded by the sum of the bounds of the two stiffness parts:
// the membrane (lumped bilinear cells)
//   omega_m^2 <= 4 c^2 (1/h1^2 + 1/h2^2),
//   c^2 = [E/(1-nu^2) max(1, C_max) + max(0, S_max)] prestretch^2 / rho,
// with C_max, S_max the largest principal natural C and S of the current state
// (from the last force evaluation; at the reference C_max = prestretch^2, and
// the tension S_max adds the string stiffness of an inflated sleeve), and the
// bending stencil, whose largest eigenvalue is the checkerboard mode
// (k11 = -4/s1^2, k22 = -4/s2^2) plus a bound on the twist term,
//   omega_b^2 <= D/(rho t) [16 (1/s1^2 + 1/s2^2)^2 + 2 (1 + |nu|)/(s1 s2)^2].
// h1, h2 are the smallest reference edge lengths. The estimate follows the
// state, so a fixed dt accepted at the start can be refused later when the
// sleeve inflates; a run that goes unstable anyway stops with an exception.
#include "internal.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cemdem::membrane {

bool Membrane::Impl::is_constrained(unsigned int n, unsigned int c) const {
  if (bc.fixed[3 * n + c])
    return true;
  const unsigned int j = n / n_around;
  if (j == 0 && bc.mask[0][c] && bc.displacement[0])
    return true;
  if (j == n_along && bc.mask[1][c] && bc.displacement[1])
    return true;
  return false;
}

void Membrane::Impl::apply_prescribed(double time, std::vector<Vec3>& pos) const {
  for (unsigned int r = 0; r < 2; ++r) {
    if (!bc.displacement[r])
      continue;
    const Vec3 d = bc.displacement[r](time);
    const unsigned int j = r == 0 ? 0 : n_along;
    for (unsigned int i = 0; i < n_around; ++i) {
      const unsigned int n = node(i, j);
      for (unsigned int c = 0; c < 3; ++c)
        if (bc.mask[r][c])
          pos[n][c] = X[n][c] + d[c];
    }
  }
  for (unsigned int n = 0; n < n_nodes(); ++n)
    for (unsigned int c = 0; c < 3; ++c)
      if (bc.fixed[3 * n + c])
        pos[n][c] = X[n][c];
}

double Membrane::stable_time_step() const {
  const Impl& m = *impl;
  const double nu = m.prm.poisson_ratio, rho = m.prm.density, t0 = m.prm.thickness;
  const double pre = m.prm.prestretch;
  if (!m.state_valid) {
    std::vector<Vec3> scratch(m.X.size(), Vec3{0, 0, 0});
    m.assemble_cell_forces(m.x, 0.0, false, scratch);
  }
  // Membrane: material part E/(1-nu^2) times the largest natural stretch^2
  // (SVK-like stiffening, an upper bound for the neo-Hookean law), plus the
  // geometric (string) part of the largest tension.
  const double modulus = m.E_plane * std::max(1.0, m.state_cmax) + std::max(0.0, m.state_smax);
  const double c2 = modulus / rho * m.pre2;
  const double h1 = m.h_min1, h2 = m.h_min2;
  double omega2 = 4.0 * c2 * (1.0 / (h1 * h1) + 1.0 / (h2 * h2));
  if (m.prm.bending) {
    const double s1 = std::min(h1, 2 * M_PI * m.prm.radius / m.n_around);
    const double s2 = std::min(h2, m.prm.height / m.n_along);
    const double q = 1.0 / (s1 * s1) + 1.0 / (s2 * s2);
    omega2 += m.D / (rho * t0) * pre * pre *
              (16.0 * q * q + 2.0 * (1.0 + std::abs(nu)) / (s1 * s1 * s2 * s2));
  }
  return m.prm.time_step_safety * 2.0 / std::sqrt(omega2);
}

void Membrane::step(double dt) {
  Impl& m = *impl;
  const double dt_stable = stable_time_step();
  if (!(dt > 0) || dt > dt_stable * (1 + 1e-12)) {
    std::ostringstream s;
    s << "membrane time step " << dt << " s exceeds the stable time step " << dt_stable
      << " s (mesh and material); reduce it";
    throw std::invalid_argument(s.str());
  }
  const double p = m.pressure(m.t);
  std::vector<Vec3>& r = m.step_residual; // kept: no allocation per step
  double em = 0, eb = 0;
  m.residual(m.x, p, 1.0, r, &em, &eb);

  const double alpha = m.prm.damping;
  const double c_old = 1.0 - 0.5 * alpha * dt, c_new = 1.0 / (1.0 + 0.5 * alpha * dt);
  const unsigned int nn = m.n_nodes();
  m.item_energy.resize(nn);
#pragma omp parallel for schedule(static) if (nn > 2048)
  for (unsigned int n = 0; n < nn; ++n) {
    double kinetic = 0;
    const double inv_m = 1.0 / m.mass[n];
    for (unsigned int c = 0; c < 3; ++c) {
      const double a = -r[n][c] * inv_m;
      const double v_old = m.v[n][c];
      double v_new;
      if (!m.started)
        v_new = (v_old + 0.5 * dt * a - 0.5 * alpha * dt * v_old);
      else
        v_new = (c_old * v_old + dt * a) * c_new;
      // Kinetic energy at t_n in the form the leapfrog conserves exactly for a
      // linear system: 1/2 v_{n-1/2} M v_{n+1/2} (the square of the averaged
      // velocity oscillates by O((omega dt)^2) instead).
      // At the start, v_{-1/2} = v_0 - dt/2 a_0 mirrors v_{1/2} = v_0 + dt/2 a_0.
      const double v_before = m.started ? v_old : v_old - 0.5 * dt * a;
      kinetic += 0.5 * m.mass[n] * v_before * v_new;
      m.v_prev[n][c] = v_old;
      m.v[n][c] = v_new;
      m.x[n][c] += dt * v_new;
    }
    m.item_energy[n] = kinetic;
  }
  const double kinetic = ordered_sum(m.item_energy);
  m.last_energies = Energies{kinetic, em, eb};
  // Prescribed components: position from d(t + dt), velocity from its change.
  const double t_new = m.t + dt;
  for (unsigned int rg = 0; rg < 2; ++rg) {
    if (!m.bc.displacement[rg])
      continue;
    const Vec3 d0 = m.bc.displacement[rg](m.t), d1 = m.bc.displacement[rg](t_new);
    const unsigned int j = rg == 0 ? 0 : m.n_along;
    for (unsigned int i = 0; i < m.n_around; ++i) {
      const unsigned int n = m.node(i, j);
      for (unsigned int c = 0; c < 3; ++c)
        if (m.bc.mask[rg][c]) {
          m.x[n][c] = m.X[n][c] + d1[c];
          m.v[n][c] = (d1[c] - d0[c]) / dt;
        }
    }
  }
  for (unsigned int n = 0; n < nn; ++n)
    for (unsigned int c = 0; c < 3; ++c)
      if (m.bc.fixed[3 * n + c]) {
        m.x[n][c] = m.X[n][c];
        m.v[n][c] = 0;
      }
  m.t = t_new;
  m.started = true;
  m.f_ext.assign(nn, Vec3{0, 0, 0});
  if (!std::isfinite(kinetic) || !std::isfinite(em + eb))
    throw std::runtime_error("membrane explicit step went unstable (non-finite energy) at t = " +
                             std::to_string(m.t) + " s");
}

Energies Membrane::last_step_energies() const {
  return impl->last_energies;
}

} // namespace cemdem::membrane
