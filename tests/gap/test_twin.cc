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

// `gap fidelity` on the same campaign and cache: the baseline's runs, a
// verdict per row from its gap, and each row's replicate 0 read back from
// the run it names.
TEST_CASE("gap fidelity: the baseline beside the conditions, one verdict per row",
          "[gap][fidelity]") {
  namespace fs = std::filesystem;
  const fs::path cache = shared_cache("tiny_campaign.prm");
  const fs::path dir = cemdem::testing::scratch_dir("gap-fidelity");
  const cemdem::testing::Outcome f = cemdem::testing::run_cemdem(
      "gap fidelity --quiet --reference " + source("tests/gap/twin_conditions.csv").string() +
      " --campaign " + source("tests/gap/tiny_campaign.prm").string() + " --jobs 2 --cache " +
      cache.string() + " --output " + dir.string());
  INFO(f.output);
  REQUIRE(f.status == 0);
  std::ifstream in(dir / "fidelity.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  REQUIRE(j["rows"].size() == 14);
  for (const auto& r : j["rows"]) {
    INFO(r["id"].get<std::string>());
    const double gap = r["gap_sigma"];
    CHECK(r["verdict"] == (std::abs(gap) <= 2 ? "agrees" : "differs"));
    CHECK(r["replicates"].size() == 3); // tiny_campaign.prm: replicates = 3
  }
  // Two runs (cc 0 and 5 %), replicate 0 of each: the q_peak rows are their
  // summary.json's peak_q (to history.csv's ten digits, which the gap reads).
  REQUIRE(j["runs"].size() == 2);
  for (const auto& run : j["runs"]) {
    std::ifstream s(fs::path(run["dir"].get<std::string>()) / "summary.json");
    const double peak = nlohmann::json::parse(s)["peak_q"];
    const std::string label = run["label"];
    for (const auto& r : j["rows"])
      if (r["observable"] == "q_peak" && r["id"].get<std::string>().rfind(label, 0) == 0)
        CHECK(r["replicates"][0].get<double>() == Approx(peak).epsilon(1e-9));
  }
  CHECK(fs::exists(dir / "fidelity.md"));
  CHECK(fs::exists(dir / "campaign.gp"));
}
