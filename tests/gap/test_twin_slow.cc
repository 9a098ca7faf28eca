// The slow blind twins (ctest label slow; scripts/test -L slow): cement
// friction acts only on contacts whose bond broke, so its fingerprint needs
// the post-peak of a longer shear (tiny_campaign_long.prm: 6 %, the cemented
// condition only). See twin_support.h.

#include "twin_support.h"

using namespace cemdem::testing::twin;

TEST_CASE("blind twin: cement friction", "[gap][twin][slow]") {
  check_single("cement friction", 0.3, "tiny_campaign_long.prm", "twin_conditions_cemented.csv");
}
