// Bending benchmark, fast version: the pinched cylinder (see pinched.h) on the
// full-cylinder meshes 64 x 32 and 128 x 64 (octants of 16 x 8 and 32 x 16).
// The rotation-free bending converges to the reference from above (the
// discrete shell is slightly too flexible); we assert convergence towards the
// reference at least at first order. The 3 % check on the finest mesh
// (256 x 128) is in test_slow.cc (label slow).
#include "pinched.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

using namespace cemdem::membrane::testing;

TEST_CASE("pinched cylinder converges towards 1.8248e-5", "[membrane][bending]") {
  const double r16 = pinched_cylinder_ratio(64, 32);
  const double r32 = pinched_cylinder_ratio(128, 64);
  const double order = std::log2(std::abs(r16 - 1) / std::abs(r32 - 1));
  std::cout << "pinched cylinder w/w_ref: 64x32 " << r16 << ", 128x64 " << r32
            << ", observed order " << order << std::endl;
  CHECK(std::abs(r32 - 1) < std::abs(r16 - 1));
  CHECK(order > 1.0);
}
