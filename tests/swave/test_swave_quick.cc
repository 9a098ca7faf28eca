// Regression (label `regression`): the quick isotropic shear-wave series
// through the program (issue 7, paper §5, Fig. 7, Table 2).
//
//  - uncemented, 100-1200 kPa: Vs = α (σ/1 kPa)^β (start-to-start). Hertzian
//    contacts give β = 1/6 at constant fabric (the paper's fits are "around
//    1/6"); this packing gains contacts as it is compressed, and the
//    effective-medium theory of Hertz–Mindlin packings (Walton 1987; Digby
//    1981: G ∝ [(CN (1-φ))² p]^(1/3), so Vs = sqrt(G/ρ(1-φ)) ∝ CN^(1/3)
//    (1-φ)^(-1/6) p^(1/6)) gives, with the run's own coordination numbers and
//    porosities at the lowest and highest stress,
//      β_EMT = 1/6 + [ln(CN_n/CN_1)/3 - ln((1-φ_n)/(1-φ_1))/6] / ln(p_n/p_1).
//    β must lie within 0.03 of β_EMT (and above 0.14). The band
//    0.14-0.20 assumed a constant fabric: on this specimen β_EMT is ~0.19 and
//    the measured β ~0.21;
//  - LBC at 100 and 200 kPa: Vs rises with cement content, 0 < 1 < 2.5 < 5 %
//    (LBC cements the very specimen that was probed uncemented, so the bonds
//    are the only difference);
//  - the probe is elastic: doubling the source amplitude changes Vs by < 1 %.
// Each run on one thread; about two minutes in all.

#include "run_cemdem.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

using cemdem::testing::run_cemdem;
using cemdem::testing::scratch_dir;

namespace {

const std::string kCases = std::string(CEMDEM_SOURCE_DIR) + "/cases/swave/quick/";

// Where the run of case `name` writes (scratch_dir, without clearing it).
std::filesystem::path out_dir(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("cemdem-test-swave-" + name);
}

struct Probe {
  double p, vs;
};

// Runs a case (cached by name) and returns its isotropic probes from vs.csv.
const std::vector<Probe>& probes(const std::string& name, const std::string& file,
                                 const std::string& extra = "") {
  static std::map<std::string, std::vector<Probe>> cache;
  if (auto it = cache.find(name); it != cache.end())
    return it->second;
  const auto dir = scratch_dir("swave-" + name);
  const auto r =
      run_cemdem("run " + kCases + file + " -q --threads 1 -o " + dir.string() + " " + extra);
  INFO(r.output);
  REQUIRE(r.status == 0);
  std::ifstream in(dir / "vs.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::size_t> col;
  {
    std::stringstream ss(line);
    std::string x;
    for (std::size_t k = 0; std::getline(ss, x, ','); ++k)
      col[x] = k;
  }
  std::vector<Probe> out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ','))
      f.push_back(x);
    out.push_back({std::stod(f[col.at("p")]), std::stod(f[col.at("vs_start_to_start")])});
  }
  return cache[name] = out;
}

// The first two stresses (100, 200 kPa) only.
const std::string kTwoStresses = "--set 'Triaxial/Stages/number of stages=4'";

// Coordination number, porosity and p at the end of each consolidate stage.
struct Consolidated {
  double p, cn, porosity;
};
std::vector<Consolidated> consolidated(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  const auto s = nlohmann::json::parse(in);
  std::ifstream h(dir / "history.csv");
  std::string line;
  std::getline(h, line);
  std::map<std::string, std::size_t> col;
  {
    std::stringstream ss(line);
    std::string x;
    for (std::size_t k = 0; std::getline(ss, x, ','); ++k)
      col[x] = k;
  }
  std::map<int, std::vector<std::string>> last; // last row of each stage
  while (std::getline(h, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ','))
      f.push_back(x);
    last[std::stoi(f[col.at("stage")])] = f;
  }
  std::vector<Consolidated> out;
  for (const auto& st : s["stages"])
    if (st["type"] == "consolidate") {
      const auto& f = last.at(st["stage"].get<int>());
      out.push_back({std::stod(f[col.at("p")]), std::stod(f[col.at("coordination_number")]),
                     std::stod(f[col.at("porosity")])});
    }
  return out;
}

} // namespace

// One ctest test: the sections share the runs of the cases (each is run once
// per process), and two processes must not write one run directory at once.
TEST_CASE("Quick shear-wave series", "[swave][regression]") {
  SECTION("Quick uncemented series: Vs ~ sigma^beta, beta from Hertz and the fabric") {
    const auto& pr = probes("lbc_cc0", "isotropic_lbc_cc0.prm");
    REQUIRE(pr.size() == 5);
    const auto dir = out_dir("lbc_cc0");
    const auto c = consolidated(dir);
    REQUIRE(c.size() == 5);
    const double beta_emt =
        1.0 / 6.0 + (std::log(c.back().cn / c.front().cn) / 3.0 -
                     std::log((1 - c.back().porosity) / (1 - c.front().porosity)) / 6.0) /
                        std::log(c.back().p / c.front().p);
    std::ifstream in(dir / "summary.json");
    const auto s = nlohmann::json::parse(in);
    bool found = false;
    for (const auto& f : s["swave"]["fits"])
      if (f["history"] == "uncemented" && f["method"] == "start-to-start") {
        found = true;
        INFO("alpha = " << f["alpha"] << " m/s, beta = " << f["beta"] << " +- " << f["beta_std"]
                        << "; effective-medium beta " << beta_emt << " (CN " << c.front().cn
                        << " -> " << c.back().cn << ")");
        CHECK(f["beta"].get<double>() >= 0.14);
        CHECK(std::abs(f["beta"].get<double>() - beta_emt) < 0.03);
        CHECK(f["points"] == 5);
      }
    CHECK(found);
    for (std::size_t k = 1; k < pr.size(); ++k)
      CHECK(pr[k].vs > pr[k - 1].vs);
  }
  SECTION("Quick LBC: Vs rises with cement content") {
    const auto& c0 = probes("lbc_cc0", "isotropic_lbc_cc0.prm");
    const auto& c1 = probes("lbc_cc1-2", "isotropic_lbc_cc1.prm", kTwoStresses);
    const auto& c25 = probes("lbc_cc2_5-2", "isotropic_lbc_cc2_5.prm", kTwoStresses);
    const auto& c5 = probes("lbc_cc5-2", "isotropic_lbc_cc5.prm", kTwoStresses);
    REQUIRE(c1.size() == 2);
    REQUIRE(c25.size() == 2);
    REQUIRE(c5.size() == 2);
    for (std::size_t k = 0; k < 2; ++k) {
      INFO("p = " << c0[k].p << " Pa: Vs = " << c0[k].vs << ", " << c1[k].vs << ", " << c25[k].vs
                  << ", " << c5[k].vs << " m/s at 0, 1, 2.5, 5 %");
      CHECK(c0[k].p == Approx(c5[k].p).epsilon(1e-12)); // the same uncemented path
      CHECK(c1[k].vs > c0[k].vs);
      CHECK(c25[k].vs > c1[k].vs);
      CHECK(c5[k].vs > c25[k].vs);
    }
  }
  SECTION("Quick uncemented: doubling the source amplitude changes Vs by < 1 %") {
    const auto& a1 = probes("lbc_cc0", "isotropic_lbc_cc0.prm");
    const auto& a2 = probes("lbc_cc0-amp2", "isotropic_lbc_cc0.prm",
                            kTwoStresses + " --set 'Triaxial/Shear wave probe/amplitude=0.01'");
    REQUIRE(a2.size() == 2);
    for (std::size_t k = 0; k < 2; ++k) {
      INFO("p = " << a1[k].p << " Pa: Vs = " << a1[k].vs << " m/s, doubled amplitude " << a2[k].vs);
      CHECK(std::abs(a2[k].vs - a1[k].vs) < 0.01 * a1[k].vs);
    }
  }
}
