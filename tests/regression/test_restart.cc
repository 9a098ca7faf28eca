// Checkpoint and restart through the program, on a small cemented triaxial
// case (tests/regression/restart_small_cc5.prm: ~640 grains, bonds installed,
// shear to 1.2 % with bonds breaking).
//
// A run interrupted (--stop-after-steps: checkpoint, exit status 3) and
// restarted (--restart) ends bit for bit where the uninterrupted run ends:
// history.csv and bond_events.csv byte for byte (rows after the restart point
// included), the final positions, velocities, spins and bond states in
// checkpoint.h5 bit for bit, the same snapshots. Interrupted in the shear on
// 1 thread, and in the consolidation (before the bonds exist) on 2 threads.
// A run made unstable (walls 10^4 times stiffer than the grains, at the
// Rayleigh step of the grains) stops with the diagnostic and keeps a
// checkpoint that restarts. Bad restarts fail with one clear error.

#include "run_cemdem.h"
#include "snapshot/hdf5_archive.h"
#include "snapshot/snapshots.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <sstream>

using cemdem::testing::read_file;
using cemdem::testing::run_cemdem;
using cemdem::testing::scratch_dir;
namespace fs = std::filesystem;

namespace {

// "run CASE" for run_cemdem.
const std::string kCase =
    "run " + std::string(CEMDEM_SOURCE_DIR) + "/tests/regression/restart_small_cc5.prm";

// The uninterrupted run, once for the whole file.
const fs::path& reference_run() {
  static const fs::path dir = [] {
    const fs::path d = scratch_dir("restart-reference");
    const auto o = run_cemdem(kCase + " -q --threads 1 -o " + d.string());
    INFO(o.output);
    REQUIRE(o.status == 0);
    return d;
  }();
  return dir;
}

template <typename T>
void check_same_array(const cemdem::StateArchive& a, const cemdem::StateArchive& b,
                      const std::string& name) {
  const auto x = a.get_array<T>(name), y = b.get_array<T>(name);
  INFO(name);
  REQUIRE(x.size() == y.size());
  CHECK((x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(T)) == 0));
}

// Bond failure events (rows of bond_events.csv) after `step`.
std::size_t events_after(const fs::path& csv, std::size_t step) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::size_t n = 0;
  while (std::getline(in, line))
    n += std::stoul(line.substr(0, line.find(','))) > step;
  return n;
}

void check_restart(int threads, std::size_t stop_at) {
  const fs::path ref = reference_run();
  const fs::path d = scratch_dir("restart-" + std::to_string(threads));
  const std::string t = " -q --threads " + std::to_string(threads);
  // Threads that sleep while they wait: the machine running the tests may
  // have fewer free cores than threads (the results do not depend on it).
  const std::string env = "OMP_WAIT_POLICY=passive";
  const auto stopped = run_cemdem(
      kCase + t + " -o " + d.string() + " --stop-after-steps " + std::to_string(stop_at), env);
  INFO(stopped.output);
  REQUIRE(stopped.status == 3);
  CHECK_THAT(stopped.output, Catch::Contains("--restart " + (d / "checkpoint.h5").string()));
  REQUIRE(fs::exists(d / "checkpoint.h5"));
  REQUIRE(fs::exists(d / "summary.json")); // what stopped it, and how to go on
  const auto summary = nlohmann::json::parse(std::ifstream(d / "summary.json"));
  CHECK(summary["status"] == "stopped");
  CHECK(summary["stopped_at_step"].get<std::size_t>() >= stop_at);
  CHECK_THAT(summary["restart"].get<std::string>(),
             Catch::Contains("--restart " + (d / "checkpoint.h5").string()));
  CHECK(fs::exists(d / "history.csv.part"));
  const std::size_t at = cemdem::Hdf5Archive::open(d / "checkpoint.h5")
                             ->get_scalar<std::size_t>("simulation/steps_done");
  CHECK(at >= stop_at);

  const auto resumed = run_cemdem(kCase + t + " --restart " + (d / "checkpoint.h5").string(), env);
  INFO(resumed.output);
  REQUIRE(resumed.status == 0);
  CHECK_THAT(resumed.output, Catch::Contains("restarting from"));

  // The run must have had something to continue: rows and bond failures
  // after the restart point.
  CHECK(events_after(ref / "bond_events.csv", at) > 50);
  const std::string h = read_file(ref / "history.csv");
  CHECK(h.size() > 1000);
  CHECK(read_file(d / "history.csv") == h);
  CHECK(read_file(d / "bond_events.csv") == read_file(ref / "bond_events.csv"));

  const auto a = cemdem::Hdf5Archive::open(ref / "checkpoint.h5");
  const auto b = cemdem::Hdf5Archive::open(d / "checkpoint.h5");
  CHECK(a->get_scalar<std::size_t>("simulation/steps_done") ==
        b->get_scalar<std::size_t>("simulation/steps_done"));
  using cemdem::Vec3;
  for (const char* n : {"position", "velocity", "angular_velocity", "force", "torque"})
    check_same_array<Vec3>(*a, *b, std::string("simulation/particles/") + n);
  check_same_array<std::uint64_t>(*a, *b, "simulation/particles/id");
  check_same_array<std::uint8_t>(*a, *b, "simulation/pair_law/bonds/state");
  check_same_array<double>(*a, *b, "simulation/pair_law/bonds/fn");
  check_same_array<Vec3>(*a, *b, "simulation/pair_law/bonds/fs");
  check_same_array<Vec3>(*a, *b, "simulation/pair_law/bonds/mb");

  const auto sa = cemdem::list_snapshots(ref / "snapshots.h5");
  const auto sb = cemdem::list_snapshots(d / "snapshots.h5");
  REQUIRE(sa.size() == sb.size());
  CHECK(sa.size() > 3);
  for (std::size_t k = 0; k < sa.size(); ++k) {
    CHECK(sa[k].label == sb[k].label);
    CHECK(sa[k].step == sb[k].step);
  }
  const auto la = cemdem::read_snapshot(ref / "snapshots.h5", sa.back().index);
  const auto lb = cemdem::read_snapshot(d / "snapshots.h5", sb.back().index);
  CHECK(la.particles.position == lb.particles.position);
  CHECK(la.bonds.state == lb.bonds.state);

  const auto sum_a = nlohmann::json::parse(read_file(ref / "summary.json"));
  const auto sum_b = nlohmann::json::parse(read_file(d / "summary.json"));
  CHECK(sum_b["status"] == "completed");
  CHECK(sum_a["peak_q"] == sum_b["peak_q"]);
  CHECK(sum_a["bonds"] == sum_b["bonds"]);
  CHECK(sum_a["steps"] == sum_b["steps"]);
}

} // namespace

TEST_CASE("restart: an interrupted and restarted run ends bit-identical, 1 and 2 threads",
          "[restart]") {
  SECTION("interrupted in the shear, bonds breaking, 1 thread") {
    check_restart(1, 15000);
  }
  SECTION("interrupted in the consolidation, before the bonds, 2 threads") {
    check_restart(2, 7000);
  }
}

TEST_CASE("restart: an unstable run stops with a diagnostic and a checkpoint that restarts",
          "[restart]") {
  const fs::path d = scratch_dir("restart-unstable");
  const std::string unstable = " --set \"Wall material/shear modulus=2.9e13\""
                               " --set \"Integration/time step safety factor=1\"";
  const auto o = run_cemdem(kCase + " -q --threads 1 -o " + d.string() + unstable);
  INFO(o.output);
  CHECK(o.status == 1);
  CHECK_THAT(o.output, Catch::Contains("unstable at step"));
  CHECK_THAT(o.output, Catch::Contains("particle"));
  CHECK_THAT(o.output, Catch::Contains("likely cause: a time step too large"));
  CHECK_THAT(o.output,
             Catch::Contains("the last good checkpoint is " + (d / "checkpoint.h5").string()));
  const auto summary = nlohmann::json::parse(read_file(d / "summary.json"));
  CHECK(summary["status"] == "failed");
  CHECK_THAT(summary["error"].get<std::string>(), Catch::Contains("unstable at step"));
  const std::size_t failed = summary["failed_at_step"];
  const std::size_t kept = cemdem::Hdf5Archive::open(d / "checkpoint.h5")
                               ->get_scalar<std::size_t>("simulation/steps_done");
  CHECK(kept < failed);
  // The kept state restarts and, the run being deterministic, fails again at
  // the same step; the good checkpoint is still there afterwards.
  const auto again = run_cemdem(kCase + " -q --threads 1" + unstable + " --restart " +
                                (d / "checkpoint.h5").string());
  INFO(again.output);
  CHECK(again.status == 1);
  CHECK_THAT(again.output, Catch::Contains("restarting from"));
  CHECK_THAT(again.output, Catch::Contains("unstable at step " + std::to_string(failed)));
  CHECK(cemdem::Hdf5Archive::open(d / "checkpoint.h5")
            ->get_scalar<std::size_t>("simulation/steps_done") == kept);
}

TEST_CASE("restart: a missing, foreign or other case's checkpoint is one clear error",
          "[restart]") {
  // A checkpoint of the case: the state right after the specimen generation.
  const fs::path ref = scratch_dir("restart-bad-source");
  const auto made = run_cemdem(kCase + " -q --threads 1 --stop-after-steps 1 -o " + ref.string());
  REQUIRE(made.status == 3);
  const fs::path d = scratch_dir("restart-bad");
  fs::create_directories(d);
  auto refused = [](const std::string& args, const std::string& message) {
    const auto o = run_cemdem(args);
    INFO(o.output);
    CHECK(o.status == 1);
    CHECK_THAT(o.output, Catch::Contains("cemdem: error: " + message));
    CHECK_THAT(o.output, !Catch::Contains("restarting from"));
  };
  refused(kCase + " -q --restart " + (d / "none.h5").string(),
          (d / "none.h5").string() + ": no such checkpoint file");
  std::ofstream(d / "checkpoint.h5") << "not a checkpoint\n";
  refused(kCase + " -q --restart " + (d / "checkpoint.h5").string(),
          (d / "checkpoint.h5").string() + ": not a cemdem checkpoint");
  // A snapshot file is HDF5, but not a checkpoint.
  refused(kCase + " -q --restart " + (ref / "snapshots.h5.part").string(),
          (ref / "snapshots.h5.part").string() + ": not a cemdem checkpoint");
  // The same case with another parameter: the parameter is named.
  refused(kCase + " -q --set \"Bonds/normal strength=3e6\" --restart " +
              (ref / "checkpoint.h5").string(),
          (ref / "checkpoint.h5").string() + ": written for another case");
  const auto o = run_cemdem(kCase + " -q --set \"Bonds/normal strength=3e6\" --restart " +
                            (ref / "checkpoint.h5").string());
  CHECK_THAT(o.output, Catch::Contains("normal strength"));
  // The checkpoint of a run elsewhere cannot continue into another directory.
  refused(kCase + " -q --restart " + (ref / "checkpoint.h5").string() + " -o " + d.string(),
          "--restart " + (ref / "checkpoint.h5").string() + ": a run continues in the directory");
}
