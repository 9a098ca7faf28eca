// The program's OpenMP wait policy (apps/openmp_wait.h): passive when the
// user sets none, the user's own otherwise. libgomp's verbose display of its
// settings, printed when it starts, shows what the process running main() has.

#include "run_cemdem.h"

#include <catch2/catch.hpp>

#include <algorithm>

using cemdem::testing::run_cemdem;

namespace {
// The spin count of the last libgomp to start (the re-executed program when
// there was a re-exec), and how many started.
std::pair<std::string, long> spin_count(const std::string& env) {
  const auto r = run_cemdem("print-parameters", env + " OMP_DISPLAY_ENV=verbose");
  REQUIRE(r.status == 0);
  const std::string key = "GOMP_SPINCOUNT = '";
  const auto at = r.output.rfind(key);
  REQUIRE(at != std::string::npos);
  const auto from = at + key.size();
  std::size_t starts = 0;
  for (auto p = r.output.find("DISPLAY ENVIRONMENT BEGIN"); p != std::string::npos;
       p = r.output.find("DISPLAY ENVIRONMENT BEGIN", p + 1))
    ++starts;
  return {r.output.substr(from, r.output.find('\'', from) - from), static_cast<long>(starts)};
}
} // namespace

TEST_CASE("with no wait policy set the program runs passive", "[cli][threads]") {
  const auto [spin, starts] = spin_count("env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT");
  CHECK(spin == "0");
  CHECK(starts == 2); // the first start, then the re-executed one
}

TEST_CASE("a wait policy or spin count the user sets is kept", "[cli][threads]") {
  {
    const auto [spin, starts] = spin_count("env -u GOMP_SPINCOUNT OMP_WAIT_POLICY=active");
    CHECK(spin == "30000000000"); // libgomp's "active": 5 minutes of spinning
    CHECK(starts == 1);
  }
  {
    const auto [spin, starts] = spin_count("env -u OMP_WAIT_POLICY GOMP_SPINCOUNT=1234");
    CHECK(spin == "1234");
    CHECK(starts == 1);
  }
}
