// The placement of a specimen's grains (triaxial/specimen_growth.h) under
// its two numberings: the same grains in the same places, numbered largest
// first or along the cell grid.
#include "triaxial/specimen_growth.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <vector>

using namespace cemdem;

namespace {

SpecimenOptions small_specimen(SpecimenOptions::Numbering numbering) {
  SpecimenOptions o;
  o.diameter_over_d50 = 10;
  o.height_over_d50 = 8;
  o.porosity = 0.40;
  o.seed = 5;
  o.numbering = numbering;
  return o;
}

using Grain = std::tuple<double, double, double, double, double>; // x, y, z, r, r_full
std::vector<Grain> grains(const PlacedGrains& g) {
  std::vector<Grain> v;
  for (std::size_t k = 0; k < g.x.size(); ++k)
    v.emplace_back(g.x[k].x, g.x[k].y, g.x[k].z, g.r[k], g.r_full[k]);
  return v;
}

// Mean distance between grains of consecutive ids, in D50.
double mean_step(const PlacedGrains& g, double d50) {
  double s = 0;
  for (std::size_t k = 1; k < g.x.size(); ++k)
    s += std::sqrt(norm2(g.x[k] - g.x[k - 1]));
  return s / static_cast<double>(g.x.size() - 1) / d50;
}

} // namespace

TEST_CASE("grains numbered by position are the grains numbered by size, along the grid",
          "[specimen]") {
  const SpecimenOptions by_size = small_specimen(SpecimenOptions::Numbering::by_size);
  const SpecimenOptions by_position = small_specimen(SpecimenOptions::Numbering::by_position);
  const PlacedGrains a = place_grains(by_size), b = place_grains(by_position);
  REQUIRE(a.x.size() == by_size.particle_count());
  REQUIRE(a.x.size() > 500);
  CHECK(b.scale == a.scale);
  // The same grains, bit for bit, in another order.
  std::vector<Grain> ga = grains(a), gb = grains(b);
  CHECK(ga != gb);
  std::sort(ga.begin(), ga.end());
  std::sort(gb.begin(), gb.end());
  CHECK(ga == gb);
  // By size: largest first. By position: cells of two largest diameters in
  // z, then y, then x order.
  CHECK(std::is_sorted(a.r_full.begin(), a.r_full.end(), std::greater<>()));
  const double cell = 2.0 * 2.0 * *std::max_element(a.r_full.begin(), a.r_full.end());
  auto key = [&](const Vec3& x) {
    return std::array<long, 3>{static_cast<long>(std::floor(x.z / cell)),
                               static_cast<long>(std::floor(x.y / cell)),
                               static_cast<long>(std::floor(x.x / cell))};
  };
  for (std::size_t k = 1; k < b.x.size(); ++k)
    CHECK(key(b.x[k - 1]) <= key(b.x[k]));
  // Consecutive ids: across the specimen (about a third of its 10 D50 on
  // average) by size, within a cell or two (a cell is ~2.3 D50) by position.
  CHECK(mean_step(a, by_size.d50) > 4.0);
  CHECK(mean_step(b, by_size.d50) < 2.5);
}
