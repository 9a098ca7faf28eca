// The mesh of the open cylinder and the reference data computed once from it.
//
// We build the Triangulation<2,3> ourselves from a logically rectangular grid
// of n_around x n_along bilinear cells, rather than by extracting the surface of
// a cylinder_shell: the (i, j) structure is what the rotation-free bending
// stencil and the end rings need, and the cell shape is the same. Cells are
// ordered so that xi runs around (counter-clockwise seen from +z) and eta along
// z, which makes x_xi cross x_eta the outward normal. The exact
// CylindricalManifold is attached so that refinement and curved output stay on
// the cylinder.
//
// Reference data per Gauss point: a local orthonormal basis (E1 along x_xi,
// E2 completing it in the tangent plane), the shape gradients in that basis and
// the weight |X_xi cross X_eta| / 4. Lumped masses are the row sums of the
// consistent mass matrix of the natural sheet.
#include "dealii_side.h"
#include "gauss_points.h"
#include "material.h"

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria_description.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace cemdem::membrane {

namespace {

// Node positions, optionally distorted inside the cylinder (interior rows only,
// so that the end rings stay planar circles).
void place_nodes(Membrane::Impl& m) {
  const MembraneParameters& prm = m.prm;
  const unsigned int na = m.n_around, nz = m.n_along;
  const double R = prm.radius, H = prm.height;
  const double dtheta = 2.0 * M_PI / na, dz = H / nz;
  std::mt19937 rng(prm.distortion_seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  m.X.resize(static_cast<std::size_t>(na) * (nz + 1));
  for (unsigned int j = 0; j <= nz; ++j)
    for (unsigned int i = 0; i < na; ++i) {
      double theta = i * dtheta, z = j * dz;
      if (prm.mesh_distortion > 0 && j > 0 && j < nz) {
        theta += prm.mesh_distortion * dtheta * uniform(rng);
        z += prm.mesh_distortion * dz * uniform(rng);
      }
      if (prm.geometry == Geometry::annulus) {
        // Uniform in ln r: cells of the same shape from the inner edge out.
        const double r = prm.inner_radius * std::pow(R / prm.inner_radius, double(j) / nz);
        m.X[m.node(i, j)] = {r * std::cos(theta), r * std::sin(theta), 0.0};
      } else {
        m.X[m.node(i, j)] = {R * std::cos(theta), R * std::sin(theta), z};
      }
    }
}

// deal.II triangulation with the exact cylindrical manifold, its dofs, and
// the maps from nodes to dofs and from active cells to our cells.
void build_dealii_side(Membrane::Impl& m) {
  const unsigned int na = m.n_around, nz = m.n_along;
  m.dealii_side = std::make_unique<DealiiSide>();
  DealiiSide& side = *m.dealii_side;
  std::vector<dealii::Point<3>> vertices(m.X.size());
  for (std::size_t n = 0; n < m.X.size(); ++n)
    vertices[n] = dealii::Point<3>(m.X[n][0], m.X[n][1], m.X[n][2]);
  std::vector<dealii::CellData<2>> cell_data(m.cells.size());
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    for (unsigned int k = 0; k < 4; ++k)
      cell_data[c].vertices[k] = m.cells[c][k];
  auto& tria = side.triangulation;
  tria.create_triangulation(vertices, cell_data, dealii::SubCellData());
  if (m.prm.geometry == Geometry::cylinder) {
    tria.set_all_manifold_ids(0);
    tria.set_manifold(0, dealii::CylindricalManifold<2, 3>(2));
  }
  auto& dh = side.dof_handler;
  dh.reinit(tria);
  dh.distribute_dofs(side.fe);
  side.node_dof.assign(3 * m.X.size(), 0);
  side.cell_of_active.assign(tria.n_active_cells(), 0);
  for (const auto& cell : dh.active_cell_iterators()) {
    unsigned int jmin = nz, imin = na;
    bool wraps = false;
    for (unsigned int k = 0; k < 4; ++k) {
      const unsigned int n = cell->vertex_index(k);
      for (unsigned int c = 0; c < 3; ++c)
        side.node_dof[3 * n + c] = cell->vertex_dof_index(k, c);
      jmin = std::min(jmin, n / na);
      imin = std::min(imin, n % na);
      wraps = wraps || (n % na == na - 1);
    }
    if (wraps && imin == 0)
      imin = na - 1;
    side.cell_of_active[cell->active_cell_index()] = jmin * na + imin;
  }
}

// The reference data of Gauss point (xi, eta) of the cell with nodes `nodes`.
ReferencePoint reference_point(const std::vector<Vec3>& X, const std::array<unsigned int, 4>& nodes,
                               double xi, double eta) {
  const double dN[4][2] = {{-(1 - eta), -(1 - xi)}, {(1 - eta), -xi}, {-eta, (1 - xi)}, {eta, xi}};
  Vec3 tx{0, 0, 0}, te{0, 0, 0};
  for (int a = 0; a < 4; ++a)
    for (int d = 0; d < 3; ++d) {
      tx[d] += dN[a][0] * X[nodes[a]][d];
      te[d] += dN[a][1] * X[nodes[a]][d];
    }
  ReferencePoint rp;
  const double ltx = std::sqrt(tx[0] * tx[0] + tx[1] * tx[1] + tx[2] * tx[2]);
  for (int d = 0; d < 3; ++d)
    rp.E1[d] = tx[d] / ltx;
  const double te1 = te[0] * rp.E1[0] + te[1] * rp.E1[1] + te[2] * rp.E1[2];
  for (int d = 0; d < 3; ++d)
    rp.E2[d] = te[d] - te1 * rp.E1[d];
  const double le2 = std::sqrt(rp.E2[0] * rp.E2[0] + rp.E2[1] * rp.E2[1] + rp.E2[2] * rp.E2[2]);
  for (int d = 0; d < 3; ++d)
    rp.E2[d] /= le2;
  // J2[alpha][k] = E_alpha . X_,k ; here J2 = [[ltx, te1], [0, le2]].
  const double j11 = ltx, j12 = te1, j22 = le2;
  const double det = j11 * j22;
  // g_a[alpha] = sum_k dN_a/dxi_k (J2^-1)_{k alpha}; J2^-1 = [[1/j11, -j12/det], [0, 1/j22]].
  for (int a = 0; a < 4; ++a) {
    rp.g[a][0] = dN[a][0] / j11;
    rp.g[a][1] = -dN[a][0] * j12 / det + dN[a][1] / j22;
  }
  rp.weight = 0.25 * det;
  const double Nq[4] = {(1 - xi) * (1 - eta), xi * (1 - eta), (1 - xi) * eta, xi * eta};
  for (int a = 0; a < 4; ++a)
    rp.N[a] = Nq[a];
  return rp;
}

// Reference data at the Gauss points, lumped masses and the smallest cell
// edges in each direction.
void compute_reference_data(Membrane::Impl& m) {
  const std::vector<Vec3>& X = m.X;
  m.qp.resize(4 * m.cells.size());
  m.c33.assign(NeoHookeanCache::size * m.qp.size(), 0.0); // neo-Hookean start values (material.h)
  m.mass.assign(X.size(), 0.0);
  m.h_min1 = m.h_min2 = std::numeric_limits<double>::max();
  const double areal_mass = m.prm.density * m.prm.thickness / m.pre2;
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const auto& nodes = m.cells[c];
    const Vec3 &x0 = X[nodes[0]], &x1 = X[nodes[1]], &x2 = X[nodes[2]], &x3 = X[nodes[3]];
    auto dist = [](const Vec3& a, const Vec3& b) {
      return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                       (a[2] - b[2]) * (a[2] - b[2]));
    };
    m.h_min1 = std::min({m.h_min1, dist(x0, x1), dist(x2, x3)});
    m.h_min2 = std::min({m.h_min2, dist(x0, x2), dist(x1, x3)});
    for (unsigned int q = 0; q < 4; ++q) {
      ReferencePoint& rp = m.qp[4 * c + q];
      rp = reference_point(X, nodes, gauss[q][0], gauss[q][1]);
      for (int a = 0; a < 4; ++a)
        m.mass[nodes[a]] += areal_mass * rp.weight * rp.N[a];
    }
  }
}

// The Gauss point data again, per cell in columns of its 4 points (the kernels' layout).
void fill_cell_references(Membrane::Impl& m) {
  m.cell_ref.resize(m.cells.size());
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    for (unsigned int q = 0; q < 4; ++q) {
      const ReferencePoint& rp = m.qp[4 * c + q];
      CellReference& r = m.cell_ref[c];
      for (int a = 0; a < 4; ++a)
        for (int al = 0; al < 2; ++al)
          r.g[a][al][q] = rp.g[a][al];
      for (int d = 0; d < 3; ++d) {
        r.E1[d][q] = rp.E1[d];
        r.E2[d][q] = rp.E2[d];
      }
      r.weight[q] = rp.weight;
    }
}

} // namespace

void Membrane::Impl::build_mesh() {
  place_nodes(*this);
  cells.clear();
  for (unsigned int j = 0; j < n_along; ++j)
    for (unsigned int i = 0; i < n_around; ++i)
      cells.push_back({node(i, j), node(i + 1, j), node(i, j + 1), node(i + 1, j + 1)});
  build_dealii_side(*this);
  compute_reference_data(*this);
  fill_cell_references(*this);
}

} // namespace cemdem::membrane
