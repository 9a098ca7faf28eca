// Decomposition (distributed/decomposition.h): boxes with equal counts, as
// slabs or by recursive bisection; ghosts within the width, by the distance
// to a box and through the periodic box.
#include "distributed/decomposition.h"

#include <catch2/catch.hpp>

#include <vector>

using cemdem::Domain;
using cemdem::Vec3;
using cemdem::distributed::cut_kind;
using cemdem::distributed::CutKind;
using cemdem::distributed::Decomposition;

namespace {

std::vector<int> counts(const Decomposition& d, const std::vector<Vec3>& x) {
  std::vector<int> c(static_cast<std::size_t>(d.ranks()), 0);
  for (const Vec3& p : x)
    ++c[static_cast<std::size_t>(d.owner(p))];
  return c;
}

// 16 x 8 x 4 points, spaced 1 m in x and z and 1.2 m in y: extents 15, 8.4
// and 3 m, so that no two axes tie at any cut of 8 boxes.
std::vector<Vec3> lattice() {
  std::vector<Vec3> x;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 4; ++k)
        x.push_back({1.0 * i, 1.2 * j, 1.0 * k});
  return x;
}

} // namespace

TEST_CASE("slabs cut the widest axis into equal counts", "[distributed]") {
  std::vector<Vec3> x;
  for (int k = 0; k < 100; ++k)
    x.push_back({0.1 * k, 0.01 * k, 0.0}); // x spans 9.9 m, y 0.99 m
  const Decomposition s(x, Domain{}, 4, CutKind::slabs);
  const auto planes = s.planes();
  REQUIRE(planes.size() == 3);
  for (const auto& p : planes)
    CHECK(p.axis == 0);
  CHECK(counts(s, x) == std::vector<int>{25, 25, 25, 25});
}

TEST_CASE("ghosts go to the slabs within the width, across the periodic faces", "[distributed]") {
  Domain d;
  d.lo = {0, 0, 0};
  d.hi = {8, 1, 1};
  d.periodic = {true, true, true};
  std::vector<Vec3> x;
  for (int k = 0; k < 80; ++k)
    x.push_back({0.05 + 0.1 * k, 0.5, 0.5});
  const Decomposition s(x, d, 4, CutKind::slabs); // cuts at x = 2.05, 4.05, 6.05
  std::vector<int> near;
  s.ghost_ranks({0.1, 0.5, 0.5}, 0.3, near); // slab 0, 0.3 m from the face at x = 0
  CHECK(near == std::vector<int>{3});
  near.clear();
  s.ghost_ranks({3.0, 0.5, 0.5}, 0.3, near); // the middle of slab 1
  CHECK(near.empty());
  near.clear();
  s.ghost_ranks({4.0, 0.5, 0.5}, 0.3, near); // 0.05 m below the cut at 4.05
  CHECK(near == std::vector<int>{2});
  near.clear();
  s.ghost_ranks({4.0, 0.5, 0.5}, 2.0, near); // 1.95 m from slab 0, 2.05 m from slab 3
  CHECK(near == std::vector<int>{0, 2});
}

TEST_CASE("a re-cut puts equal counts in the slabs again, along the same axis", "[distributed]") {
  std::vector<Vec3> x;
  for (int k = 0; k < 100; ++k)
    x.push_back({0.1 * k, 0.01 * k, 0.0});
  Decomposition s(x, Domain{}, 4, CutKind::slabs);
  // The particles crowd into the last quarter of x, and spread in y over
  // 99 m: slabs keep cutting x.
  for (Vec3& p : x) {
    p.x = 7.6 + 0.02 * p.x;
    p.y *= 100;
  }
  CHECK(counts(s, x) == std::vector<int>{0, 0, 0, 100});
  s.recut(x);
  for (const auto& p : s.planes())
    CHECK(p.axis == 0);
  CHECK(counts(s, x) == std::vector<int>{25, 25, 25, 25});
}

TEST_CASE("bisection cuts each box across its own widest axis", "[distributed]") {
  const std::vector<Vec3> x = lattice();
  const Decomposition b(x, Domain{}, 8, CutKind::bisection);
  // The root across x (15 m) at its middle; each half across y (8.4 m
  // against 7 m of x); each quarter across x again (7 m against 3.6 m).
  const auto planes = b.planes();
  REQUIRE(planes.size() == 7);
  const std::vector<std::pair<int, double>> expected{{0, 8.0},     {1, 1.2 * 4}, {0, 4.0}, {0, 4.0},
                                                     {1, 1.2 * 4}, {0, 12.0},    {0, 12.0}};
  for (std::size_t k = 0; k < planes.size(); ++k) {
    CHECK(planes[k].axis == expected[k].first);
    CHECK(planes[k].at == expected[k].second);
  }
  CHECK(counts(b, x) == std::vector<int>(8, 64));
  // Slabs of the same points: eight cuts across x, 2 m apart.
  const Decomposition s(x, Domain{}, 8, CutKind::slabs);
  CHECK(counts(s, x) == std::vector<int>(8, 64));
  for (const auto& p : s.planes())
    CHECK(p.axis == 0);
}

TEST_CASE("bisection gives each of an odd number of ranks its share", "[distributed]") {
  std::vector<Vec3> x;
  for (int k = 0; k < 90; ++k)
    x.push_back({0.1 * k, 0.001 * k, 0.0});
  const Decomposition b(x, Domain{}, 3, CutKind::bisection);
  CHECK(counts(b, x) == std::vector<int>{30, 30, 30});
  const Decomposition five(x, Domain{}, 5, CutKind::bisection);
  CHECK(counts(five, x) == std::vector<int>{18, 18, 18, 18, 18});
}

TEST_CASE("a box's ghosts are the points within the width of it, corners included",
          "[distributed]") {
  const Decomposition b(lattice(), Domain{}, 8, CutKind::bisection);
  // Rank 0 is x < 4, y < 4.8; rank 1 4 <= x < 8, y < 4.8; rank 2 x < 4,
  // y >= 4.8; rank 3 4 <= x < 8, y >= 4.8. The point is 0.1 m from the
  // boxes of ranks 1 and 2 and 0.1 sqrt(2) = 0.141 m from rank 3's corner.
  const Vec3 p{3.9, 4.7, 1.0};
  REQUIRE(b.owner(p) == 0);
  std::vector<int> near;
  b.ghost_ranks(p, 0.12, near);
  CHECK(near == std::vector<int>{1, 2});
  near.clear();
  b.ghost_ranks(p, 0.15, near);
  CHECK(near == std::vector<int>{1, 2, 3});
}

TEST_CASE("bisection's ghosts cross the periodic faces", "[distributed]") {
  Domain d;
  d.lo = {-0.5, -0.6, -0.5};
  d.hi = {15.5, 9.0, 3.5};
  d.periodic = {true, false, false};
  const Decomposition b(lattice(), d, 8, CutKind::bisection);
  CHECK(counts(b, lattice()) == std::vector<int>(8, 64));
  // Rank 5 holds x >= 12 (to the face at 15.5), y < 4.8: 0.1 m away through
  // the face at x = -0.5.
  const Vec3 p{-0.4, 1.0, 1.0};
  REQUIRE(b.owner(p) == 0);
  std::vector<int> near;
  b.ghost_ranks(p, 0.2, near);
  CHECK(near == std::vector<int>{5});
}

TEST_CASE("a bisection re-cut follows the particles to a new widest axis", "[distributed]") {
  std::vector<Vec3> x = lattice();
  Decomposition b(x, Domain{}, 2, CutKind::bisection);
  REQUIRE(b.planes().front().axis == 0);
  for (Vec3& p : x)
    p.z *= 10; // z now spans 30 m
  b.recut(x);
  CHECK(b.planes().front().axis == 2);
  CHECK(counts(b, x) == std::vector<int>{256, 256});
}

TEST_CASE("the decomposition's parameter names its kinds", "[distributed]") {
  CHECK(cut_kind("slabs") == CutKind::slabs);
  CHECK(cut_kind("bisection") == CutKind::bisection);
  CHECK_THROWS_WITH(cut_kind("cubes"),
                    "distributed: decomposition 'cubes' is neither 'slabs' nor 'bisection'");
}
