// The slow blind twins (ctest label slow; scripts/test -L slow): cement
// friction acts only on contacts whose bond broke, so its fingerprint needs
// the post-peak of a longer shear (tiny_campaign_long.prm: 6 %, the cemented
// condition only). See twin_support.h.

#include "twin_support.h"

#include <cmath>

using namespace cemdem::testing::twin;

// Even so its fingerprint is weak on this specimen: at Δμ = 0.3 the twin's
// gap is χ² ≈ 9.5 on 9 rows, below what the verdict calls a gap (no_gap).
// What must hold is that no other effect is named, and that the effect with
// the most evidence is cement friction at its magnitude within ±20 %.
TEST_CASE("blind twin: cement friction", "[gap][twin][slow]") {
  const nlohmann::json g = diagnose_twin("cement-friction", " --effect 'cement friction=0.3'",
                                         "tiny_campaign_long.prm", "twin_conditions_cemented.csv");
  INFO(g["diagnosis"]["explanation"].get<std::string>());
  const std::string verdict = g["diagnosis"]["verdict"];
  CHECK((verdict == "effect" || verdict == "no_gap"));
  const nlohmann::json* best = nullptr;
  for (const auto& f : g["diagnosis"]["ranked"])
    if (f["magnitudes"].size() == 1) {
      best = &f;
      break;
    }
  REQUIRE(best != nullptr);
  CHECK((*best)["magnitudes"][0]["effect"] == "cement friction");
  const double m = (*best)["magnitudes"][0]["value"];
  CHECK(std::abs(m - 0.3) <= 0.2 * 0.3);
  if (verdict == "effect")
    CHECK(chosen(g).count("cement friction") == 1);
}
