// Implicit quasi-static equilibrium: Newton's method on
//   r(x) = f_int(x) - f_pressure(x) - lambda f_ext = 0
// with the loads ramped in equal steps lambda = s/N.
//
// The tangent K = dr/dx is the full, non-symmetric one (material + geometric +
// follower pressure), assembled cell by cell (12 x 12) and bending stencil by
// stencil (27 x 27) from central differences of the same element kernels that
// give the residual. Why finite differences: the residual is exact, so Newton
// converges to the exact discrete equilibrium whatever the tangent; a central
// difference with a step of 1e-7 of the element size has a relative error of
// ~1e-9, which keeps the convergence quadratic down to ~1e-9 and then
// super-linear, at a cost (24 or 54 kernel calls per element) small against
// the direct solve. It keeps one source of truth for each constitutive law.
// The centroid coupling of the end-cap pressure (a dense ring block) is left
// out of the tangent: only closed-vessel runs see it, as a slower convergence.
//
// The linear solve uses deal.II's Trilinos wrappers with Amesos' MUMPS, the
// practical direct solver here (see the notes: CG + AMG does poorly on an
// almost unstressed membrane). Constrained dofs are held at their prescribed
// values; their rows become identity rows with zero right-hand side.
#include "internal.h"

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <iostream>
#include <stdexcept>

namespace cemdem::membrane {

namespace {

using dealii::types::global_dof_index;

double norm_free(const Membrane::Impl& m, const std::vector<Vec3>& r) {
  double s = 0;
  for (unsigned int n = 0; n < m.n_nodes(); ++n)
    for (unsigned int c = 0; c < 3; ++c)
      if (!m.is_constrained(n, c))
        s += r[n][c] * r[n][c];
  return std::sqrt(s);
}

// Every cell couples the dofs of its 4 nodes, every bending stencil those of its 9.
dealii::DynamicSparsityPattern tangent_pattern(const Membrane::Impl& m) {
  const unsigned int n_dofs = 3 * m.n_nodes();
  dealii::DynamicSparsityPattern dsp(n_dofs, n_dofs);
  std::vector<global_dof_index> dofs;
  auto couple = [&](const unsigned int* nodes, unsigned int count) {
    dofs.clear();
    for (unsigned int k = 0; k < count; ++k)
      for (unsigned int c = 0; c < 3; ++c)
        dofs.push_back(3 * nodes[k] + c);
    for (auto i : dofs)
      dsp.add_entries(i, dofs.begin(), dofs.end());
  };
  for (const auto& cell : m.cells)
    couple(cell.data(), 4);
  if (m.prm.bending)
    for (const auto& s : m.stencils)
      couple(s.nodes, 9);
  return dsp;
}

std::vector<global_dof_index> constrained_dofs(const Membrane::Impl& m) {
  std::vector<global_dof_index> constrained;
  for (unsigned int n = 0; n < m.n_nodes(); ++n)
    for (unsigned int c = 0; c < 3; ++c)
      if (m.is_constrained(n, c))
        constrained.push_back(3 * n + c);
  return constrained;
}

// |r| relative to the applied load f_int - r on the free dofs: a measure that
// does not depend on the size of the loads.
double relative_residual(const Membrane::Impl& m, const std::vector<Vec3>& r) {
  const unsigned int nn = m.n_nodes();
  std::vector<Vec3> f_internal(nn, Vec3{0, 0, 0});
  m.assemble_cell_forces(m.x, 0.0, false, f_internal);
  if (m.prm.bending)
    m.assemble_bending_forces(m.x, f_internal);
  std::vector<Vec3> load(nn);
  for (unsigned int n = 0; n < nn; ++n)
    for (int d = 0; d < 3; ++d)
      load[n][d] = f_internal[n][d] - r[n][d];
  const double load_norm = std::max(norm_free(m, load), 1e-300);
  return norm_free(m, r) / load_norm;
}

void print_iteration(const Membrane::Impl& m, const std::vector<Vec3>& r, unsigned int step,
                     unsigned int it, double rel) {
  unsigned int worst = 0;
  double worst_value = 0;
  for (unsigned int n = 0; n < m.n_nodes(); ++n)
    for (unsigned int c = 0; c < 3; ++c)
      if (!m.is_constrained(n, c) && std::abs(r[n][c]) > worst_value) {
        worst_value = std::abs(r[n][c]);
        worst = 3 * n + c;
      }
  std::cout << "  load step " << step << " iteration " << it << " residual " << rel
            << " (largest at node " << worst / 3 << " component " << worst % 3 << ")" << std::endl;
}

void add_cell_tangents(const Membrane::Impl& m, double p,
                       dealii::TrilinosWrappers::SparseMatrix& K) {
  dealii::FullMatrix<double> kc(12, 12);
  std::vector<global_dof_index> dofs(12);
  double xc[12], fp[12], fm[12];
  for (unsigned int c = 0; c < m.cells.size(); ++c) {
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d) {
        xc[3 * a + d] = m.x[m.cells[c][a]][d];
        dofs[3 * a + d] = 3 * m.cells[c][a] + d;
      }
    const double h = 1e-5 * std::sqrt(m.qp[4 * c].weight * 4.0);
    for (int k = 0; k < 12; ++k) {
      const double x0 = xc[k];
      xc[k] = x0 + h;
      cell_kernel(m, c, xc, p, true, fp);
      xc[k] = x0 - h;
      cell_kernel(m, c, xc, p, true, fm);
      xc[k] = x0;
      for (int i = 0; i < 12; ++i)
        kc(i, k) = (fp[i] - fm[i]) / (2 * h);
    }
    K.add(dofs, kc);
  }
}

void add_stencil_tangents(const Membrane::Impl& m, dealii::TrilinosWrappers::SparseMatrix& K) {
  dealii::FullMatrix<double> ks(27, 27);
  std::vector<global_dof_index> dofs(27);
  double xs[27], fp[27], fm[27];
  for (const auto& s : m.stencils) {
    for (int a = 0; a < 9; ++a)
      for (int d = 0; d < 3; ++d) {
        xs[3 * a + d] = m.x[s.nodes[a]][d];
        dofs[3 * a + d] = 3 * s.nodes[a] + d;
      }
    const double h = 1e-5 * std::min(s.s1, s.s2);
    for (int k = 0; k < 27; ++k) {
      const double x0 = xs[k];
      xs[k] = x0 + h;
      stencil_kernel(m, s, xs, fp);
      xs[k] = x0 - h;
      stencil_kernel(m, s, xs, fm);
      xs[k] = x0;
      for (int i = 0; i < 27; ++i)
        ks(i, k) = (fp[i] - fm[i]) / (2 * h);
    }
    K.add(dofs, ks);
  }
}

// The finite-difference tangent at the current positions, element by element,
// with identity rows for the constrained dofs.
void assemble_tangent(const Membrane::Impl& m, double p,
                      const std::vector<global_dof_index>& constrained,
                      dealii::TrilinosWrappers::SparseMatrix& K) {
  K = 0;
  add_cell_tangents(m, p, K);
  if (m.prm.bending)
    add_stencil_tangents(m, K);
  K.compress(dealii::VectorOperation::add);
  K.clear_rows(constrained, 1.0);
}

// The Newton correction du of K du = -r (zero on the constrained dofs).
dealii::Vector<double> newton_correction(const Membrane::Impl& m,
                                         const dealii::TrilinosWrappers::SparseMatrix& K,
                                         const std::vector<Vec3>& r) {
  using namespace dealii;
  const unsigned int n_dofs = 3 * m.n_nodes();
  Vector<double> rhs(n_dofs), du(n_dofs);
  for (unsigned int n = 0; n < m.n_nodes(); ++n)
    for (unsigned int c = 0; c < 3; ++c)
      rhs[3 * n + c] = m.is_constrained(n, c) ? 0.0 : -r[n][c];
  SolverControl control(1, 0);
  TrilinosWrappers::SolverDirect solver(
      control, TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Mumps"));
  solver.solve(K, du, rhs);
  return du;
}

// Moves m.x along du. Backtracking on the residual norm guards the first
// iterations of a load step against overshooting an almost unstressed state.
void backtrack(Membrane::Impl& m, const dealii::Vector<double>& du, double p,
               const std::vector<Vec3>& r) {
  const unsigned int nn = m.n_nodes();
  const std::vector<Vec3> x_old = m.x;
  double alpha = 1.0;
  const double r_old = norm_free(m, r);
  for (int ls = 0; ls < 6; ++ls) {
    for (unsigned int n = 0; n < nn; ++n)
      for (unsigned int c = 0; c < 3; ++c)
        m.x[n][c] = x_old[n][c] + alpha * du[3 * n + c];
    std::vector<Vec3> r_try;
    m.residual(m.x, p, 1.0, r_try);
    const double r_new = norm_free(m, r_try);
    if (std::isfinite(r_new) && r_new < r_old * (1.0 - 1e-4 * alpha))
      break;
    alpha = ls == 4 ? 1.0 : 0.5 * alpha; // no decrease at all: take the full step
    if (ls == 5)
      for (unsigned int n = 0; n < nn; ++n)
        for (unsigned int c = 0; c < 3; ++c)
          m.x[n][c] = x_old[n][c] + du[3 * n + c];
  }
}

// Newton iterations at the lateral pressure p and the loads in m.f_ext; true
// when the residual fell below the tolerance or the correction below the
// spacing of representable positions.
bool solve_load_step(Membrane::Impl& m, double p, unsigned int step, const StaticOptions& options,
                     const std::vector<global_dof_index>& constrained,
                     dealii::TrilinosWrappers::SparseMatrix& K, StaticResult& result) {
  const double length_scale = std::max(m.prm.radius, m.prm.height);
  std::vector<Vec3> r;
  result.residual_history.clear();
  for (unsigned int it = 0; it < options.max_iterations; ++it) {
    m.residual(m.x, p, 1.0, r);
    const double rel = relative_residual(m, r);
    result.residual_history.push_back(rel);
    result.final_residual = rel;
    if (options.verbose)
      print_iteration(m, r, step, it, rel);
    if (rel < options.tolerance)
      return true;
    ++result.total_iterations;

    assemble_tangent(m, p, constrained, K);
    const dealii::Vector<double> du = newton_correction(m, K, r);
    // The residual has a floor: stiffness times the spacing of representable
    // positions (e.g. 4e7 N/m x 6e-14 m for a cylinder of radius 300). Once
    // the correction is below that spacing the equilibrium is as exact as the
    // positions can express it.
    if (du.linfty_norm() < 1e-13 * length_scale) {
      for (unsigned int n = 0; n < m.n_nodes(); ++n)
        for (unsigned int c = 0; c < 3; ++c)
          m.x[n][c] += du[3 * n + c];
      return true;
    }
    backtrack(m, du, p, r);
  }
  return false;
}

} // namespace

StaticResult Membrane::solve_static(const StaticOptions& options) {
  using namespace dealii;
  if (!Utilities::MPI::job_supports_mpi())
    throw std::runtime_error("Membrane::solve_static needs MPI: construct "
                             "dealii::Utilities::MPI::MPI_InitFinalize in main()");
  Impl& m = *impl;
  const unsigned int nn = m.n_nodes();
  TrilinosWrappers::SparseMatrix K;
  K.reinit(complete_index_set(3 * nn), tangent_pattern(m), MPI_COMM_SELF);
  const std::vector<global_dof_index> constrained = constrained_dofs(m);

  const double p_target = m.pressure(m.t);
  StaticResult result;
  m.apply_prescribed(m.t, m.x);
  const double p_start = m.p_equilibrium;
  const std::vector<Vec3> f_target = m.f_ext;
  if (m.f_equilibrium.size() != nn)
    m.f_equilibrium.assign(nn, Vec3{0, 0, 0});
  for (unsigned int step = 1; step <= options.load_steps; ++step) {
    // Ramp from the loads of the previous equilibrium to the current ones.
    const double factor = static_cast<double>(step) / options.load_steps;
    const double p = p_start + factor * (p_target - p_start);
    for (unsigned int n = 0; n < nn; ++n)
      for (int d = 0; d < 3; ++d)
        m.f_ext[n][d] = m.f_equilibrium[n][d] + factor * (f_target[n][d] - m.f_equilibrium[n][d]);
    if (!solve_load_step(m, p, step, options, constrained, K, result)) {
      m.f_ext = f_target;
      throw std::runtime_error("membrane Newton solver did not converge in load step " +
                               std::to_string(step) + " (relative residual " +
                               std::to_string(result.final_residual) + ")");
    }
  }
  m.f_ext = f_target;
  m.f_equilibrium = f_target;
  m.p_equilibrium = p_target;
  m.v.assign(nn, Vec3{0, 0, 0});
  m.v_prev = m.v;
  m.started = false;
  return result;
}

} // namespace cemdem::membrane
