// The slow blind twin (ctest label slow; scripts/test -L slow) of the
// compliant membrane, on the quick specimen of quick_campaign.prm (its FE
// sleeve needs this size) with all five candidate effects. See
// twin_support.h.
//
// Cement friction has no blind twin: it acts only on contacts whose bond
// broke, and on these observables its whole fingerprint at the top of its
// prior (Δμ = 0.5, cc 5 %, 6 % shear) is about 2σ of the specimens' scatter:
// a twin at Δμ = 0.3 is a "no gap" (bench/RESULTS.md, session 15).

#include "twin_support.h"

using namespace cemdem::testing::twin;

TEST_CASE("blind twin: compliant membrane", "[gap][twin][slow]") {
  const nlohmann::json g =
      diagnose_twin("compliant-membrane", " --effect 'compliant membrane=1'", "quick_campaign.prm",
                    "twin_conditions.csv", kAllCandidates);
  INFO(g["diagnosis"]["explanation"].get<std::string>());
  CHECK(g["diagnosis"]["verdict"] == "effect");
  const auto m = chosen(g);
  REQUIRE(m.size() == 1);
  REQUIRE(m.count("compliant membrane") == 1);
  CHECK(m.at("compliant membrane") == 1.0);
}
