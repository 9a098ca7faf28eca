// Membrane internal force and follower pressure of the bilinear cells: the
// tight loop of every explicit step.
//
// Total-Lagrangian: at each of the 2x2 Gauss points of a cell the reference
// data (shape gradients g_a in a local orthonormal basis of the reference
// surface, and the weight) were computed once in mesh.cc. Per step we only form
//   F = sum_a x_a (x) g_a            (3x2, current tangent vectors)
//   C = F^T F                        (surface right Cauchy-Green tensor)
//   S = S(prestretch^2 C)            (material.h)
//   f_a = w t0 F S g_a               (consistent nodal internal force)
// which is the gradient of the stored energy sum_q w t0/prestretch^2 W. The
// prestretch says that the mesh is the natural sheet stretched isotropically.
//
// The follower pressure on a cell is f_a = p int N_a (x_xi cross x_eta) dxi deta
// on the unit square, the current oriented area element times the shape
// function; 2x2 Gauss integrates it exactly for bilinear x (degree 3 per
// direction), which is why the closed-surface load balances to round-off.
//
// Threads: cells write their 12 forces and their energy into a private slot,
// then every node gathers its (at most four) cells in a fixed order and the
// energies are summed in cell order, so results are bitwise independent of
// the number of threads.
#include "gauss_points.h"
#include "internal.h"
#include "material.h"

#include <algorithm>
#include <cmath>

namespace cemdem::membrane {

using namespace lanes;

double cell_kernel(const Membrane::Impl& m, unsigned int cell, const double* xc, double p,
                   bool with_pressure, double* f, double* stats) {
  double energy = 0.0;
  const double t0 = m.prm.thickness;
  const bool nh = (m.prm.model == MaterialModel::neo_hookean);
  const CellReference& R = m.cell_ref[cell];
  // Displacements, not positions, enter the strain: E = sym(F0^T H) + H^T H / 2
  // with F0 = [E1 E2] the reference tangent map and H = sum_a u_a (x) g_a. This
  // keeps the strain accurate to round-off at the tiny strains of a stiff sleeve
  // (C - I formed from positions loses |x|/|u| digits).
  double uc[12];
  for (int a = 0; a < 4; ++a)
    for (int d = 0; d < 3; ++d)
      uc[3 * a + d] = xc[3 * a + d] - m.X[m.cells[cell][a]][d];
  // The four points side by side, point q in lane q: each lane does the
  // operations of one point in their order, so the bits are those of the
  // points one at a time; the sums over the points run in point order.
  // Strains at the four points, then the law at all four together (its
  // Newton iterations interleave, material.h), then the forces.
  v4 H[3][2] = {};
  for (int a = 0; a < 4; ++a)
    for (int d = 0; d < 3; ++d) {
      const v4 u = splat4(uc[3 * a + d]);
      H[d][0] += u * load4(R.g[a][0]);
      H[d][1] += u * load4(R.g[a][1]);
    }
  v4 F[3][2], Eg[3] = {}, FH[2][2] = {};
  for (int d = 0; d < 3; ++d) {
    const v4 e1 = load4(R.E1[d]), e2 = load4(R.E2[d]);
    F[d][0] = e1 + H[d][0];
    F[d][1] = e2 + H[d][1];
    FH[0][0] += e1 * H[d][0];
    FH[0][1] += e1 * H[d][1];
    FH[1][0] += e2 * H[d][0];
    FH[1][1] += e2 * H[d][1];
    Eg[0] += splat4(0.5) * H[d][0] * H[d][0];
    Eg[1] += splat4(0.5) * H[d][1] * H[d][1];
    Eg[2] += splat4(0.5) * H[d][0] * H[d][1];
  }
  Eg[0] += FH[0][0];
  Eg[1] += FH[1][1];
  Eg[2] += splat4(0.5) * (FH[0][1] + FH[1][0]);
  // Natural-state strain with the prestretch: C_n = pre^2 C.
  const v4 pre2 = splat4(m.pre2), shift = splat4(0.5 * (m.pre2 - 1));
  const v4 En0 = pre2 * Eg[0] + shift, En1 = pre2 * Eg[1] + shift, En2 = pre2 * Eg[2];
  double En[4][3];
  for (int q = 0; q < 4; ++q) {
    En[q][0] = En0[q];
    En[q][1] = En1[q];
    En[q][2] = En2[q];
  }
  LawResult law[4];
  if (nh)
    neo_hookean_plane_stress<4>(En, m.mu, m.lambda, &m.c33[NeoHookeanCache::size * 4 * cell], law);
  else
    for (unsigned int q = 0; q < 4; ++q)
      law[q] = svk_plane_stress(En[q], m.E_plane, m.prm.poisson_ratio);
  for (unsigned int q = 0; q < 4; ++q) {
    energy += R.weight[q] * t0 / m.pre2 * law[q].W;
    if (stats) {
      const double* S = law[q].S;
      const double ca = 1 + 2 * En[q][0], cb = 1 + 2 * En[q][1], cc = 2 * En[q][2];
      const double cmax = 0.5 * (ca + cb) + std::sqrt(0.25 * (ca - cb) * (ca - cb) + cc * cc);
      const double smax =
          0.5 * (S[0] + S[1]) + std::sqrt(0.25 * (S[0] - S[1]) * (S[0] - S[1]) + S[2] * S[2]);
      stats[0] = std::max(stats[0], cmax);
      stats[1] = std::max(stats[1], smax);
    }
  }
  // P = F S (3x2), then f_a = w P g_a.
  const v4 w = load4(R.weight) * splat4(t0);
  const v4 S0{law[0].S[0], law[1].S[0], law[2].S[0], law[3].S[0]};
  const v4 S1{law[0].S[1], law[1].S[1], law[2].S[1], law[3].S[1]};
  const v4 S2{law[0].S[2], law[1].S[2], law[2].S[2], law[3].S[2]};
  v4 P[3][2];
  for (int d = 0; d < 3; ++d) {
    P[d][0] = w * (F[d][0] * S0 + F[d][1] * S2);
    P[d][1] = w * (F[d][0] * S2 + F[d][1] * S1);
  }
  for (int a = 0; a < 4; ++a) {
    const v4 ga0 = load4(R.g[a][0]), ga1 = load4(R.g[a][1]);
    for (int d = 0; d < 3; ++d)
      f[3 * a + d] = sum_in_order(P[d][0] * ga0 + P[d][1] * ga1);
  }
  if (with_pressure && p != 0.0) {
    // x_xi = (1-eta)(x1-x0) + eta(x3-x2); x_eta = (1-xi)(x2-x0) + xi(x3-x1)
    const v4 xi = gauss_xi(), eta = gauss_eta();
    const v4 one = splat4(1.0);
    v4 tx[3], te[3];
    for (int d = 0; d < 3; ++d) {
      tx[d] = (one - eta) * splat4(xc[3 + d] - xc[d]) + eta * splat4(xc[9 + d] - xc[6 + d]);
      te[d] = (one - xi) * splat4(xc[6 + d] - xc[d]) + xi * splat4(xc[9 + d] - xc[3 + d]);
    }
    const v4 n[3] = {tx[1] * te[2] - tx[2] * te[1], tx[2] * te[0] - tx[0] * te[2],
                     tx[0] * te[1] - tx[1] * te[0]};
    const v4 Nq[4] = {(one - xi) * (one - eta), xi * (one - eta), (one - xi) * eta, xi * eta};
    const v4 p4 = splat4(0.25 * p);
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d) {
        const v4 t = p4 * Nq[a] * n[d];
        for (int q = 0; q < 4; ++q)
          f[3 * a + d] -= t[q];
      }
  }
  return energy;
}

double Membrane::Impl::assemble_cell_forces(const std::vector<Vec3>& pos, double p,
                                            bool with_pressure, std::vector<Vec3>& f) const {
  const long nc = static_cast<long>(cells.size());
  cell_force.resize(12 * cells.size());
  item_energy.resize(cells.size());
  double cmax = 0.0, smax = 0.0;
// Small meshes run serially: a parallel region costs more than their work.
#pragma omp parallel for schedule(static) reduction(max : cmax, smax) if (nc > 2048)
  for (long c = 0; c < nc; ++c) {
    double xc[12];
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d)
        xc[3 * a + d] = pos[cells[c][a]][d];
    double stats[2] = {0.0, 0.0};
    item_energy[c] = cell_kernel(*this, static_cast<unsigned int>(c), xc, p, with_pressure,
                                 &cell_force[12 * c], stats);
    cmax = std::max(cmax, stats[0]);
    smax = std::max(smax, stats[1]);
  }
  const double energy = ordered_sum(item_energy);
  state_cmax = cmax;
  state_smax = smax;
  state_valid = true;
  // Gather: node (i, j) is vertex 3 of cell (i-1, j-1), 2 of (i, j-1), 1 of
  // (i-1, j) and 0 of (i, j).
  const long n_a = n_around, n_z = n_along;
#pragma omp parallel for schedule(static) if (nc > 2048)
  for (long j = 0; j <= n_z; ++j)
    for (long i = 0; i < n_a; ++i) {
      const unsigned int nd = node(static_cast<unsigned int>(i), static_cast<unsigned int>(j));
      const long im = i == 0 ? n_a - 1 : i - 1;
      const long contrib[4][3] = {{im, j - 1, 3}, {i, j - 1, 2}, {im, j, 1}, {i, j, 0}};
      for (const auto& cc : contrib) {
        if (cc[1] < 0 || cc[1] >= n_z)
          continue;
        const double* fc = &cell_force[12 * (cc[1] * n_a + cc[0]) + 3 * cc[2]];
        for (int d = 0; d < 3; ++d)
          f[nd][d] += fc[d];
      }
    }
  return energy;
}

void Membrane::Impl::residual(const std::vector<Vec3>& pos, double p, double ext_factor,
                              std::vector<Vec3>& r, double* energy_membrane,
                              double* energy_bending) const {
  r.assign(pos.size(), Vec3{0, 0, 0});
  const double em = assemble_cell_forces(pos, p, true, r);
  const double eb = prm.bending ? assemble_bending_forces(pos, r) : 0.0;
  if (pressure_on_caps)
    add_cap_pressure(pos, p, r);
  for (std::size_t n = 0; n < pos.size(); ++n)
    for (int d = 0; d < 3; ++d)
      r[n][d] -= ext_factor * f_ext[n][d];
  if (energy_membrane)
    *energy_membrane = em;
  if (energy_bending)
    *energy_bending = eb;
}

} // namespace cemdem::membrane
