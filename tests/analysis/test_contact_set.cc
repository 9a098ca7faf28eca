// The contacts the analysis counts: touching pairs, plus intact bonds across
// a gap (as PFC counts them), never a broken bond, never a pair twice.

#include "analysis/contact_set.h"
#include "dem/parallel_bond.h"

#include <catch2/catch.hpp>

using namespace cemdem;
using namespace cemdem::analysis;

TEST_CASE("bonded gaps are contacts with the bond's force", "[analysis][contacts]") {
  // Grains 1-2 touch (bonded, bond 0); 2-3 are apart with an intact bond
  // in tension (bond 1); 3-4 apart, bond broken (bond 2).
  Snapshot s;
  s.info.name = "000000";
  auto& p = s.particles;
  const double r = 0.1;
  for (GlobalId id = 1; id <= 4; ++id) {
    p.id.push_back(id);
    p.radius.push_back(r);
  }
  p.position = {{0, 0, 0}, {0, 0, 0.199}, {0.203, 0, 0.199}, {0.203, 0.205, 0.199}};
  auto& c = s.contacts;
  c.i = {1};
  c.j = {2};
  c.normal = {{0, 0, 1}};
  c.normal_force = {12.0};
  c.shear_force = {{3, 4, 0}};
  c.bond = {0};
  s.has_bonds = true;
  auto& b = s.bonds;
  b.gid_a = {1, 2, 3};
  b.gid_b = {2, 3, 4};
  b.state = {0, 0, static_cast<std::uint8_t>(BondState::broken_shear)};
  b.force = {{0, 0, 12}, {-5, 0, 2}, {0, -1, 0}};
  b.radius = {0.05, 0.05, 0.05};
  const ContactSet set = contact_set(s);
  REQUIRE(set.size() == 2);
  CHECK(set.touching == 1);
  CHECK(set.bonded_gaps() == 1);
  CHECK(set.normal_force[0] == 12.0);
  CHECK(set.shear_force[0] == 5.0);
  CHECK(set.i[1] == 1);
  CHECK(set.j[1] == 2);
  CHECK(set.normal[1].x == 1.0);
  CHECK(set.normal_force[1] == -5.0); // tension
  CHECK(set.shear_force[1] == 2.0);
  const auto n = contact_counts(set, p.size());
  CHECK(n == std::vector<int>{1, 2, 1, 0});
}
