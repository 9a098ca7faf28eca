// snapshots.h5: a small system written and read back. Positions, ids and
// forces must come back bit for bit; the normal force of each contact must be
// the Hertz force (4/3) E* sqrt(R*) U^(3/2) of its known overlap, with E* and
// R* computed here from the material and the radii, not by the code under test.

#include "base/error.h"
#include "dem/simulation.h"
#include "hdf5_chunks.h"
#include "hdf5_strings.h"
#include "snapshot/snapshots.h"
#include "tests/dem/support.h"
#include "tests/dem_bonds/bond_pair.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace cemdem;

namespace {

fs::path scratch_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("cemdem-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Four spheres: A-B and B-C touch with known overlaps, D sits within the
// Verlet skin of C but does not touch it, E is far away and moves. Global
// ids are not in local order, so that the writer has to sort and orient.
struct SmallSystem {
  Simulation sim;
  Material m = test::table1();
  double ra = 0.10, rb = 0.10, rc = 0.09, rd = 0.08, re = 0.05;
  double u_ab = 1e-3, u_bc = 4e-4, gap_cd = 2e-4;
  Vec3 xa{0.5, 0.5, 0.5}, xb, xc, xd, xe{2.0, 2.0, 2.0};
  Vec3 ve{0.25, -1.5, 3.0}, we{10.0, 0.0, -7.5};

  SmallSystem() {
    const auto mat = sim.materials.add(m);
    xb = xa + Vec3{ra + rb - u_ab, 0, 0};
    const Vec3 n_bc = Vec3{0.6, 0.8, 0}; // unit
    xc = xb + (rb + rc - u_bc) * n_bc;
    xd = xc + Vec3{0, 0, rc + rd + gap_cd};
    // Local order E, C, A, D, B with global ids 7, 30, 12, 5, 21.
    sim.particles.add(7, xe, re, m.density, mat, ve, we);
    sim.particles.add(30, xc, rc, m.density, mat);
    sim.particles.add(12, xa, ra, m.density, mat);
    sim.particles.add(5, xd, rd, m.density, mat);
    sim.particles.add(21, xb, rb, m.density, mat);
    sim.neighbor_search().set_skin(0.01);
    sim.neighbor_search().set_sort_interval(0);
    sim.set_time_step(1e-6);
    sim.initialise();
  }

  double hertz(double r1, double r2, double u) const {
    const double r_star = r1 * r2 / (r1 + r2);
    return 4.0 / 3.0 * test::e_star(m, m) * std::sqrt(r_star) * std::pow(u, 1.5);
  }

  // Force on the particle of global id `j` from the pair (i, j), from the
  // simulation's own pair output.
  Vec3 pair_force_on(GlobalId i, GlobalId j) const {
    const PairList& pl = sim.pairs();
    const auto out = sim.pair_output();
    const Particles& p = sim.particles;
    for (std::size_t q = 0; q < pl.size(); ++q) {
      if (p.id[pl.i[q]] == i && p.id[pl.j[q]] == j)
        return out[q].force;
      if (p.id[pl.i[q]] == j && p.id[pl.j[q]] == i)
        return -out[q].force;
    }
    FAIL("no pair " << i << "-" << j);
    return {};
  }
};

} // namespace

TEST_CASE("snapshot of touching spheres reads back, forces are Hertz", "[snapshots]") {
  const fs::path dir = scratch_dir("snapshots");
  const fs::path file = dir / "snapshots.h5";
  SmallSystem s;
  REQUIRE(s.sim.pairs().size() >= 3); // A-B, B-C and the non-touching C-D
  {
    SnapshotFile out(file);
    nlohmann::json a = {{"stage", 2},
                        {"axial_strain", 0.0125},
                        {"q", 1.5e5},
                        {"p", 1.2e5},
                        {"stage_type", "shear"},
                        {"converged", true},
                        {"radii", {0.1, 0.2}},
                        {"cell", {{"height", 4.5}, {"rings", 20}}}};
    CHECK(out.write("end of stage 1", s.sim, {{"stage", 1}}) == 0);
    CHECK(out.write("axial strain 1.25 %", s.sim, a) == 1);
    CHECK(out.size() == 2);
    CHECK(fs::exists(dir / "snapshots.h5.part"));
    CHECK_FALSE(fs::exists(file));
    out.close();
    CHECK(out.closed());
  }
  CHECK(fs::exists(file));
  CHECK_FALSE(fs::exists(dir / "snapshots.h5.part"));

  const auto list = list_snapshots(file);
  REQUIRE(list.size() == 2);
  CHECK(list[0].index == 0);
  CHECK(list[0].name == "000000");
  CHECK(list[0].label == "end of stage 1");
  CHECK(list[1].label == "axial strain 1.25 %");
  CHECK(list[1].step == s.sim.steps_done());
  CHECK(list[1].time == s.sim.time());
  const auto& at = list[1].attributes;
  CHECK(at.at("stage").get<int>() == 2);
  CHECK(at.at("axial_strain").get<double>() == 0.0125);
  CHECK(at.at("q").get<double>() == 1.5e5);
  CHECK(at.at("stage_type").get<std::string>() == "shear");
  CHECK(at.at("converged").get<bool>() == true);
  CHECK(at.at("radii") == nlohmann::json({0.1, 0.2}));
  CHECK(at.at("cell.height").get<double>() == 4.5);
  CHECK(at.at("cell.rings").get<int>() == 20);

  const Snapshot snap = read_snapshot(file, 1);
  CHECK(snap.info.label == list[1].label);
  CHECK_FALSE(snap.has_bonds);

  // Particles, sorted by global id, every value bit for bit.
  const SnapshotParticles& p = snap.particles;
  REQUIRE(p.size() == 5);
  CHECK(p.id == std::vector<GlobalId>{5, 7, 12, 21, 30});
  const Particles& sp = s.sim.particles;
  for (std::size_t r = 0; r < p.size(); ++r) {
    const std::size_t k = sp.find(p.id[r]);
    REQUIRE(k < sp.size());
    CHECK(p.position[r] == sp.x[k]);
    CHECK(p.radius[r] == sp.radius[k]);
    CHECK(p.velocity[r] == sp.v[k]);
    CHECK(p.angular_velocity[r] == sp.w[k]);
    CHECK(p.material[r] == sp.material[k]);
  }
  CHECK(p.position[1] == s.xe);
  CHECK(p.velocity[1] == s.ve);
  CHECK(p.angular_velocity[1] == s.we);

  // Contacts: A-B (12-21) and B-C (21-30); C-D is in the pair list but apart.
  const SnapshotContacts& c = snap.contacts;
  REQUIRE(c.size() == 2);
  CHECK(c.i == std::vector<GlobalId>{12, 21});
  CHECK(c.j == std::vector<GlobalId>{21, 30});
  struct Expected {
    Vec3 xi, xj;
    double ri, rj, u;
  };
  const Expected e[2] = {{s.xa, s.xb, s.ra, s.rb, s.u_ab}, {s.xb, s.xc, s.rb, s.rc, s.u_bc}};
  for (std::size_t k = 0; k < 2; ++k) {
    INFO("contact " << c.i[k] << "-" << c.j[k]);
    const Vec3 n = (e[k].xj - e[k].xi) / norm(e[k].xj - e[k].xi);
    CHECK(norm(c.normal[k] - n) < 1e-15);
    CHECK(c.overlap[k] == Approx(e[k].u).epsilon(0).margin(1e-15));
    // Contact point: the middle of the overlap.
    CHECK(norm(c.point[k] - (e[k].xi + (e[k].ri - 0.5 * e[k].u) * n)) < 1e-15);
    // Force on j: the simulation's own pair force, exactly.
    CHECK(c.force[k] == s.pair_force_on(c.i[k], c.j[k]));
    // ... which is the Hertz force along +n (repulsive on j), no shear.
    const double fh = s.hertz(e[k].ri, e[k].rj, e[k].u);
    CHECK(c.normal_force[k] == Approx(fh).epsilon(1e-12));
    CHECK(norm(c.force[k] - fh * n) < 1e-12 * fh);
    CHECK(norm(c.shear_force[k]) < 1e-12 * fh);
    CHECK(c.bond[k] == -1);
  }
  // Snapshot 0 holds the same state.
  const Snapshot s0 = read_snapshot(file, 0);
  CHECK(s0.info.attributes.at("stage").get<int>() == 1);
  CHECK(s0.contacts.force == c.force);
  CHECK(s0.particles.position == p.position);

  fs::remove_all(dir);
}

TEST_CASE("an unclosed snapshot file stays .part and is readable", "[snapshots]") {
  const fs::path dir = scratch_dir("snapshots-part");
  const fs::path file = dir / "snapshots.h5";
  SmallSystem s;
  {
    SnapshotFile out(file);
    out.write("first", s.sim);
    // destroyed without close(): a run that failed
  }
  CHECK_FALSE(fs::exists(file));
  const fs::path part = dir / "snapshots.h5.part";
  REQUIRE(fs::exists(part));
  const auto list = list_snapshots(part);
  REQUIRE(list.size() == 1);
  CHECK(read_snapshot(part, 0).particles.size() == 5);
  fs::remove_all(dir);
}

// Files are written in the 1.10 format (checksummed metadata; test_checkpoint
// checks the superblock) with every group's attributes compact: a restart
// continues a file whose snapshots carry many string attributes (H5Ocopy of
// dense attributes segfaults in libhdf5 1.10.8), and the copies read back as
// written.
TEST_CASE("a snapshot file in the 1.10 format, many attributes, is continued after a restart",
          "[snapshots]") {
  const fs::path dir = scratch_dir("snapshots-v110");
  const fs::path file = dir / "snapshots.h5";
  SmallSystem s;
  nlohmann::json attributes = nlohmann::json::object();
  for (int k = 0; k < 20; ++k)
    attributes["note " + std::to_string(k)] = "text " + std::to_string(k);
  {
    SnapshotFile out(file);
    out.write("first", s.sim, attributes);
    out.write("second", s.sim, attributes);
    out.close();
  }
  {
    SnapshotFile resumed(file, 1);
    resumed.write("third", s.sim, attributes);
    resumed.close();
  }
  const auto list = list_snapshots(file);
  REQUIRE(list.size() == 2);
  CHECK(list[0].label == "first");
  CHECK(list[1].label == "third");
  for (const auto& entry : list)
    for (int k = 0; k < 20; ++k) {
      const std::string key = "note " + std::to_string(k), want = "text " + std::to_string(k);
      CHECK(entry.attributes.at(key).get<std::string>() == want);
    }
  CHECK(read_snapshot(file, 0).particles.size() == 5);
  // Fixed-length strings only: the file has no global heap (hdf5_strings.h).
  const test::StringCount strings = test::count_strings(file);
  CHECK(strings.variable == 0);
  CHECK(strings.fixed > 40); // 20 notes per snapshot, labels, format, units
  // The snapshot copied into the continued file keeps its checksums (hdf5_chunks.h).
  const test::ChunkCount chunks = test::count_chunks(file);
  CHECK(chunks.chunked >= 6);
  CHECK(chunks.checksummed == chunks.chunked);
  CHECK(chunks.btree1_index == 0);
  fs::remove_all(dir);
}

TEST_CASE("snapshot errors are clear", "[snapshots]") {
  const fs::path dir = scratch_dir("snapshots-errors");
  const fs::path file = dir / "snapshots.h5";
  SmallSystem s;
  CHECK_THROWS_AS(list_snapshots(dir / "missing.h5"), Error);
  CHECK_THROWS_AS(SnapshotFile(dir / "no" / "such" / "dir" / "snapshots.h5"), Error);
  {
    SnapshotFile out(file);
    CHECK_THROWS_WITH(out.write("x", s.sim, {{"step", 3}}), Catch::Contains("reserved"));
    CHECK_THROWS_AS(out.write("x", s.sim, nlohmann::json::array({1, 2})), Error);
    // A rejected snapshot leaves nothing behind: the next one is number 0.
    CHECK(out.write("ok", s.sim) == 0);
    out.close();
    CHECK_THROWS_AS(out.write("late", s.sim), Error);
  }
  CHECK(list_snapshots(file).size() == 1);
  CHECK_THROWS_WITH(read_snapshot(file, 1), Catch::Contains("no snapshot 1"));
  // A file that is HDF5-foreign or not a snapshot file.
  {
    std::ofstream f(dir / "text.h5");
    f << "not hdf5\n";
  }
  CHECK_THROWS_AS(list_snapshots(dir / "text.h5"), Error);
  fs::remove_all(dir);
}

TEST_CASE("bonds are written with their state, force, moment and centre", "[snapshots]") {
  const fs::path dir = scratch_dir("snapshots-bonds");
  const fs::path file = dir / "snapshots.h5";
  test::BondPairSpec spec;
  spec.gap = -1e-4; // bonded and touching: the pair is a contact with a bond
  spec.axis = {1, 2, 2};
  test::BondPair bp(spec);
  REQUIRE(bp.law->bonds().size() == 1);
  SnapshotFile out(file);
  // Pull b away from a along the axis for a few steps: the bond goes into
  // tension while the spheres still overlap.
  const Vec3 n = spec.axis / norm(spec.axis);
  bp.p().v[bp.b] = 1e-3 * n;
  bp.sim.run(20);
  out.write("pulled", bp.sim);
  // Then fast enough to break it in tension.
  bp.p().v[bp.b] = 50.0 * n;
  for (int k = 0; k < 200 && bp.bond().intact(); ++k)
    bp.sim.step();
  REQUIRE(bp.bond().state == BondState::broken_normal);
  out.write("broken", bp.sim);
  out.close();

  const Snapshot s0 = read_snapshot(file, 0);
  REQUIRE(s0.has_bonds);
  REQUIRE(s0.bonds.size() == 1);
  // Bond values of the first snapshot, as the law held them then: recompute
  // from the positions, and compare the force with the pair force minus the
  // Hertz force of the overlap.
  const SnapshotBonds& b = s0.bonds;
  CHECK(b.gid_a[0] == 1);
  CHECK(b.gid_b[0] == 2);
  CHECK(b.state[0] == 0);
  CHECK(b.radius[0] == spec.bond_radius);
  CHECK(dot(b.force[0], n) < 0); // tension: the bond pulls b back towards a
  const auto& pa = s0.particles;
  REQUIRE(pa.size() == 2);
  const Vec3 xa = pa.position[0], xb = pa.position[1];
  const double dist = norm(xb - xa);
  const double half_gap = 0.5 * (dist - spec.radius_a - spec.radius_b);
  CHECK(norm(b.position[0] - (xa + (spec.radius_a + half_gap) / dist * (xb - xa))) < 1e-15);
  // The contact carries the bond: its force is Hertz + bond.
  REQUIRE(s0.contacts.size() == 1);
  CHECK(s0.contacts.bond[0] == 0);
  const double u = s0.contacts.overlap[0];
  REQUIRE(u > 0);
  const Material m = bp.sim.materials[0];
  const double r_star = spec.radius_a * spec.radius_b / (spec.radius_a + spec.radius_b);
  const double fh = 4.0 / 3.0 * test::e_star(m, m) * std::sqrt(r_star) * std::pow(u, 1.5);
  const Vec3 contact_only = s0.contacts.force[0] - b.force[0];
  CHECK(dot(contact_only, s0.contacts.normal[0]) == Approx(fh).epsilon(1e-12));

  // After the break: state 1, the bond's last force kept, no bond on the pair.
  const Snapshot s1 = read_snapshot(file, 1);
  REQUIRE(s1.bonds.size() == 1);
  CHECK(s1.bonds.state[0] == 1);
  CHECK(s1.bonds.force[0] == parallel_bond::force_on_b(bp.bond()));
  CHECK(s1.bonds.moment[0] == parallel_bond::moment_on_b(bp.bond()));
  for (std::int32_t k : s1.contacts.bond)
    CHECK(k == -1);
  fs::remove_all(dir);
}

namespace {
// Runs `body` in a child process under RLIMIT_FSIZE = `limit` bytes with
// SIGXFSZ ignored (a write beyond the limit fails with EFBIG); returns its
// exit status, -1 when it did not exit (a crash).
int with_file_size_limit(rlim_t limit, const std::function<int()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit r{limit, limit};
    ::setrlimit(RLIMIT_FSIZE, &r);
    int code = 99;
    try {
      code = body();
    } catch (...) {
      code = 98;
    }
    ::_exit(code);
  }
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}
} // namespace

TEST_CASE("a snapshot file at a file-size limit: WriteError, the complete snapshots kept",
          "[snapshots]") {
  const fs::path dir = scratch_dir("snapshots-efbig");
  const fs::path file = dir / "snapshots.h5";
  const fs::path part = dir / "snapshots.h5.part";
  SmallSystem s;
  // Snapshots of the small system until the limit, 3 snapshots' worth
  // beyond the first, is hit; then the .part must hold exactly the
  // snapshots that were written whole.
  {
    SnapshotFile probe(dir / "probe.h5");
    probe.write("a", s.sim);
    probe.write("b", s.sim);
    probe.close();
  }
  const auto one = fs::file_size(dir / "probe.h5");
  const int status = with_file_size_limit(one * 2, [&] {
    std::size_t written = 0;
    {
      SnapshotFile out(file);
      try {
        for (; written < 1000; ++written)
          out.write("s", s.sim);
        return 1; // never failed
      } catch (const WriteError& e) {
        const std::string w = e.what();
        if (w.find("cannot write " + part.string() + ": File too large") != 0)
          return 2;
        if (out.size() != written)
          return 3;
      }
    } // destroyed after the failure: no crash, no HDF5 message
    if (written < 2 || list_snapshots(part).size() != written)
      return 4;
    return read_snapshot(part, written - 1).particles.size() == 5 ? 0 : 5;
  });
  CHECK(status == 0);
  fs::remove_all(dir);
}
