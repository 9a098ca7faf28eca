// The example cases, run through the program, against their closed-form answers.

#include "run_cemdem.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

using cemdem::testing::run_cemdem;
using cemdem::testing::scratch_dir;

namespace {
nlohmann::json run_example(const std::string& name) {
  const auto out = scratch_dir("example-" + name);
  const auto prm = std::filesystem::path(CEMDEM_SOURCE_DIR) / "cases/examples" / (name + ".prm");
  const auto r = run_cemdem("run " + prm.string() + " -q -o " + out.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  REQUIRE(std::filesystem::exists(out / "history.csv"));
  REQUIRE(std::filesystem::exists(out / "vtk/particles.pvd"));
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in);
}
} // namespace

// Two ctest runs at once (two build trees) shared fixed /tmp/cemdem-test-*
// directories: each test case now writes under its own directory in the build
// tree (tests/catch_main.cc), and so do the programs it runs.
TEST_CASE("a test case writes in a scratch directory of its own", "[cli]") {
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path();
  CHECK(tmp.filename() == "a_test_case_writes_in_a_scratch_directory_of_its_own");
  CHECK(tmp.parent_path().filename() == "test-scratch");
  CHECK(fs::is_directory(tmp));
  const fs::path out = scratch_dir("scratch");
  CHECK(out.parent_path() == tmp);
  const auto r = run_cemdem(
      "run " + (fs::path(CEMDEM_SOURCE_DIR) / "cases/examples/two_sphere_impact.prm").string() +
      " -q -o " + out.string());
  CHECK(r.status == 0);
  CHECK(fs::exists(out / "summary.json"));
}

TEST_CASE("two-sphere head-on impact, undamped: the spheres part at their approach speed",
          "[cli][examples]") {
  const auto s = run_example("two_sphere_impact");
  const double v0 = s["tracked"]["0"]["velocity"][0].get<double>();
  const double v1 = s["tracked"]["1"]["velocity"][0].get<double>();
  // Restitution 1 for an elastic Hertz contact; they approached at 0.5 m/s each.
  CHECK(v0 == Approx(-0.5).epsilon(1e-3));
  CHECK(v1 == Approx(0.5).epsilon(1e-3));
  CHECK(std::abs(s["energy"]["energy_error"].get<double>()) < 1e-4 * 2.775);
}

TEST_CASE("two-sphere head-on impact, linear spring-dashpot that never pulls: Schwager and "
          "Poeschel's rebound",
          "[cli][examples]") {
  const auto s = run_example("two_sphere_impact_linear");
  // The case's constants: k_n = 1e6 N/m, e = 0.5, two spheres of R = 0.1 m, 2650 kg/m^3.
  const double m_eff = 0.5 * 2650 * 4.0 / 3.0 * std::numbers::pi * 1e-3, e = 0.5;
  const double zeta =
      -std::log(e) / std::sqrt(std::numbers::pi * std::numbers::pi + std::log(e) * std::log(e));
  const double s1 = std::sqrt(1 - zeta * zeta);
  // The force k δ + c δ' vanishes at the phase θ* of ω_d t; the speed there
  // is v0 exp(-ζ θ* / sqrt(1 - ζ²)).
  const double theta = std::atan2(2 * zeta * s1, 2 * zeta * zeta - 1);
  const double v_rel = std::exp(-zeta * theta / s1);
  INFO("m* = " << m_eff << " kg, rebound " << v_rel << " (e = " << e << ")");
  CHECK(s["tracked"]["1"]["velocity"][0].get<double>() == Approx(0.5 * v_rel).epsilon(1e-3));
  CHECK(s["tracked"]["0"]["velocity"][0].get<double>() == Approx(-0.5 * v_rel).epsilon(1e-3));
  CHECK(s["energy"]["dissipated_damping"].get<double>() > 0);
}

TEST_CASE("oblique impact on a wall in gross sliding: Walton's impulse relations",
          "[cli][examples]") {
  const auto s = run_example("oblique_wall_impact");
  const double mu = 0.3, vt0 = 2.0, vn0 = 0.5, r = 0.1;
  const auto& v = s["tracked"]["0"]["velocity"];
  const auto& w = s["tracked"]["0"]["angular_velocity"];
  const double e = v[2].get<double>() / vn0;
  REQUIRE(e > 0.3);
  REQUIRE(e < 1.0);
  // Delta v_t = -mu (1 + e) v_n; R Delta omega = (5/2) mu (1 + e) v_n for a solid sphere.
  CHECK(v[0].get<double>() - vt0 == Approx(-mu * (1 + e) * vn0).epsilon(0.01));
  CHECK(r * w[1].get<double>() == Approx(2.5 * mu * (1 + e) * vn0).epsilon(0.01));
}
