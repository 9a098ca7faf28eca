// Fabric tensors (paper Eqs. 1-2) on contact sets whose tensor is known in
// closed form.

#include "analysis/fabric.h"
#include "dem/random.h"
#include "tests/analysis/lattice.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace cemdem;
using namespace cemdem::analysis;

TEST_CASE("simple cubic contacts give R = I/3", "[analysis][fabric]") {
  // Touching spheres of radius 0.5 on a 4 x 4 x 4 simple cubic lattice: 48
  // contacts along each axis.
  SnapshotParticles p;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        p.id.push_back(p.id.size());
        p.position.push_back(Vec3{1.0 * i, 1.0 * j, 1.0 * k});
        p.radius.push_back(0.5);
      }
  const SnapshotContacts c = test::touching(p);
  REQUIRE(c.size() == 3 * 48);
  const Fabric f = fabric(c.normal);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      CHECK(f.tensor[i][j] == Approx(i == j ? 1.0 / 3.0 : 0.0).margin(1e-15));
  for (double l : f.eigenvalue)
    CHECK(l == Approx(1.0 / 3.0).epsilon(1e-14));
  CHECK(f.z_over_x() == Approx(1.0).epsilon(1e-13));
  CHECK(f.anisotropy == Approx(0.0).margin(1e-14));
}

TEST_CASE("contacts all along z give diag(0, 0, 1)", "[analysis][fabric]") {
  const std::vector<Vec3> n{{0, 0, 1}, {0, 0, -1}, {0, 0, 1}};
  const Fabric f = fabric(n);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      CHECK(f.tensor[i][j] == (i == 2 && j == 2 ? 1.0 : 0.0));
  CHECK(f.lambda_z == Approx(1.0));
  CHECK(f.lambda_x == Approx(0.0).margin(1e-15));
  CHECK(f.lambda_y == Approx(0.0).margin(1e-15));
  CHECK(std::abs(f.eigenvector[2].z) == Approx(1.0));
  CHECK(f.anisotropy == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("eigenvalues of R sum to 1 and decompose the tensor", "[analysis][fabric]") {
  Rng rng(7);
  std::vector<Vec3> n;
  std::vector<double> w;
  for (int k = 0; k < 1000; ++k) {
    // Directions biased towards z, so that the tensor is anisotropic.
    const Vec3 v{2 * uniform01(rng) - 1, 2 * uniform01(rng) - 1, 3 * (2 * uniform01(rng) - 1)};
    n.push_back(v / norm(v));
    w.push_back(1 + 10 * uniform01(rng));
  }
  for (const Fabric& f : {fabric(n), fabric(n, w)}) {
    const double sum = f.eigenvalue[0] + f.eigenvalue[1] + f.eigenvalue[2];
    CHECK(sum == Approx(f.trace()).epsilon(1e-13));
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = f.eigenvector[k];
      for (int i = 0; i < 3; ++i) {
        const double tv = f.tensor[i][0] * v.x + f.tensor[i][1] * v.y + f.tensor[i][2] * v.z;
        const double lv = f.eigenvalue[k] * (i == 0 ? v.x : i == 1 ? v.y : v.z);
        CHECK(tv == Approx(lv).margin(1e-13 * f.trace()));
      }
    }
    CHECK(f.lambda_z == f.eigenvalue[2]); // the z-biased direction is the largest
  }
  CHECK(fabric(n).trace() == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("normal-force fabric weights each contact by its force", "[analysis][fabric]") {
  // F^n = (1/N) sum f n n: forces 1 along x, 2 along y, 6 along z (N = 3).
  const std::vector<Vec3> n{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}};
  const std::vector<double> f{1, 2, 6};
  const Fabric t = fabric(n, f);
  CHECK(t.lambda_x == Approx(1.0 / 3.0));
  CHECK(t.lambda_y == Approx(2.0 / 3.0));
  CHECK(t.lambda_z == Approx(2.0));
  CHECK(t.z_over_x() == Approx(6.0));
  CHECK(t.y_over_x() == Approx(2.0));
  CHECK(t.z_over_y() == Approx(3.0));
}

TEST_CASE("axisymmetric anisotropy is (lambda_z - lambda_x) / trace", "[analysis][fabric]") {
  // Two contacts along z, one along x, one along y: R = diag(1/4, 1/4, 1/2).
  const std::vector<Vec3> n{{0, 0, 1}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
  const Fabric f = fabric(n);
  CHECK(f.anisotropy == Approx(0.25).epsilon(1e-14));
  CHECK(f.z_over_x() == Approx(2.0).epsilon(1e-14));
}
