// The blind twins of CI, on the ~640-grain specimen of tiny_campaign.prm
// sheared to 3 % (~50 runs for the shared baseline and responses, four per
// twin). Cement friction has no twin (test_twin_slow.cc says why); the
// compliant membrane's is slow. See twin_support.h.

#include "twin_support.h"

#include <cmath>

using namespace cemdem::testing::twin;

TEST_CASE("blind twin: bond strength scatter", "[gap][twin]") {
  check_single("bond strength scatter", 0.4);
}

TEST_CASE("blind twin: rolling resistance", "[gap][twin]") {
  check_single("rolling resistance", 0.2);
}

TEST_CASE("blind twin: cement contact stiffness", "[gap][twin]") {
  check_single("cement contact stiffness", 0.3);
}

TEST_CASE("blind twin: two effects at once", "[gap][twin]") {
  const nlohmann::json g = diagnose_twin(
      "pair", " --effect 'bond strength scatter=0.4' --effect 'rolling resistance=0.2'");
  INFO(g["diagnosis"]["explanation"].get<std::string>());
  CHECK(g["diagnosis"]["verdict"] == "pair");
  auto m = chosen(g);
  REQUIRE(m.size() == 2);
  REQUIRE(m.count("bond strength scatter"));
  REQUIRE(m.count("rolling resistance"));
  CHECK(std::abs(m["bond strength scatter"] - 0.4) <= 0.2 * 0.4);
  CHECK(std::abs(m["rolling resistance"] - 0.2) <= 0.2 * 0.2);
}

TEST_CASE("blind twin: nothing hidden, nothing found", "[gap][twin]") {
  const nlohmann::json g = diagnose_twin("null", "");
  INFO(g["diagnosis"]["explanation"].get<std::string>());
  const std::string v = g["diagnosis"]["verdict"];
  CHECK((v == "none" || v == "no_gap"));
  CHECK(g["chosen"].empty());
}
