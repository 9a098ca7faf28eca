// cemdem: the command-line program.
//
//   cemdem run CASE.prm [--output DIR] [--set section/param=value ...]
//              [--restart DIR/checkpoint.h5] [--stop-after-steps N]
//   cemdem print-parameters
//   cemdem bench [--packing FILE] [--particles N] [--steps M] [--threads T]
//
// Every problem with the input is reported as one line naming the file and the
// parameter, before any output is written, and the exit status is non-zero.

#include "apps/bench.h"
#include "apps/deal_parameters.h"
#include "apps/scenarios.h"
#include "dem/error.h"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"cemdem: discrete-element triaxial and shear-wave tests on cemented sand"};
  app.require_subcommand(1);

  std::string case_file, output_dir;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "Run a case from a parameter file");
  run->add_option("case", case_file, "Parameter file (.prm)")->required();
  run->add_option("--output,-o", output_dir, "Output directory (default: out/<case name>)");
  run->add_option("--set", overrides, "Override a parameter: section/sub/name=value")
      ->take_all();
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)");
  run->add_flag("--quiet,-q", quiet, "No progress line");
  std::string restart;
  std::uint64_t stop_after = 0;
  run->add_option("--restart", restart,
                  "Continue the run of CASE.prm from DIR/checkpoint.h5 (written every "
                  "'Checkpoint/interval' steps and at the end); the output continues in DIR");
  run->add_option("--stop-after-steps", stop_after,
                  "Write a checkpoint at the first loop iteration at or after this simulation "
                  "step and exit with status 3, as an interrupted run would (for testing "
                  "restarts)");

  CLI::App* print = app.add_subcommand(
      "print-parameters", "Print every parameter with its default, unit and meaning");

  cemdem::BenchOptions bench_options;
  CLI::App* bench = app.add_subcommand(
      "bench", "Time the step loop on a dense packing at rest (particle-steps per second)");
  bench->add_option("--packing", bench_options.packing,
                    "LAMMPS/LIGGGHTS data file (atom_style granular, .xz allowed); "
                    "default: build a packing");
  bench->add_option("--particles", bench_options.particles, "Size of a built packing");
  bench->add_option("--steps", bench_options.steps, "Timed steps");
  bench->add_option("--threads", bench_options.threads, "OpenMP threads (default: all cores)");

  CLI11_PARSE(app, argc, argv);

  try {
    if (threads > 0)
      omp_set_num_threads(threads);
    cemdem::DealParameterSet prm;
    cemdem::declare_all_parameters(prm);
    if (*print) {
      prm.print(std::cout);
      return 0;
    }
    if (*bench)
      return cemdem::run_bench(bench_options);
    if (*run) {
      prm.parse(case_file, overrides);
      cemdem::RunOptions options;
      options.case_file = case_file;
      options.restart = restart;
      options.stop_after_steps = stop_after;
      options.output_dir = !output_dir.empty() ? std::filesystem::path(output_dir)
                           : !restart.empty()
                               ? std::filesystem::path(restart).parent_path()
                               : std::filesystem::path("out") /
                                     std::filesystem::path(case_file).stem();
      if (options.output_dir.empty())
        options.output_dir = ".";
      options.parameters = nlohmann::json::parse(prm.json());
      options.progress = !quiet;
      cemdem::run_scenario(prm, options);
      std::cout << "cemdem: results in " << options.output_dir.string() << '\n';
    }
  } catch (const cemdem::Interrupted& e) {
    std::cerr << "cemdem: " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "cemdem: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
