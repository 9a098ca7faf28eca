// Rotation-free Kirchhoff bending on the structured cylinder mesh.
//
// Why this formulation: the membrane is a thin latex sleeve (R/t ~ 100), so
// transverse shear is negligible and a Kirchhoff-Love model is the right
// physics. A rotation-free form keeps three translational dofs per node, the
// same as the membrane and the particle contact, and needs no director field
// or reduced integration (hence no hourglass control). Like the BPN/BST
// rotation-free shells of Onate and Zarate, the curvature at a node comes from
// its patch of neighbours: on our logically rectangular mesh (i around, j
// along) the 3x3 node patch gives by central differences
//   x_11 = (x_{i+1} - 2 x_i + x_{i-1}) / s1^2,   x_22 likewise in j,
//   x_12 = (x_{i+1,j+1} - x_{i+1,j-1} - x_{i-1,j+1} + x_{i-1,j-1}) / (4 s1 s2),
//   a_1 = (x_{i+1} - x_{i-1}) / (2 s1), a_2 likewise,  n = a_1 x a_2 / |a_1 x a_2|,
// the curvature b_ab = x_ab . n and the bending strain kappa = b - B (B the same
// stencil on the reference mesh, so the reference is exactly unstrained and a
// rigid motion, which rotates x_ab and n together, gives kappa = 0 exactly).
// The energy of the node is the Koiter bending energy of its tributary area A,
//   W = A D/2 [(1 - nu)(k11^2 + k22^2 + 2 k12^2) + nu (k11 + k22)^2],
// second-order accurate for smooth fields. The end rings carry no curvature
// term: the free edge of the sleeve, or its hinge on a platen, transmits no
// moment (M_zz = 0 there), which is also the rigid-diaphragm condition of the
// pinched-cylinder benchmark.
//
// The force is the exact gradient of W: with v = sum_ab M_ab x_ab and
// w = (v - (v.n) n)/|a1 x a2|, dW = sum_ab M_ab n.dx_ab + (a2 x w).da1 + (w x a1).da2.
#include "internal.h"

#include <cmath>
#include <limits>

namespace cemdem::membrane {

namespace {
inline void cross(const double* a, const double* b, double* c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// Curvature b11, b22, b12 of a patch, with the intermediate quantities.
struct PatchGeometry {
  double d[3][3]; // x_11, x_22, x_12
  double a1[3], a2[3], n[3], mnorm;
  double b[3];
};

inline PatchGeometry patch_geometry(const double* xs, const BendingStencil& s) {
  PatchGeometry g;
  const double i11 = s.i11, i22 = s.i22, i12 = s.i12;
  for (int k = 0; k < 3; ++k) {
    const double c = xs[12 + k];
    g.d[0][k] = (xs[15 + k] - 2 * c + xs[9 + k]) * i11;
    g.d[1][k] = (xs[21 + k] - 2 * c + xs[3 + k]) * i22;
    g.d[2][k] = (xs[24 + k] - xs[6 + k] - xs[18 + k] + xs[k]) * i12;
    g.a1[k] = (xs[15 + k] - xs[9 + k]) * s.h1;
    g.a2[k] = (xs[21 + k] - xs[3 + k]) * s.h2;
  }
  double m[3];
  cross(g.a1, g.a2, m);
  g.mnorm = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
  for (int k = 0; k < 3; ++k)
    g.n[k] = m[k] / g.mnorm;
  for (int ab = 0; ab < 3; ++ab)
    g.b[ab] = g.d[ab][0] * g.n[0] + g.d[ab][1] * g.n[1] + g.d[ab][2] * g.n[2];
  return g;
}
} // namespace

void Membrane::Impl::setup_bending() {
  stencils.clear();
  stencil_of_node.assign(n_nodes(), std::numeric_limits<unsigned int>::max());
  if (n_along < 2)
    return;
  const double s1 = 2.0 * M_PI * prm.radius / n_around;
  const double s2 = prm.height / n_along;
  for (unsigned int j = 1; j < n_along; ++j)
    for (unsigned int i = 0; i < n_around; ++i) {
      BendingStencil s;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          s.nodes[(dj + 1) * 3 + (di + 1)] = node(i + n_around + di, j + dj);
      s.s1 = s1;
      s.s2 = s2;
      s.i11 = 1.0 / (s1 * s1);
      s.i22 = 1.0 / (s2 * s2);
      s.i12 = 0.25 / (s1 * s2);
      s.h1 = 0.5 / s1;
      s.h2 = 0.5 / s2;
      s.area = 0;
      double xs[27];
      for (int k = 0; k < 9; ++k)
        for (int d = 0; d < 3; ++d)
          xs[3 * k + d] = X[s.nodes[k]][d];
      const PatchGeometry g = patch_geometry(xs, s);
      for (int ab = 0; ab < 3; ++ab)
        s.B[ab] = g.b[ab];
      stencil_of_node[node(i, j)] = static_cast<unsigned int>(stencils.size());
      stencils.push_back(s);
    }
  // Tributary area: a quarter of each incident cell's reference area.
  for (std::size_t c = 0; c < cells.size(); ++c) {
    double area = 0;
    for (unsigned int q = 0; q < 4; ++q)
      area += qp[4 * c + q].weight;
    for (unsigned int a = 0; a < 4; ++a) {
      const unsigned int s = stencil_of_node[cells[c][a]];
      if (s != std::numeric_limits<unsigned int>::max())
        stencils[s].area += 0.25 * area;
    }
  }
}

double stencil_kernel(const Membrane::Impl& m, const BendingStencil& s, const double* xs, double* f,
                      double* moments) {
  const PatchGeometry g = patch_geometry(xs, s);
  const double nu = m.prm.poisson_ratio;
  const double k11 = g.b[0] - s.B[0], k22 = g.b[1] - s.B[1], k12 = g.b[2] - s.B[2];
  const double AD = s.area * m.D;
  // M_ab = dW/dk_ab.
  const double M[3] = {AD * (k11 + nu * k22), AD * (k22 + nu * k11), AD * 2.0 * (1 - nu) * k12};
  if (moments) {
    moments[0] = m.D * (k11 + nu * k22);
    moments[1] = m.D * (k22 + nu * k11);
    moments[2] = m.D * (1 - nu) * k12;
  }
  const double W =
      0.5 * AD *
      ((1 - nu) * (k11 * k11 + k22 * k22 + 2 * k12 * k12) + nu * (k11 + k22) * (k11 + k22));
  double v[3], w[3], g1[3], g2[3];
  for (int k = 0; k < 3; ++k)
    v[k] = M[0] * g.d[0][k] + M[1] * g.d[1][k] + M[2] * g.d[2][k];
  const double vn = v[0] * g.n[0] + v[1] * g.n[1] + v[2] * g.n[2];
  for (int k = 0; k < 3; ++k)
    w[k] = (v[k] - vn * g.n[k]) / g.mnorm;
  cross(g.a2, w, g1);
  cross(w, g.a1, g2);
  const double i11 = s.i11, i22 = s.i22, i12 = s.i12, h1 = s.h1, h2 = s.h2;
  for (int k = 0; k < 3; ++k) {
    const double n11 = M[0] * i11 * g.n[k], n22 = M[1] * i22 * g.n[k], n12 = M[2] * i12 * g.n[k];
    f[0 + k] = n12;
    f[3 + k] = n22 - h2 * g2[k];
    f[6 + k] = -n12;
    f[9 + k] = n11 - h1 * g1[k];
    f[12 + k] = -2.0 * (n11 + n22);
    f[15 + k] = n11 + h1 * g1[k];
    f[18 + k] = -n12;
    f[21 + k] = n22 + h2 * g2[k];
    f[24 + k] = n12;
  }
  return W;
}

double Membrane::Impl::assemble_bending_forces(const std::vector<Vec3>& pos,
                                               std::vector<Vec3>& f) const {
  const long ns = static_cast<long>(stencils.size());
  stencil_force.resize(27 * stencils.size());
  item_energy.resize(stencils.size());
// Small meshes run serially: a parallel region costs more than their work.
#pragma omp parallel for schedule(static) if (ns > 2048)
  for (long s = 0; s < ns; ++s) {
    double xs[27];
    for (int k = 0; k < 9; ++k)
      for (int d = 0; d < 3; ++d)
        xs[3 * k + d] = pos[stencils[s].nodes[k]][d];
    item_energy[s] = stencil_kernel(*this, stencils[s], xs, &stencil_force[27 * s]);
  }
  const double energy = ordered_sum(item_energy);
  // Gather: node (i, j) is entry (di, dj) of the stencil centred at (i-di, j-dj).
  const long n_a = n_around, n_z = n_along;
#pragma omp parallel for schedule(static) if (ns > 2048)
  for (long j = 0; j <= n_z; ++j)
    for (long i = 0; i < n_a; ++i) {
      const unsigned int nd = node(static_cast<unsigned int>(i), static_cast<unsigned int>(j));
      for (int dj = -1; dj <= 1; ++dj) {
        const long jc = j - dj;
        if (jc < 1 || jc > n_z - 1)
          continue;
        for (int di = -1; di <= 1; ++di) {
          long ic = i - di;
          ic = ic < 0 ? ic + n_a : (ic >= n_a ? ic - n_a : ic);
          const double* fs =
              &stencil_force[27 * ((jc - 1) * n_a + ic) + 3 * ((dj + 1) * 3 + di + 1)];
          for (int d = 0; d < 3; ++d)
            f[nd][d] += fs[d];
        }
      }
    }
  return energy;
}

} // namespace cemdem::membrane
