// A shear paused for shear-wave probes resumes from the exact pre-probe state:
// the run with probes at 0 and 0.1 % axial strain ends in the same state, to
// the bit, as the same run without them. And the probes' snapshots
// carry the attributes the analysis reads (probe.id, probe.time,
// probe.reference pointing at the probe's start snapshot).

#include "run_cemdem.h"

#include "snapshot/snapshots.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>

using namespace cemdem;
using cemdem::testing::run_cemdem;
using cemdem::testing::scratch_dir;

namespace {

const std::string kCase = std::string(CEMDEM_SOURCE_DIR) + "/tests/swave/tiny_shear.prm";

std::string history_rows(const std::filesystem::path& dir) {
  std::ifstream in(dir / "history.csv");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

TEST_CASE("A shear resumes exactly after shear-wave probes", "[swave][resume]") {
  const auto with = scratch_dir("swave-resume-with");
  const auto without = scratch_dir("swave-resume-without");
  const auto a = run_cemdem("run " + kCase + " -q --threads 1 -o " + with.string());
  REQUIRE(a.status == 0);
  const auto b = run_cemdem("run " + kCase + " -q --threads 1 -o " + without.string() +
                            " --set 'Triaxial/Stages/Stage 3/probe at axial strains='");
  REQUIRE(b.status == 0);

  // The probes ran and measured something.
  REQUIRE(std::filesystem::exists(with / "vs.csv"));
  REQUIRE_FALSE(std::filesystem::exists(without / "vs.csv"));

  // Every history row (stresses, strains, energies, bond counts) is the same.
  CHECK(history_rows(with) == history_rows(without));

  const auto la = list_snapshots(with / "snapshots.h5");
  const auto lb = list_snapshots(without / "snapshots.h5");
  REQUIRE(la.back().label == lb.back().label);
  const Snapshot sa = read_snapshot(with / "snapshots.h5", la.back().index);
  const Snapshot sb = read_snapshot(without / "snapshots.h5", lb.back().index);
  CHECK(sa.info.step == sb.info.step);
  CHECK(sa.info.time == sb.info.time);
  REQUIRE(sa.particles.size() == sb.particles.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < sa.particles.size(); ++k)
    differ += !(sa.particles.position[k] == sb.particles.position[k]) ||
              !(sa.particles.velocity[k] == sb.particles.velocity[k]) ||
              !(sa.particles.angular_velocity[k] == sb.particles.angular_velocity[k]);
  CHECK(differ == 0);
  REQUIRE(sa.contacts.size() == sb.contacts.size());
  std::size_t fdiff = 0;
  for (std::size_t k = 0; k < sa.contacts.size(); ++k)
    fdiff += !(sa.contacts.force[k] == sb.contacts.force[k]);
  CHECK(fdiff == 0);
  REQUIRE(sa.has_bonds);
  CHECK(sa.bonds.size() == sb.bonds.size());

  // Probe snapshots: the start state of each probe refers to itself, the
  // later ones to it, with the time since the start of the probe.
  int probes = 0;
  for (const SnapshotInfo& s : la) {
    if (s.label.rfind("probe", 0) != 0)
      continue;
    const auto& at = s.attributes;
    REQUIRE(at.contains("probe.id"));
    REQUIRE(at.contains("probe.time"));
    REQUIRE(at.contains("probe.reference"));
    const auto ref = at["probe.reference"].get<std::size_t>();
    if (at["probe.time"].get<double>() == 0.0) {
      CHECK(ref == s.index);
      ++probes;
    } else {
      REQUIRE(ref < la.size());
      CHECK(la[ref].attributes["probe.id"] == at["probe.id"]);
      CHECK(la[ref].attributes["probe.time"].get<double>() == 0.0);
      CHECK(at["probe.time"].get<double>() > 0.0);
    }
  }
  CHECK(probes == 2);
}

TEST_CASE("A run stopped between its probes and restarted writes the whole series",
          "[swave][resume][restart]") {
  const auto whole = scratch_dir("swave-series-whole");
  const auto split = scratch_dir("swave-series-split");
  REQUIRE(run_cemdem("run " + kCase + " -q --threads 1 -o " + whole.string()).status == 0);
  // Step 5000: after the probe at 0, before the one at 0.1 % axial strain.
  REQUIRE(run_cemdem("run " + kCase + " -q --threads 1 -o " + split.string() +
                     " --stop-after-steps 5000")
              .status == 3);
  REQUIRE(run_cemdem("run " + kCase + " -q --threads 1 -o " + split.string() + " --restart " +
                     (split / "checkpoint.h5").string())
              .status == 0);
  const auto text = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  // Both probes, numbered on, the first one's waveforms not overwritten by
  // the second's, and the summary's series as one run's.
  CHECK(text(split / "vs.csv") == text(whole / "vs.csv"));
  for (const char* probe : {"probe_001.csv", "probe_002.csv"})
    CHECK(text(split / "swave" / probe) == text(whole / "swave" / probe));
  const auto swave = [&](const std::filesystem::path& dir) {
    return nlohmann::json::parse(text(dir / "summary.json")).at("swave");
  };
  CHECK(swave(split) == swave(whole));
  CHECK(swave(split).at("probes").size() == 2);
}
