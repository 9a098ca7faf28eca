// The corpus of bad input in tests/cli/bad: each file is refused before any
// work, with one line that names the file and what is wrong, a non-zero exit
// status, and no output directory.

#include "run_cemdem.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

using cemdem::testing::run_cemdem;
using cemdem::testing::scratch_dir;

namespace {
struct Case {
  const char* prm;
  const char* names; // the file the message must name
  const char* says;  // what the message must say
};

const Case corpus[] = {
    {"unknown_parameter.prm", "unknown_parameter.prm", "frobnicate"},
    {"wrong_type.prm", "wrong_type.prm", "end time"},
    {"out_of_range.prm", "out_of_range.prm", "friction"},
    {"poisson_out_of_range.prm", "poisson_out_of_range.prm", "poisson ratio"},
    {"unknown_subsection.prm", "unknown_subsection.prm", "Grian material"},
    {"unknown_scenario.prm", "unknown_scenario.prm", "scenario"},
    {"missing_particle_file.prm", "does_not_exist.csv", "cannot open"},
    {"bad_number.prm", "bad_number.csv:3", "'vx' is not a number"},
    {"nan.prm", "nan.csv:3", "'z' is not finite"},
    {"negative_radius.prm", "negative_radius.csv:3", "radius must be positive"},
    {"duplicate.prm", "duplicate.csv:4", "overlaps the one on line 2"},
    {"columns.prm", "columns.csv:3", "found 9"},
    {"time_step_too_large.prm", "time_step_too_large.prm", "above the stable limit"},
    {"bad_tracked.prm", "bad_tracked.prm", "tracked particles"},
    {"zero_normal.prm", "zero_normal.prm", "Wall 1/normal"},
    {"probe_density_scaling.prm", "probe_density_scaling.prm", "Integration/density scaling"},
    {"probe_snapshot_time.prm", "probe_snapshot_time.prm", "Shear wave probe/snapshot times"},
    {"probe_strains_order.prm", "probe_strains_order.prm", "probe at axial strains"},
    {"unknown_contact_law.prm", "unknown_contact_law.prm", "hooke"},
    {"linear_law_bonds.prm", "linear_law_bonds.prm", "Contact/law"},
    {"linear_law_restitution.prm", "linear_law_restitution.prm", "restitution coefficient"},
    {"denormal_poisson.prm", "denormal_poisson.prm", "'Grain material/poisson ratio'"},
    {"denormal_bond_stiffness.prm", "denormal_bond_stiffness.prm", "'Bonds/normal stiffness'"},
    {"denormal_bond_radius.prm", "denormal_bond_radius.prm", "'Bonds/radius'"},
    {"denormal_membrane_pressure.prm", "denormal_membrane_pressure.prm",
     "'Membrane case/pressure' = '1e-320'"},
    {"brace_value.prm", "brace_value.prm",
     "'Particles from file/end time' = '{1e-4|2e-4}': a '{' is deal.II's parameter-loop syntax"},
    {"far_coordinate.prm", "far_coordinate.csv:3",
     "column 'x' = 1e12 m is too far from the origin"},
    {"denormal_radius.prm", "denormal_radius.csv:3", "radius 1e-320 is not a physical value"},
    {"wall_inside.prm", "wall_inside.prm", "Walls/Wall 1 (point, normal): the sphere on line 2 of"},
    {"wall_cuts.prm", "on_floor.csv", "is cut by the wall by 0.0595 m"},
    {"zero_steps.prm", "zero_steps.prm", "'Particles from file/end time' = '0': a run of no step"},
    {"too_many_steps.prm", "too_many_steps.prm", "more than 1e12"},
    {"huge_velocity.prm", "huge_velocity.csv", "energy of the initial state is not finite"},
    {"membrane_thickness.prm", "membrane_thickness.prm: parameter",
     "'Membrane/thickness' = '-1': must be > 0 m"},
    {"membrane_time_step.prm", "membrane_time_step.prm: parameter",
     "'Membrane case/time step' = '1': exceeds the stable time step"},
    {"membrane_stretch_limit.prm", "membrane_stretch_limit.prm: parameter",
     "'Membrane case/stretch limit' = '0.5': must be finite and > 1"},
    {"triaxial_membrane.prm", "triaxial_membrane.prm: parameter",
     "'Membrane/poisson ratio' = '0.5': must lie in (-1, 0.5)"},
    // Particle files: every column, every kind of bad value.
    {"material_index.prm", "material_index.csv:3", "material must be an integer in [0, 1], got 7"},
    {"negative_material.prm", "negative_material.csv:3", "in [0, 1], got -1"},
    {"empty_particle_file.prm", "empty_particle_file.csv", "no particles in the file"},
    {"infinite_velocity.prm", "infinite_velocity.csv:3", "column 'vx' is not finite: 'inf'"},
    {"hex_number.prm", "hex_number.csv:3", "column 'x' is not a number: '0x1p-3'"},
    {"zero_radius.prm", "zero_radius.csv:3", "radius must be positive, got 0"},
    {"binary_junk.prm", "binary_junk.csv:3", "column 'x' is not a number"},
    // A row ending in ',' left its material out: refused, not material 0.
    {"trailing_comma.prm", "trailing_comma.csv:3", "column 'material' is empty"},
    // The parameter file's syntax.
    {"unterminated_subsection.prm", "unterminated_subsection.prm",
     "unequal numbers of 'subsection' and 'end'"},
    {"stray_end.prm", "Line <2> of file <", "no subsection to leave"},
    {"no_set_keyword.prm", "no_set_keyword.prm", "<scenario = membrane> could not be parsed"},
    {"fractional_count.prm", "fractional_count.prm",
     "value 1.5 for the entry named number of walls"},
    // Values out of their documented range, per scenario.
    {"negative_end_time.prm", "negative_end_time.prm", "value -1e-4 for the entry named end time"},
    {"negative_time_step.prm", "negative_time_step.prm", "entry named time step"},
    {"zero_density.prm", "zero_density.prm", "value 0 for the entry named density"},
    {"nan_parameter.prm", "nan_parameter.prm", "value nan for the entry named shear modulus"},
    {"triaxial_porosity.prm", "triaxial_porosity.prm", "'Triaxial/Specimen/porosity' = '0.9'"},
    {"triaxial_rings.prm", "triaxial_rings.prm", "value 0 for the entry named number of rings"},
    {"stage_type.prm", "stage_type.prm", "value squash for the entry named type"},
    {"negative_confining.prm", "negative_confining.prm", "entry named confining stress"},
    {"checkpoint_interval.prm", "checkpoint_interval.prm", "value -5 for the entry named interval"},
    // Found by fuzz_parameters: deal.II keeps any bytes, JSON needs UTF-8.
    {"latin1_file_name.prm", "latin1_file_name.prm",
     "the value of parameter 'Particles from file/particle file' is not UTF-8 text"},
};
} // namespace

TEST_CASE("bad input is refused with one line naming the file and the parameter", "[cli]") {
  const std::filesystem::path dir = std::filesystem::path(CEMDEM_SOURCE_DIR) / "tests/cli/bad";
  for (const Case& c : corpus) {
    INFO(c.prm);
    const auto out = scratch_dir(std::string("bad-") + c.prm);
    const auto r = run_cemdem("run " + (dir / c.prm).string() + " -q -o " + out.string());
    INFO(r.output);
    CHECK(r.status != 0);
    CHECK(r.output.find(c.names) != std::string::npos);
    CHECK(r.output.find(c.says) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

TEST_CASE("a missing parameter file and a bad override are refused", "[cli]") {
  const auto out = scratch_dir("bad-override");
  auto r = run_cemdem("run /nonexistent/case.prm -q -o " + out.string());
  CHECK(r.status != 0);
  CHECK(r.output.find("/nonexistent/case.prm") != std::string::npos);

  const std::string good =
      (std::filesystem::path(CEMDEM_SOURCE_DIR) / "cases/examples/two_sphere_impact.prm").string();
  r = run_cemdem("run " + good + " -q -o " + out.string() + " --set 'Grain material/friction=-2'");
  INFO(r.output);
  CHECK(r.status != 0);
  CHECK(r.output.find("friction") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));

  r = run_cemdem("run " + good + " -q -o " + out.string() + " --set 'Grain material/colour=red'");
  CHECK(r.status != 0);
  CHECK(r.output.find("colour") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));

  r = run_cemdem("run " + good + " -q -o " + out.string() + " --set 'Grian material/friction=1'");
  CHECK(r.status != 0);
  CHECK(r.output.find("no subsection 'Grian material'") != std::string::npos);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("a bad command line is refused in one line before anything is written", "[cli]") {
  const std::string good =
      (std::filesystem::path(CEMDEM_SOURCE_DIR) / "cases/examples/two_sphere_impact.prm").string();
  const auto out = scratch_dir("bad-command-line");
  const std::string source = CEMDEM_SOURCE_DIR;
  const std::pair<std::string, std::string> cases[] = {
      {"run " + good + " -q -o " + out.string() + " --threads abc", "--threads"},
      {"run -q -o " + out.string(), "case"},
      {"run " + good + " -q -o " + out.string() + " --frobnicate", "--frobnicate"},
      {"", "subcommand"},
      {"run " + good + " -q -o " + out.string() + " --stop-after-steps 10",
       "two_sphere_impact.prm: --restart and --stop-after-steps are for the scenario "
       "'particles from file' under mpirun only"},
      {"run " + source + "/cases/membrane/inflation.prm -q -o " + out.string() +
           " --stop-after-steps 10",
       "inflation.prm: --restart and --stop-after-steps are for the scenario 'triaxial' and, "
       "under mpirun, 'particles from file', not 'membrane'"},
      {"gap fidelity -q --reference " + source + "/cases/gap/reference_study_dem.csv --campaign " +
           source + "/cases/gap/campaign_study_quick.prm --runs-by " + source + "/README.md -o " +
           out.string(),
       "--runs-by: " + source + "/README.md is not an executable file"},
  };
  for (const auto& [args, says] : cases) {
    const auto r = run_cemdem(args);
    INFO(args << " -> " << r.output);
    CHECK(r.status == 1);
    CHECK(r.output.find(says) != std::string::npos);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // A value --set on the command line is checked like one in the file.
  const auto r = run_cemdem("run " + good + " -q -o " + out.string() +
                            " --set 'Grain material/poisson ratio=1e-320'");
  INFO(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("two_sphere_impact.prm") != std::string::npos);
  CHECK(r.output.find("'Grain material/poisson ratio'") != std::string::npos);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  CHECK_FALSE(std::filesystem::exists(out));
}

// JSON (summary.json, the checkpoint's identity) needs UTF-8: RFC 3629's
// forms are read, Latin-1, overlong forms and surrogates refused naming the
// entry, whether the value comes from the file or from --set.
TEST_CASE("parameter values must be UTF-8 text", "[cli]") {
  const std::string good =
      (std::filesystem::path(CEMDEM_SOURCE_DIR) / "cases/examples/two_sphere_impact.prm").string();
  const auto out = scratch_dir("utf8-values");
  const std::pair<std::string, bool> values[] = {
      {"donn\303\251es.csv", true},    // U+00E9, two bytes
      {"\342\202\254.csv", true},      // U+20AC, three bytes
      {"\360\237\230\200.csv", true},  // U+1F600, four bytes
      {"donn\351es.csv", false},       // Latin-1
      {"\300\257.csv", false},         // an overlong '/'
      {"\355\240\200.csv", false},     // a surrogate
      {"\364\220\200\200.csv", false}, // above U+10FFFF
      {"\342\202.csv", false},         // cut short
  };
  for (const auto& [value, utf8] : values) {
    const auto r = run_cemdem("run " + good + " -q -o " + out.string() +
                              " --set 'Particles from file/particle file=" + value + "'");
    INFO(value << " -> " << r.output);
    CHECK(r.status == 1);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK((r.output.find("the value of parameter 'Particles from file/particle file' is not "
                         "UTF-8 text") == std::string::npos) == utf8);
    if (utf8)
      CHECK(r.output.find("cannot open") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
}

// 30,000 copies of one sphere: the neighbor grid would list 4.5e8 pairs
// (std::bad_alloc); the check stops at the first pair, within 1 GB of address
// space (the libraries alone take about half of it).
TEST_CASE("a file of 30,000 coincident spheres is refused in bounded memory", "[cli]") {
  const auto dir = scratch_dir("coincident");
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "coincident.csv");
    csv << "x,y,z,radius,vx,vy,vz,wx,wy,wz\n";
    for (int k = 0; k < 30000; ++k)
      csv << "0,0,0,0.1,0,0,0,0,0,0\n";
    std::ofstream(dir / "coincident.prm")
        << "set scenario = particles from file\nsubsection Particles from file\n"
           "  set particle file = coincident.csv\nend\n";
  }
  const auto out = dir / "out";
  const auto r = run_cemdem("run " + (dir / "coincident.prm").string() + " -q -o " + out.string(),
                            "ulimit -v 1000000;");
  INFO(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("coincident.csv:3: this sphere overlaps the one on line 2") !=
        std::string::npos);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  CHECK_FALSE(std::filesystem::exists(out));
}
