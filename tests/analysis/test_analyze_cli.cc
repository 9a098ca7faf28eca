// `cemdem analyze` as a user runs it, on a tiny run written here: an FCC
// block of bonded grains pressed by 1e-4 of a diameter, snapshots at the end
// of consolidation and at 1 % axial strain (with bonds broken by hand), and a
// shear-wave probe snapshot displaced by a simple shear. Outputs must exist
// and parse, carry the known values (R = I/3 for an FCC block, the broken
// fractions set, the imposed shear strain) and bad input must be refused
// before anything is written.

#include "dem/bond_installation.h"
#include "dem/bonded_law.h"
#include "dem/simulation.h"
#include "snapshot/snapshots.h"
#include "tests/analysis/lattice.h"
#include "tests/cli/run_cemdem.h"
#include "tests/dem/support.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace cemdem;
using cemdem::testing::run_cemdem;
using cemdem::testing::scratch_dir;

namespace {

constexpr double gamma_xz = 2e-6; // imposed simple shear u_x = gamma z of the probe

struct TinyRun {
  std::size_t bonds = 0, broken_normal = 0, broken_shear = 0;
};

// Writes DIR/snapshots.h5 as a triaxial run would (attributes stage_type,
// axial_strain), with a probe snapshot when `probe`.
TinyRun write_tiny_run(const fs::path& dir, bool probe) {
  fs::create_directories(dir);
  Simulation sim;
  const Material m = test::table1(0.31);
  const auto mat = sim.materials.add(m);
  auto law = std::make_unique<BondedHertzMindlinLaw>();
  BondedHertzMindlinLaw* bonded = law.get();
  sim.set_pair_interaction(std::move(law));
  const double r = 0.5e-3;
  const SnapshotParticles lattice = test::fcc(r, 4);
  for (std::size_t k = 0; k < lattice.size(); ++k)
    sim.particles.add(lattice.id[k], (1 - 1e-4) * lattice.position[k], r, m.density, mat);
  sim.neighbor_search().set_skin(0.1 * r);
  BondInstallationOptions o;
  o.radius_mode = BondInstallationOptions::Radius::absolute;
  o.radius = 0.5 * r;
  o.kn = stiffness_per_area(5e8, o.radius);
  o.ks = stiffness_per_area(1e9, o.radius);
  o.gap_tolerance = 1e-6;
  install_bonds(sim, o);
  sim.set_time_step(1e-9);
  sim.initialise();

  TinyRun t;
  SnapshotFile f(dir / "snapshots.h5");
  f.write("specimen", sim, {{"stage_type", "specimen"}, {"axial_strain", 0.0}});
  f.write("end of stage 1 (consolidate)", sim,
          {{"stage_type", "consolidate"}, {"axial_strain", 0.004}});
  auto& bonds = bonded->bonds();
  t.bonds = bonds.size();
  std::vector<BondFailureEvent> events;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    BondFailureEvent e;
    e.mode = k % 5 == 0 ? BondState::broken_shear : BondState::broken_normal;
    if (k % 5 != 0 && k % 7 != 0)
      continue;
    bonds[k].state = e.mode;
    ++(e.mode == BondState::broken_shear ? t.broken_shear : t.broken_normal);
    e.loading = 0.002 + 0.008 * static_cast<double>(events.size()) / bonds.size();
    e.bond = static_cast<std::uint32_t>(k);
    events.push_back(e);
  }
  write_bond_events_csv(dir / "bond_events.csv", events);
  f.write("stage 2 (shear), axial strain 1.00 %", sim,
          {{"stage_type", "shear"}, {"axial_strain", 0.0100}});
  if (probe) {
    for (std::size_t k = 0; k < sim.particles.size(); ++k)
      sim.particles.x[k].x += gamma_xz * sim.particles.x[k].z;
    f.write("probe 0, 1 ms", sim, {{"probe", {{"id", 0}, {"time", 1e-3}, {"reference", 2}}}});
  }
  f.close();
  return t;
}

// Rows of a CSV file (blank lines skipped), each split at commas.
std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty())
      continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string c;
    while (std::getline(s, c, ','))
      cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  REQUIRE(it != header.end());
  return static_cast<std::size_t>(it - header.begin());
}

bool have_gnuplot() {
  return std::system("command -v gnuplot > /dev/null 2>&1") == 0;
}

} // namespace

TEST_CASE("cemdem analyze writes every output of a tiny run", "[cli][analysis]") {
  const fs::path dir = scratch_dir("analyze-run");
  const TinyRun t = write_tiny_run(dir, true);
  const auto r = run_cemdem("analyze " + dir.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  const fs::path out = dir / "analysis";

  // One row per state snapshot (the probe is not one), strains from the start of shear.
  const auto evo = read_csv(out / "evolution.csv");
  REQUIRE(evo.size() == 4);
  const auto& h = evo[0];
  CHECK(evo[1][column(h, "axial_strain")].empty()); // the specimen, before consolidation
  CHECK(std::stod(evo[2][column(h, "axial_strain")]) == 0.0);
  CHECK(std::stod(evo[3][column(h, "axial_strain")]) == 0.01);
  // An FCC block has cubic symmetry: R = I/3, its eigenvalue ratios are 1.
  for (std::size_t k = 1; k < evo.size(); ++k) {
    CHECK(std::stod(evo[k][column(h, "R_z_over_x")]) == Approx(1.0).epsilon(1e-9));
    CHECK(std::stod(evo[k][column(h, "R_anisotropy")]) == Approx(0.0).margin(1e-9));
  }
  const double nb = static_cast<double>(t.bonds);
  REQUIRE(t.bonds > 0);
  CHECK(std::stod(evo[3][column(h, "bonds")]) == nb);
  CHECK(std::stod(evo[3][column(h, "broken_shear_fraction")]) ==
        Approx(static_cast<double>(t.broken_shear) / nb));
  CHECK(std::stod(evo[3][column(h, "broken_normal_fraction")]) ==
        Approx(static_cast<double>(t.broken_normal) / nb));
  CHECK(std::stod(evo[2][column(h, "broken_shear_fraction")]) == 0.0);

  const fs::path s2 = out / "snapshot_000002";
  nlohmann::json fab;
  std::ifstream(s2 / "fabric.json") >> fab;
  const auto ev = fab["contact_orientation"]["eigenvalues"];
  CHECK(ev[0].get<double>() + ev[1].get<double>() + ev[2].get<double>() ==
        Approx(1.0).epsilon(1e-12));
  for (const char* f :
       {"spherical_histogram.csv", "force_histogram.csv", "local_map.csv", "breakage_map.csv"}) {
    INFO(f);
    CHECK(read_csv(s2 / f).size() > 1);
  }
  const auto map = read_csv(s2 / "local_map.csv");
  CHECK(map.size() - 1 == Approx(600).epsilon(0.15));
  const auto rose = read_csv(s2 / "spherical_histogram.csv");
  CHECK(rose.size() - 1 == 200);
  for (const char* f : {"rose_orientation.vtp", "rose_normal_force.vtp", "rose_shear_force.vtp",
                        "force_chains.vtp", "local_map.vtp", "breakage_map.vtp"}) {
    INFO(f);
    std::ifstream in(s2 / f);
    std::stringstream text;
    text << in.rdbuf();
    CHECK(text.str().find("</VTKFile>") != std::string::npos);
  }
  if (have_gnuplot()) {
    for (const char* f : {"spherical_histograms.png", "force_histogram.png", "force_chains.png",
                          "porosity_map.png", "coordination_map.png", "breakage_map.png"}) {
      INFO(f);
      CHECK(fs::file_size(s2 / f) > 1000);
    }
    for (const char* f : {"eigenvalue_ratios.png", "anisotropy.png", "broken_bonds.png",
                          "mesoscale.png", "normal_force.png"}) {
      INFO(f);
      CHECK(fs::file_size(out / f) > 1000);
    }
  }
  CHECK(fs::exists(out / "summary.md"));

  // The failures of bond_events.csv, counted: the same fractions at the end.
  const auto hist = read_csv(out / "breakage_history.csv");
  REQUIRE(hist.size() == t.broken_normal + t.broken_shear + 1);
  CHECK(std::stod(hist.back()[column(hist[0], "broken_shear_fraction")]) ==
        Approx(static_cast<double>(t.broken_shear) / nb));
  CHECK(std::stod(hist.back()[column(hist[0], "broken_normal_fraction")]) ==
        Approx(static_cast<double>(t.broken_normal) / nb));
  if (have_gnuplot())
    CHECK(fs::file_size(out / "breakage_history.png") > 1000);

  // The probe: a simple shear u_x = gamma z has e_xz = gamma / 2 everywhere.
  const auto idx = read_csv(out / "wave_field" / "index.csv");
  REQUIRE(idx.size() == 2);
  const auto strain = read_csv(out / "wave_field" / "probe_0" / "snapshot_000003" / "strain.csv");
  REQUIRE(strain.size() > 50);
  const std::size_t e = column(strain[0], "shear_strain_xz");
  for (std::size_t k = 1; k < strain.size(); ++k)
    CHECK(std::stod(strain[k][e]) == Approx(0.5 * gamma_xz).epsilon(1e-6));
}

TEST_CASE("cemdem analyze --at-strain picks the nearest snapshots", "[cli][analysis]") {
  const fs::path dir = scratch_dir("analyze-at-strain");
  write_tiny_run(dir, false);
  const fs::path out = dir / "elsewhere";
  const auto r = run_cemdem("analyze " + dir.string() + " --at-strain 0,1.2% -o " + out.string());
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("recorded no shear-wave probe") != std::string::npos);
  CHECK(r.output.find("snapshot 000001") != std::string::npos);
  CHECK(r.output.find("snapshot 000002") != std::string::npos);
  const auto evo = read_csv(out / "evolution.csv");
  REQUIRE(evo.size() == 3);
  CHECK(evo[1][column(evo[0], "snapshot")] == "000001");
  CHECK(evo[2][column(evo[0], "snapshot")] == "000002");
  CHECK_FALSE(fs::exists(out / "snapshot_000000"));
  CHECK_FALSE(fs::exists(out / "wave_field"));
}

TEST_CASE("cemdem analyze refuses bad input with one line and writes nothing", "[cli][analysis]") {
  const fs::path empty = scratch_dir("analyze-empty");
  fs::create_directories(empty);
  const fs::path run = scratch_dir("analyze-bad-list");
  write_tiny_run(run, false);
  const fs::path torn = scratch_dir("analyze-bad-events");
  write_tiny_run(torn, false);
  { std::ofstream(torn / "bond_events.csv", std::ios::app) << "1,2,3\n"; }
  struct Case {
    std::string args, says;
    fs::path out;
  };
  const Case cases[] = {
      {"/nonexistent/run", "/nonexistent/run", "/nonexistent/run/analysis"},
      {empty.string(), "snapshots.h5", empty / "analysis"},
      {run.string() + " --at-strain 1,x%", "'x%'", run / "analysis"},
      {run.string() + " --at-strain 0.01,,", "''", run / "analysis"},
      {torn.string(), "bond_events.csv:", torn / "analysis"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const auto r = run_cemdem("analyze " + c.args);
    INFO(r.output);
    CHECK(r.status != 0);
    CHECK(r.output.find(c.says) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(c.out));
  }
}
