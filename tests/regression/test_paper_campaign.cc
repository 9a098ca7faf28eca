// The reference study's campaign at its own scale (label slow, hours of one
// core: scripts/slow runs it) against the stacked-wall references stored in
// cases/reference/paper/: `cemdem gap fidelity` on
// cases/gap/campaign_study_paper.prm, then every run it made compared with
// its reference. Shear runs: q within 3 % of the reference peak and εv within
// 0.05 % (absolute) every 0.25 % of axial strain, as the quick references
// (test_triaxial_quick.cc says why those tolerances); every Vs probe within 2 %
// (the picks' own standard errors are 1-5 %).
//
// CEMDEM_WRITE_REFERENCE=1 writes the references instead of comparing.
// CEMDEM_PAPER_CAMPAIGN=DIR reads a fidelity output directory made beforehand
// (`cemdem gap fidelity ... --output DIR`) instead of running the campaign; its
// runs must come from the same source as the program under test.

#include "curves.h"
#include "run_cemdem.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

using namespace cemdem::testing;
namespace fs = std::filesystem;

namespace {

fs::path source(const std::string& rel) {
  return fs::path(CEMDEM_SOURCE_DIR) / rel;
}

// "shear vs cc=0.025 p=100 kPa" -> "shear_vs_cc2_5", "isotropic vs cc=0.05
// p=100 kPa CBL" -> "isotropic_vs_cc5_CBL".
std::string slug(const nlohmann::json& run) {
  std::string test = run["test"];
  for (char& c : test)
    if (c == ' ')
      c = '_';
  std::ostringstream cc;
  cc << 100 * run["cement_content"].get<double>();
  std::string pct = cc.str();
  for (char& c : pct)
    if (c == '.')
      c = '_';
  const std::string label = run["label"];
  std::string history;
  for (const char* h : {"LBC", "CBL"})
    if (label.size() >= 3 && label.compare(label.size() - 3, 3, h) == 0)
      history = std::string("_") + h;
  return test + "_cc" + pct + history;
}

int shear_stage(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  int stage = -1;
  for (const auto& st : s["stages"])
    if (st["type"] == "shear")
      stage = st["stage"].get<int>();
  return stage;
}

struct Probe {
  int during_shear = 0;
  double p = 0, axial_strain = 0, vs = 0;
};

std::vector<Probe> probes(const fs::path& vs_csv) {
  std::ifstream in(vs_csv);
  std::string line;
  while (std::getline(in, line) && !line.empty() && line[0] == '#')
    continue;
  const auto head = split(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < head.size(); ++k)
    col[head[k]] = k;
  std::vector<Probe> out;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#')
      continue;
    const auto f = split(line);
    if (col.count("frequency")) // a run's vs.csv
      out.push_back({std::stoi(f[col["during_shear"]]), std::stod(f[col["p"]]),
                     std::stod(f[col["axial_strain"]]), std::stod(f[col["vs"]])});
    else // a reference: during_shear,p,axial_strain,vs
      out.push_back({std::stoi(f[0]), std::stod(f[1]), std::stod(f[2]), std::stod(f[3])});
  }
  return out;
}

void write_curve(const fs::path& file, const std::string& name, const Curve& c) {
  std::ofstream o(file);
  o << "# " << name << ": paper-scale stacked-wall reference, written by "
    << "tests/regression/test_paper_campaign.cc\naxial_strain,q,volumetric_strain\n";
  o.precision(10);
  for (std::size_t k = 0; k < c.ea.size(); ++k)
    o << c.ea[k] << ',' << c.q[k] << ',' << c.ev[k] << '\n';
}

void write_probes(const fs::path& file, const std::string& name, const std::vector<Probe>& p) {
  std::ofstream o(file);
  o << "# " << name << ": paper-scale Vs probes, written by "
    << "tests/regression/test_paper_campaign.cc\nduring_shear,p,axial_strain,vs\n";
  o.precision(10);
  for (const Probe& x : p)
    o << x.during_shear << ',' << x.p << ',' << x.axial_strain << ',' << x.vs << '\n';
}

void compare_curve(const std::string& name, const Curve& run, const Curve& ref) {
  REQUIRE(ref.ea.size() == run.ea.size());
  double q_peak = 0;
  for (double v : ref.q)
    q_peak = std::max(q_peak, v);
  for (std::size_t k = 0; k < ref.ea.size(); ++k) {
    INFO(name << " at axial strain " << ref.ea[k]);
    CHECK(std::abs(run.q[k] - ref.q[k]) <= 0.03 * q_peak);
    CHECK(std::abs(run.ev[k] - ref.ev[k]) <= 5e-4);
  }
}

void compare_probes(const std::string& name, const std::vector<Probe>& run,
                    const std::vector<Probe>& ref) {
  REQUIRE(ref.size() == run.size());
  for (std::size_t k = 0; k < ref.size(); ++k) {
    INFO(name << " probe " << k + 1 << " at p = " << ref[k].p << " Pa, axial strain "
              << ref[k].axial_strain);
    CHECK(run[k].during_shear == ref[k].during_shear);
    CHECK(run[k].vs == Approx(ref[k].vs).epsilon(0.02));
  }
}

} // namespace

TEST_CASE("the paper-scale campaign matches its stacked-wall references", "[regression][slow]") {
  fs::path dir;
  if (const char* given = std::getenv("CEMDEM_PAPER_CAMPAIGN")) {
    dir = given;
  } else {
    dir = fs::path(CEMDEM_BUILD_DIR) / "paper-campaign";
    const Outcome f = run_cemdem(
        "gap fidelity --quiet --reference " + source("cases/gap/reference_study_dem.csv").string() +
        " --campaign " + source("cases/gap/campaign_study_paper.prm").string() + " --jobs 2" +
        " --cache " + (fs::path(CEMDEM_BUILD_DIR) / "paper-campaign-cache").string() +
        " --output " + dir.string());
    INFO(f.output);
    REQUIRE(f.status == 0);
  }
  std::ifstream in(dir / "fidelity.json");
  REQUIRE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  const bool write = std::getenv("CEMDEM_WRITE_REFERENCE") != nullptr;
  const fs::path refs = source("cases/reference/paper");
  if (write)
    fs::create_directories(refs);
  // Every run has its references and every reference its run (the paper
  // campaign: the four contents of the shear and the three isotropic series).
  REQUIRE(!j["runs"].empty());
  std::set<std::string> expected, stored;
  for (const auto& run : j["runs"]) {
    expected.insert(slug(run) + "_vs.csv");
    if (run["test"] != "isotropic vs")
      expected.insert(slug(run) + ".csv");
  }
  if (!write) {
    for (const auto& e : fs::directory_iterator(refs))
      stored.insert(e.path().filename().string());
    CHECK(stored == expected);
  }
  for (const auto& run : j["runs"]) {
    const fs::path rd = run["dir"].get<std::string>();
    const std::string name = slug(run);
    INFO(name << ": " << rd.string());
    if (run["test"] != "isotropic vs") {
      const Curve c = sample(rd / "history.csv", shear_stage(rd));
      if (write)
        write_curve(refs / (name + ".csv"), name, c);
      else
        compare_curve(name, c, read_reference(refs / (name + ".csv")));
    }
    const std::vector<Probe> p = probes(rd / "vs.csv");
    if (write)
      write_probes(refs / (name + "_vs.csv"), name, p);
    else
      compare_probes(name, p, probes(refs / (name + "_vs.csv")));
  }
  // The fidelity table of the run, for docs/fidelity.md.
  CHECK(fs::exists(dir / "fidelity.md"));
}
