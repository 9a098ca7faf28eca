// Blind twins (issue 23): reference data made by the model with effects
// hidden in it (on specimens the diagnosis never sees) and noise on top; the
// diagnosis, given only that file and the candidate effects, must rank the
// hidden effect first and recover its magnitude within ±20 %, name both of a
// pair, and answer "none" (or "no gap") when nothing is hidden.
//
// Every case shares one run cache, so the baseline and the response runs are
// made once (~40 runs of the ~640-grain specimen of tiny_campaign.prm); each
// twin adds its own four.

#include "../cli/run_cemdem.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace cemdem::testing;
namespace fs = std::filesystem;

namespace {

const std::string kCandidates =
    "cement contact stiffness,cement friction,rolling resistance,bond strength scatter";

fs::path source(const std::string& rel) {
  return fs::path(CEMDEM_SOURCE_DIR) / rel;
}

fs::path cache() {
  return fs::temp_directory_path() / "cemdem-test-gap-cache";
}

nlohmann::json diagnose_twin(const std::string& name, const std::string& effects) {
  const fs::path dir = scratch_dir("gap-twin-" + name);
  fs::create_directories(dir);
  const std::string campaign = source("tests/gap/tiny_campaign.prm").string();
  const Outcome twin = run_cemdem(
      "gap twin --quiet --campaign " + campaign + " --conditions " +
      source("tests/gap/twin_conditions.csv").string() + effects +
      " --noise 0.02 --seed 7 --replicates 4 --jobs 2 --cache " + cache().string() +
      " --output " + (dir / "twin.csv").string());
  INFO(twin.output);
  REQUIRE(twin.status == 0);
  const Outcome d = run_cemdem("gap diagnose --quiet --reference " + (dir / "twin.csv").string() +
                               " --campaign " + campaign + " --effects '" + kCandidates +
                               "' --jobs 2 --cache " + cache().string() + " --output " +
                               (dir / "diagnosis").string());
  INFO(d.output);
  REQUIRE(d.status == 0);
  std::ifstream in(dir / "diagnosis" / "gap.json");
  return nlohmann::json::parse(in);
}

// The best non-null fit of the diagnosis.
const nlohmann::json& best(const nlohmann::json& g) {
  for (const auto& f : g["diagnosis"]["ranked"])
    if (!f["magnitudes"].empty())
      return f;
  FAIL("no fit with an effect");
  return g;
}

void check_single(const std::string& effect, double truth) {
  const nlohmann::json g =
      diagnose_twin(effect.substr(0, effect.find(' ')), " --effect '" + effect + "=" +
                                                            std::to_string(truth) + "'");
  INFO(g["diagnosis"]["explanation"].get<std::string>());
  const auto& f = best(g);
  REQUIRE(f["magnitudes"].size() == 1);
  CHECK(f["magnitudes"][0]["effect"] == effect);
  const double m = f["magnitudes"][0]["value"];
  CHECK(std::abs(m - truth) <= 0.2 * truth);
  CHECK(g["diagnosis"]["verdict"] != "none");
  CHECK(g["diagnosis"]["verdict"] != "no_gap");
}

} // namespace

TEST_CASE("blind twin: bond strength scatter", "[gap][twin]") {
  check_single("bond strength scatter", 0.4);
}

TEST_CASE("blind twin: cement friction", "[gap][twin]") {
  check_single("cement friction", 0.25);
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
  const auto& f = best(g);
  REQUIRE(f["magnitudes"].size() == 2);
  std::map<std::string, double> m;
  for (const auto& x : f["magnitudes"])
    m[x["effect"]] = x["value"];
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
