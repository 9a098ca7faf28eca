// Checkpoints: the HDF5 state archive round-trips every type bit for bit and
// refuses foreign files; a bonded packing saved mid-run (into memory or into
// checkpoint.h5) and loaded into a freshly set-up Simulation continues on the
// very same trajectory as the run that was never interrupted, bonds breaking
// included, on 1 and 2 threads.

#include "base/error.h"
#include "dem/bond_installation.h"
#include "dem/bonded_law.h"
#include "dem/packing.h"
#include "dem/selected_rows.h"
#include "hdf5_chunks.h"
#include "hdf5_strings.h"
#include "snapshot/hdf5_archive.h"
#include "tests/dem_bonds/shaken_packing.h"

#include <catch2/catch.hpp>
#include <hdf5.h>
#include <omp.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace cemdem;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cemdem-test-checkpoint-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void fill(StateArchive& a) {
  ArchiveScope s(a, "group/sub");
  a.put("d", std::vector<double>{0.1, -0.0, std::numeric_limits<double>::denorm_min(), 1e308}, "m");
  a.put("u64", std::vector<std::uint64_t>{0, std::numeric_limits<std::uint64_t>::max()});
  a.put("i32", std::vector<std::int32_t>{-1, std::numeric_limits<std::int32_t>::min()});
  a.put("u32", std::vector<std::uint32_t>{std::numeric_limits<std::uint32_t>::max()});
  a.put("u8", std::vector<std::uint8_t>{0, 255});
  a.put("u16", std::vector<std::uint16_t>{65535});
  a.put("v", std::vector<Vec3>{{1.0 / 3.0, -2, 3}, {0, 0, 1e-300}}, "m/s");
  a.put("empty", std::vector<Vec3>{}, "N");
  a.put_scalar("t", 0.1 + 0.2, "s");
  a.put_scalar("g", Vec3{0, 0, -9.81}, "m/s^2");
  a.put_scalar("n", std::size_t{1} << 60);
  a.put_scalar("flag", true);
  a.put_string("label", "stage 3 (shear), ε = 1 %");
}

void check_filled(const StateArchive& a) {
  ArchiveScope s(a, "group/sub");
  CHECK(same_bits(a.get_array<double>("d"),
                  {0.1, -0.0, std::numeric_limits<double>::denorm_min(), 1e308}));
  CHECK(a.get_array<std::uint64_t>("u64") ==
        std::vector<std::uint64_t>{0, std::numeric_limits<std::uint64_t>::max()});
  CHECK(a.get_array<std::int32_t>("i32") ==
        std::vector<std::int32_t>{-1, std::numeric_limits<std::int32_t>::min()});
  CHECK(a.get_array<std::uint32_t>("u32") ==
        std::vector<std::uint32_t>{std::numeric_limits<std::uint32_t>::max()});
  CHECK(a.get_array<std::uint8_t>("u8") == std::vector<std::uint8_t>{0, 255});
  CHECK(a.get_array<std::uint16_t>("u16") == std::vector<std::uint16_t>{65535});
  CHECK(same_bits(a.get_array<Vec3>("v"), {{1.0 / 3.0, -2, 3}, {0, 0, 1e-300}}));
  CHECK(a.get_array<Vec3>("empty").empty());
  const double t = a.get_scalar<double>("t"), t0 = 0.1 + 0.2;
  CHECK(std::memcmp(&t, &t0, sizeof t) == 0);
  CHECK(a.get_scalar<Vec3>("g") == Vec3{0, 0, -9.81});
  CHECK(a.get_scalar<std::size_t>("n") == std::size_t{1} << 60);
  CHECK(a.get_scalar<bool>("flag"));
  CHECK(a.get_string("label") == "stage 3 (shear), ε = 1 %");
  CHECK_THAT(
      error_of([&] { a.get_array<double>("u64"); }),
      Catch::Contains("'group/sub/u64' is an array of uint64, expected an array of float64"));
  CHECK_THAT(error_of([&] { a.get_scalar<double>("d"); }), Catch::Contains("group/sub/d"));
  CHECK_THAT(error_of([&] { a.get_array<double>("nothing"); }),
             Catch::Contains("no entry 'group/sub/nothing'"));
  CHECK_FALSE(a.contains("nothing"));
  CHECK(a.contains("v"));
}

// The committed checkpoint the archive tests start from: step = 100.
void write_step_100(const fs::path& file) {
  auto a = Hdf5Archive::create(file);
  a->put_scalar("step", std::uint64_t{100});
  a->commit();
}

} // namespace

TEST_CASE("HDF5 archive: every type round-trips bit for bit", "[checkpoint][archive]") {
  const fs::path d = scratch("types");
  const fs::path file = d / "checkpoint.h5";
  {
    auto a = Hdf5Archive::create(file);
    fill(*a);
    CHECK(fs::exists(d / "checkpoint.h5.part"));
    CHECK_FALSE(fs::exists(file));
    a->commit();
  }
  CHECK(fs::exists(file));
  CHECK_FALSE(fs::exists(d / "checkpoint.h5.part"));
  check_filled(*Hdf5Archive::open(file));
  // The same through memory.
  MemoryArchive m;
  fill(m);
  check_filled(m);
  CHECK(m.units("group/sub/v") == "m/s");
}

TEST_CASE("HDF5 archive: an unfinished write keeps the previous checkpoint",
          "[checkpoint][archive]") {
  const fs::path d = scratch("atomic");
  const fs::path file = d / "checkpoint.h5";
  write_step_100(file);
  {
    // Interrupted: destroyed before commit (as by an exception mid-write).
    auto a = Hdf5Archive::create(file);
    a->put_scalar("step", std::uint64_t{200});
  }
  CHECK_FALSE(fs::exists(d / "checkpoint.h5.part"));
  CHECK(Hdf5Archive::open(file)->get_scalar<std::uint64_t>("step") == 100);
}

TEST_CASE("HDF5 archive: a write beyond the file-size limit keeps the previous checkpoint",
          "[checkpoint][archive]") {
  const fs::path d = scratch("efbig");
  const fs::path file = d / "checkpoint.h5";
  write_step_100(file);
  // In a child under RLIMIT_FSIZE = 1 MiB (SIGXFSZ ignored): 8 MB of noise cannot be
  // written; the failure is a WriteError naming the .part, which goes.
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit r{1 << 20, 1 << 20};
    ::setrlimit(RLIMIT_FSIZE, &r);
    int code = 1;
    try {
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      std::vector<double> noise(1 << 20); // does not deflate
      for (double& x : noise)
        x = u(rng);
      auto a = Hdf5Archive::create(file);
      a->put("big", noise, "1");
      a->commit();
    } catch (const WriteError& e) {
      const std::string w = e.what();
      code = w.rfind("cannot write " + (d / "checkpoint.h5.part").string() + ": File too large",
                     0) == 0
                 ? 0
                 : 2;
    } catch (...) {
      code = 3;
    }
    ::_exit(code);
  }
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  REQUIRE(WIFEXITED(raw)); // no crash in HDF5
  CHECK(WEXITSTATUS(raw) == 0);
  CHECK_FALSE(fs::exists(d / "checkpoint.h5.part"));
  CHECK(Hdf5Archive::open(file)->get_scalar<std::uint64_t>("step") == 100);
}

TEST_CASE("HDF5 archive: written in a format whose metadata has checksums",
          "[checkpoint][archive]") {
  const fs::path file = scratch("format") / "checkpoint.h5";
  write_step_100(file);
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  H5F_info2_t info{};
  REQUIRE(H5Fget_info2(f, &info) >= 0);
  H5Fclose(f);
  // Superblock version 0 (the default, HDF5 1.0) has no checksums; 2 (the
  // 1.8 format) and 3 (1.10) have, and 3 comes with checksummed chunk indexes.
  CHECK(info.super.version >= 3);
  CHECK(Hdf5Archive::open(file)->get_scalar<std::uint64_t>("step") == 100);
}

// A damaged chunk index or deflated chunk read libhdf5 1.10.8 past its own
// buffers (tests/fuzz/hdf5_crashes): every chunk is checksummed, and so is
// every index.
TEST_CASE("HDF5 archive: every chunk and chunk index carries a checksum", "[checkpoint][archive]") {
  const fs::path file = scratch("chunks") / "checkpoint.h5";
  {
    auto a = Hdf5Archive::create(file);
    fill(*a);
    a->commit();
  }
  const test::ChunkCount c = test::count_chunks(file);
  CHECK(c.chunked >= 5);
  CHECK(c.checksummed == c.chunked);
  CHECK(c.btree1_index == 0);
  check_filled(*Hdf5Archive::open(file));
}

// A variable-length string lives in the file's global heap, which has no
// checksum and whose damage libhdf5 1.10.8 does not survive (a fuzzed
// checkpoint hung in H5HG_read for good): the archive writes none.
TEST_CASE("HDF5 archive: every string is fixed-length, so the file has no global heap",
          "[checkpoint][archive]") {
  const fs::path file = scratch("strings") / "checkpoint.h5";
  {
    auto a = Hdf5Archive::create(file);
    a->put_string("case/parameters", R"({"Grain material": {"density": 2650}})");
    a->put_string("empty", "");
    a->put_scalar<double>("time", 1.5, "s");
    a->commit();
  }
  const test::StringCount c = test::count_strings(file);
  CHECK(c.variable == 0);
  CHECK(c.fixed == 4); // the format attribute, the two strings, the units of "time"
  auto a = Hdf5Archive::open(file);
  CHECK(a->get_string("case/parameters") == R"({"Grain material": {"density": 2650}})");
  CHECK(a->get_string("empty").empty());
}

TEST_CASE("HDF5 archive: a damaged row count is refused before allocation",
          "[checkpoint][archive]") {
  const fs::path d = scratch("row-count");
  const fs::path file = d / "checkpoint.h5";
  write_step_100(file);
  // A chunked dataset claiming 2^45 doubles (256 TiB) with no chunk stored:
  // a row count a damaged file can carry. Allocating it first was std::bad_alloc.
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    const hsize_t dims[1] = {hsize_t(1) << 45}, chunk[1] = {1024};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, chunk);
    const hid_t ds = H5Dcreate2(f, "big", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    REQUIRE(ds >= 0);
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(f);
  }
  const auto a = Hdf5Archive::open(file);
  std::string what = "no error";
  try {
    a->get_array<double>("big");
  } catch (const std::exception& e) {
    what = e.what();
  }
  CHECK(what == file.string() + ": dataset big claims 35184372088832 rows in 0 stored bytes (a "
                                "damaged file)");
  CHECK(a->get_scalar<std::uint64_t>("step") == 100);
}

TEST_CASE("HDF5 archive: missing and foreign files are refused by name", "[checkpoint][archive]") {
  const fs::path d = scratch("foreign");
  CHECK_THAT(error_of([&] { Hdf5Archive::open(d / "none.h5"); }),
             Catch::Contains("none.h5: no such checkpoint file"));
  std::ofstream(d / "text.h5") << "not hdf5\n";
  CHECK_THAT(error_of([&] { Hdf5Archive::open(d / "text.h5"); }),
             Catch::Contains("text.h5: not a cemdem checkpoint"));
}

namespace {

const Packing& packing() {
  static const Packing pk = [] {
    PackingOptions o;
    o.particles = 400;
    o.seed = 7;
    return build_packing(o);
  }();
  return pk;
}

// The packing shaken, set up from scratch; `prepare` false: the set-up
// only (a resumed run gets its state from the archive).
std::unique_ptr<Simulation> bonded_system(bool prepare) {
  return test::shaken_bonded_packing(prepare ? &packing() : nullptr);
}

BondedHertzMindlinLaw& law(Simulation& s) {
  return dynamic_cast<BondedHertzMindlinLaw&>(s.pair_interaction());
}

void check_same_state(Simulation& a, Simulation& b) {
  CHECK(a.steps_done() == b.steps_done());
  CHECK(a.time() == b.time());
  CHECK(same_bits(a.particles.id, b.particles.id));
  CHECK(same_bits(a.particles.x, b.particles.x));
  CHECK(same_bits(a.particles.v, b.particles.v));
  CHECK(same_bits(a.particles.w, b.particles.w));
  CHECK(same_bits(a.particles.f, b.particles.f));
  CHECK(a.neighbor_builds() == b.neighbor_builds());
  const auto& ba = law(a).bonds();
  const auto& bb = law(b).bonds();
  REQUIRE(ba.size() == bb.size());
  CHECK(std::memcmp(ba.data(), bb.data(), ba.size() * sizeof(Bond)) == 0);
  const BondCounts ca = law(a).counts(), cb = law(b).counts();
  CHECK(ca.intact == cb.intact);
  CHECK(ca.broken_normal == cb.broken_normal);
  CHECK(ca.broken_shear == cb.broken_shear);
  const auto& ea = law(a).events();
  const auto& eb = law(b).events();
  REQUIRE(ea.size() == eb.size());
  for (std::size_t k = 0; k < ea.size(); ++k) {
    CHECK(ea[k].step == eb[k].step);
    CHECK(ea[k].bond == eb[k].bond);
    CHECK(ea[k].sigma == eb[k].sigma);
  }
  const EnergyBalance xa = a.energy(), xb = b.energy();
  CHECK(xa.dissipated_damping == xb.dissipated_damping);
  CHECK(xa.dissipated_friction == xb.dissipated_friction);
  CHECK(xa.error() == xb.error());
}

} // namespace

TEST_CASE("A bonded packing resumed from a checkpoint continues bit for bit",
          "[checkpoint][bonds][threads]") {
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    for (const bool hdf5 : {false, true}) {
      INFO(threads << " threads, " << (hdf5 ? "HDF5" : "memory") << " archive");
      omp_set_num_threads(threads);
      auto ref = bonded_system(true);
      ref->run(40);
      const std::size_t broken_before =
          law(*ref).counts().broken_normal + law(*ref).counts().broken_shear;
      MemoryArchive mem;
      const fs::path file = scratch("resume") / "checkpoint.h5";
      if (hdf5) {
        auto a = Hdf5Archive::create(file);
        ref->save(*a);
        a->commit();
      } else {
        ref->save(mem);
      }
      ref->run(500);
      auto resumed = bonded_system(false);
      if (hdf5)
        resumed->load(*Hdf5Archive::open(file));
      else
        resumed->load(mem);
      resumed->run(500);
      // The test means something only if bonds break after the checkpoint
      // and the list was rebuilt (and re-sorted) in between.
      const BondCounts c = law(*ref).counts();
      INFO(broken_before << " broken at the checkpoint, " << c.broken_normal + c.broken_shear
                         << " at the end of " << law(*ref).bonds().size());
      CHECK(c.broken_normal + c.broken_shear > broken_before);
      CHECK(ref->neighbor_builds() > 2);
      check_same_state(*ref, *resumed);
    }
  }
  omp_set_num_threads(saved);
}

TEST_CASE("Loading into a differently set-up Simulation is refused", "[checkpoint]") {
  auto ref = bonded_system(true);
  MemoryArchive mem;
  ref->save(mem);
  Simulation plain; // Hertz-Mindlin without bonds
  plain.materials.add(Material{});
  CHECK_THAT(error_of([&] { plain.load(mem); }),
             Catch::Contains("saved with the pair law 'hertz-mindlin+parallel-bond'"));
}

// A view of rows (dem/selected_rows.h): the rows chosen, in the order
// chosen, across the blocks it reads them in, from memory and from a file
// alike; arrays of another length, scalars and strings as they are.
TEST_CASE("a view of rows reads the chosen rows of an archive", "[checkpoint][archive]") {
  constexpr std::size_t n = 3 * SelectedRows::kBlock + 17;
  std::vector<std::uint32_t> ids(n);
  std::vector<Vec3> x(n);
  for (std::size_t k = 0; k < n; ++k) {
    ids[k] = static_cast<std::uint32_t>(7 * k + 1);
    x[k] = {1.0 / static_cast<double>(k + 1), -static_cast<double>(k), 0.5};
  }
  const std::vector<double> short_array{1, 2, 3};
  const auto write = [&](StateArchive& a) {
    ArchiveScope s(a, "table");
    a.put("id", ids);
    a.put("x", x, "m");
    a.put("short", short_array);
    a.put_scalar("count", std::uint64_t{n});
    a.put_string("name", "grains");
  };
  // Unsorted, repeated, spread over every block, the last row included.
  const std::vector<std::size_t> rows{
      n - 1, 5, 2 * SelectedRows::kBlock + 3, 5, 0, SelectedRows::kBlock - 1, SelectedRows::kBlock};
  const auto check = [&](const StateArchive& base) {
    SelectedRows view(base);
    view.select("table/", n, rows);
    view.replace("table/given", std::vector<std::int32_t>{-4, 9});
    ArchiveScope s(view, "table");
    const auto got_ids = view.get_array<std::uint32_t>("id");
    const auto got_x = view.get_array<Vec3>("x");
    REQUIRE(got_ids.size() == rows.size());
    REQUIRE(got_x.size() == rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
      CHECK(got_ids[k] == 7 * rows[k] + 1);
      CHECK(std::memcmp(&got_x[k], &x[rows[k]], sizeof(Vec3)) == 0);
    }
    CHECK(view.size_of<std::uint32_t>("id") == rows.size());
    CHECK(view.get_array<double>("short") == short_array);
    CHECK(view.get_scalar<std::uint64_t>("count") == n);
    CHECK(view.get_string("name") == "grains");
    CHECK(view.get_array<std::int32_t>("given") == std::vector<std::int32_t>{-4, 9});
    CHECK(view.contains("given"));
    CHECK_THAT(error_of([&] { view.get_array<double>("given"); }),
               Catch::Contains("'table/given'"));
    CHECK_THAT(error_of([&] { view.put("id", ids); }), Catch::Contains("read-only"));
    // The archive's own blocks, as a long column is read in them.
    CHECK(base.get_range<std::uint32_t>("table/id", n - 2, 2) ==
          std::vector<std::uint32_t>{ids[n - 2], ids[n - 1]});
    CHECK_THAT(error_of([&] { base.get_range<std::uint32_t>("table/id", n - 1, 2); }),
               Catch::Contains("'table/id'"));
  };
  MemoryArchive memory;
  write(memory);
  check(memory);

  const fs::path file = scratch("rows") / "checkpoint.h5";
  {
    auto a = Hdf5Archive::create(file);
    write(*a);
    a->commit();
  }
  check(*Hdf5Archive::open(file));
  CHECK_THAT(error_of([&] { SelectedRows(memory).select("table/", n, {n}); }),
             Catch::Contains("beyond its"));
}
