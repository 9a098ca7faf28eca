// Patch tests of the membrane and exactness tests of the pressure load.
//
// - A homogeneous equibiaxial stretch x = lambda X gives C = lambda^2 I in every
//   tangent plane, so on a distorted mesh (non-planar cells) every Gauss point
//   must carry the closed-form stress to round-off.
// - A biaxial stretch (lambda_1 around, lambda_2 along) on the regular mesh,
//   whose flat facets contain the axis, likewise.
// - A large rigid rotation plus translation gives zero strain, stress and
//   internal force (membrane and bending) to round-off.
// - On a closed surface (lateral + caps) the follower pressure has zero net
//   force and moment, for any shape; the enclosed volume is exact.
#include "support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace cemdem::membrane;
using namespace cemdem::membrane::testing;

namespace {
MembraneParameters patch_parameters(MaterialModel model, double distortion) {
  MembraneParameters p = tube(24, 6, model);
  p.mesh_distortion = distortion;
  p.bending = true;
  return p;
}
} // namespace

TEST_CASE("patch test: equibiaxial stretch on a distorted mesh is exact", "[membrane][patch]") {
  const double lambda = 1.3;
  for (const MaterialModel model :
       {MaterialModel::neo_hookean, MaterialModel::st_venant_kirchhoff}) {
    const MembraneParameters prm = patch_parameters(model, 0.25);
    Membrane m(prm);
    std::vector<Vec3> x = m.reference_positions();
    for (auto& p : x)
      for (double& c : p)
        c *= lambda;
    m.set_positions(x);
    const auto exact = model == MaterialModel::neo_hookean
                           ? nh_biaxial(lambda, lambda, prm.youngs_modulus, prm.poisson_ratio)
                           : svk_biaxial(lambda, lambda, prm.youngs_modulus, prm.poisson_ratio);
    double max_err = 0;
    for (const PointState& s : m.point_states()) {
      max_err = std::max(max_err, std::abs(s.S[0] - exact[0]) / exact[0]);
      max_err = std::max(max_err, std::abs(s.S[1] - exact[1]) / exact[0]);
      max_err = std::max(max_err, std::abs(s.S[2]) / exact[0]);
    }
    INFO("max relative stress error " << max_err);
    CHECK(max_err < 1e-12);
  }
}

TEST_CASE("patch test: biaxial stretch on the regular mesh is exact", "[membrane][patch]") {
  const double l1 = 1.2, l2 = 0.9;
  for (const MaterialModel model :
       {MaterialModel::neo_hookean, MaterialModel::st_venant_kirchhoff}) {
    const MembraneParameters prm = patch_parameters(model, 0.0);
    Membrane m(prm);
    std::vector<Vec3> x = m.reference_positions();
    for (auto& p : x)
      p = {l1 * p[0], l1 * p[1], l2 * p[2]};
    m.set_positions(x);
    const auto exact = model == MaterialModel::neo_hookean
                           ? nh_biaxial(l1, l2, prm.youngs_modulus, prm.poisson_ratio)
                           : svk_biaxial(l1, l2, prm.youngs_modulus, prm.poisson_ratio);
    double max_err = 0;
    for (const PointState& s : m.point_states()) {
      max_err = std::max(max_err, std::abs(s.S[0] - exact[0]) / std::abs(exact[0]));
      max_err = std::max(max_err, std::abs(s.S[1] - exact[1]) / std::abs(exact[0]));
      max_err = std::max(max_err, std::abs(s.S[2]) / std::abs(exact[0]));
      max_err = std::max(max_err, std::abs(s.E[0] - 0.5 * (l1 * l1 - 1)));
    }
    INFO("max relative stress error " << max_err);
    CHECK(max_err < 1e-12);
  }
}

TEST_CASE("patch test: a large rigid rotation gives zero stress and force", "[membrane][patch]") {
  for (const MaterialModel model :
       {MaterialModel::neo_hookean, MaterialModel::st_venant_kirchhoff}) {
    const MembraneParameters prm = patch_parameters(model, 0.25);
    Membrane m(prm);
    // 70 degrees about (1, 2, 3)/|.|, then a translation.
    const double angle = 70.0 * M_PI / 180.0;
    const double nrm = std::sqrt(14.0);
    const double k[3] = {1 / nrm, 2 / nrm, 3 / nrm};
    const double c = std::cos(angle), s = std::sin(angle);
    double Q[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        Q[i][j] = (i == j ? c : 0.0) + (1 - c) * k[i] * k[j];
    Q[0][1] -= s * k[2];
    Q[0][2] += s * k[1];
    Q[1][0] += s * k[2];
    Q[1][2] -= s * k[0];
    Q[2][0] -= s * k[1];
    Q[2][1] += s * k[0];
    std::vector<Vec3> x = m.reference_positions();
    for (auto& p : x) {
      const Vec3 p0 = p;
      for (int i = 0; i < 3; ++i)
        p[i] = Q[i][0] * p0[0] + Q[i][1] * p0[1] + Q[i][2] * p0[2] + 0.3 * (i + 1);
    }
    m.set_positions(x);
    double max_S = 0;
    for (const PointState& st : m.point_states())
      for (double v : st.S)
        max_S = std::max(max_S, std::abs(v));
    double max_f = 0;
    for (const Vec3& f : m.internal_forces())
      for (double v : f)
        max_f = std::max(max_f, std::abs(v));
    const double E = prm.youngs_modulus, h = 2 * M_PI * prm.radius / prm.cells_around;
    INFO("max |S|/E " << max_S / E << ", max |f|/(E t h) " << max_f / (E * prm.thickness * h));
    CHECK(max_S / E < 1e-12);
    CHECK(max_f / (E * prm.thickness * h) < 1e-12);
    const Energies e = m.energies();
    CHECK(std::abs(e.membrane) < 1e-20 * E);
    CHECK(std::abs(e.bending) < 1e-20 * E);
  }
}

TEST_CASE("closed surface: follower pressure has zero net force and moment",
          "[membrane][pressure]") {
  MembraneParameters prm = tube(24, 8, MaterialModel::neo_hookean);
  Membrane m(prm);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Vec3> x = m.reference_positions();
  for (auto& p : x)
    for (double& c : p)
      c += u(rng);
  m.set_positions(x);
  const double p = 1234.5;
  m.set_pressure(p, true);
  const auto f = m.pressure_forces();
  Vec3 F{0, 0, 0}, M{0, 0, 0};
  double sum_abs = 0;
  for (std::size_t n = 0; n < f.size(); ++n) {
    for (int d = 0; d < 3; ++d) {
      F[d] += f[n][d];
      sum_abs += std::abs(f[n][d]);
    }
    M[0] += x[n][1] * f[n][2] - x[n][2] * f[n][1];
    M[1] += x[n][2] * f[n][0] - x[n][0] * f[n][2];
    M[2] += x[n][0] * f[n][1] - x[n][1] * f[n][0];
  }
  const double scale = p * 2 * M_PI * prm.radius * prm.height;
  INFO("sum |f| / (p A) = " << sum_abs / scale);
  CHECK(sum_abs / scale > 0.5);
  for (int d = 0; d < 3; ++d) {
    CHECK(std::abs(F[d]) / scale < 1e-13);
    CHECK(std::abs(M[d]) / (scale * prm.radius) < 1e-13);
  }
}

TEST_CASE("enclosed volume of the faceted cylinder is exact", "[membrane][pressure]") {
  const MembraneParameters prm = tube(20, 5, MaterialModel::neo_hookean);
  Membrane m(prm);
  const unsigned int n = prm.cells_around;
  const double V0 = 0.5 * n * prm.radius * prm.radius * std::sin(2 * M_PI / n) * prm.height;
  CHECK(std::abs(m.enclosed_volume() / V0 - 1) < 1e-13);
  std::vector<Vec3> x = m.reference_positions();
  for (auto& p : x)
    p = {1.1 * p[0] + 0.2, 1.1 * p[1] - 0.1, 0.8 * p[2] + 3.0};
  m.set_positions(x);
  CHECK(std::abs(m.enclosed_volume() / (V0 * 1.21 * 0.8) - 1) < 1e-13);
}

TEST_CASE("cell connectivity: outward normals and shared nodes", "[membrane][mesh]") {
  const MembraneParameters prm = tube(16, 4, MaterialModel::neo_hookean);
  Membrane m(prm);
  REQUIRE(m.n_cells() == 64);
  REQUIRE(m.n_nodes() == 16 * 5);
  const auto& X = m.reference_positions();
  for (unsigned int c = 0; c < m.n_cells(); ++c) {
    const auto v = m.cell_nodes(c);
    Vec3 tx, te, centre{0, 0, 0};
    for (int d = 0; d < 3; ++d) {
      tx[d] = X[v[1]][d] - X[v[0]][d];
      te[d] = X[v[2]][d] - X[v[0]][d];
      for (unsigned int k = 0; k < 4; ++k)
        centre[d] += 0.25 * X[v[k]][d];
    }
    const Vec3 n{tx[1] * te[2] - tx[2] * te[1], tx[2] * te[0] - tx[0] * te[2],
                 tx[0] * te[1] - tx[1] * te[0]};
    CHECK(n[0] * centre[0] + n[1] * centre[1] > 0); // outward
  }
  CHECK(m.cell_nodes(15)[1] == m.cell_nodes(0)[0]); // the seam closes
}

TEST_CASE("prestretch: the mesh carries the stress of the stretched natural sheet",
          "[membrane][patch]") {
  // The mesh is the natural sheet stretched by lambda_p in every in-plane
  // direction: at the reference the stress is that of C = lambda_p^2 I, the
  // Cauchy resultant is t0 S (J = lambda_p^2 cancels F F^T), and the mass is
  // that of the natural sheet, rho t0 A / lambda_p^2.
  for (const MaterialModel model :
       {MaterialModel::neo_hookean, MaterialModel::st_venant_kirchhoff}) {
    MembraneParameters prm = patch_parameters(model, 0.0);
    prm.prestretch = 1.2;
    Membrane m(prm);
    const auto exact = model == MaterialModel::neo_hookean
                           ? nh_biaxial(1.2, 1.2, prm.youngs_modulus, prm.poisson_ratio)
                           : svk_biaxial(1.2, 1.2, prm.youngs_modulus, prm.poisson_ratio);
    double max_err = 0;
    for (const PointState& s : m.point_states()) {
      max_err = std::max(max_err, std::abs(s.S[0] - exact[0]) / exact[0]);
      max_err = std::max(max_err,
                         std::abs(s.N[0] - prm.thickness * exact[0]) / (prm.thickness * exact[0]));
    }
    CHECK(max_err < 1e-12);
    double mass = 0;
    for (double mn : m.nodal_masses())
      mass += mn;
    const unsigned int n = prm.cells_around;
    const double area = n * 2 * prm.radius * std::sin(M_PI / n) * prm.height;
    CHECK(std::abs(mass / (prm.density * prm.thickness * area / 1.44) - 1) < 1e-13);
  }
}
