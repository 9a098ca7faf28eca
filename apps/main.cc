// cemdem: the command-line program.
//
//   cemdem run CASE.prm [--output DIR] [--set section/param=value ...]
//              [--restart DIR/checkpoint.h5] [--stop-after-steps N]
//   cemdem analyze DIR [--at-strain LIST] [--output OUT]
//   cemdem print-parameters
//   cemdem bench [--packing FILE] [--particles N] [--steps M] [--threads T] [--bonds]
//   cemdem compare DIR_A DIR_B [--output REPORT_DIR] [--at-strain LIST]
//   cemdem gap diagnose --reference R.csv --campaign C.prm --output DIR [...]
//   cemdem gap twin --campaign C.prm --conditions R.csv --effect NAME=M --output T.csv
//   cemdem gap effects
//
// Every problem with the input is reported as one line naming the file and the
// parameter, before any output is written, and the exit status is non-zero.
// Exit status: 0 done, 1 error, 3 stopped by --stop-after-steps, 4 stopped by
// SIGINT or SIGTERM with a checkpoint (a second signal: 128 + signal at once),
// 5 an output could not be written (a full disk, a file-size limit, an I/O
// error; the last checkpoint is intact).

#include "analysis/analyze.h"
#include "apps/bench.h"
#include "apps/compare.h"
#include "apps/deal_parameters.h"
#include "apps/gap_command.h"
#include "apps/openmp_wait.h"
#include "apps/scenarios.h"
#include "dem/error.h"

#include <CLI/CLI.hpp>
#include <omp.h>

#include <filesystem>
#include <iostream>
#include <system_error>

namespace {
constexpr int kWriteFailed = 5;
}

int main(int argc, char** argv) {
  cemdem::settle_openmp_wait_policy(argv);
  CLI::App app{"cemdem: discrete-element triaxial and shear-wave tests on cemented sand"};
  app.require_subcommand(1);

  std::string case_file, output_dir;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "Run a case from a parameter file");
  run->add_option("case", case_file, "Parameter file (.prm)")->required();
  run->add_option("--output,-o", output_dir, "Output directory (default: out/<case name>)");
  run->add_option("--set", overrides, "Override a parameter: section/sub/name=value")->take_all();
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)");
  run->add_flag("--quiet,-q", quiet, "No progress line");
  std::string restart;
  std::uint64_t stop_after = 0;
  run->add_option("--restart", restart,
                  "Continue the run of CASE.prm from DIR/checkpoint.h5 (written every "
                  "'Checkpoint/interval' steps and at the end); give the file or DIR. The "
                  "output continues in DIR");
  run->add_option("--stop-after-steps", stop_after,
                  "Write a checkpoint at the first loop iteration at or after this simulation "
                  "step and exit with status 3 (for testing restarts; SIGINT or SIGTERM "
                  "write a checkpoint at the next step and exit with status 4)");

  std::string analyze_dir, analyze_output, at_strain;
  CLI::App* analyze = app.add_subcommand(
      "analyze", "Microscale analysis of a run's snapshots: fabric and force tensors, "
                 "spherical histograms, force statistics, local maps, breakage maps, wave field");
  analyze->add_option("dir", analyze_dir, "Output directory of a run (holds snapshots.h5)")
      ->required();
  analyze->add_option("--at-strain", at_strain,
                      "Comma-separated axial strains from the start of shear, as fractions "
                      "(0.01) or percent (1%): the nearest snapshots (default: every snapshot)");
  analyze->add_option("--output,-o", analyze_output, "Where to write (default: DIR/analysis)");

  CLI::App* print = app.add_subcommand("print-parameters",
                                       "Print every parameter with its default, unit and meaning");

  cemdem::BenchOptions bench_options;
  CLI::App* bench = app.add_subcommand(
      "bench", "Time the step loop on a dense packing at rest (particle-steps per second)");
  bench->add_option("--packing", bench_options.packing,
                    "LAMMPS/LIGGGHTS data file (atom_style granular, .xz allowed); "
                    "default: build a packing");
  bench->add_option("--particles", bench_options.particles, "Size of a built packing");
  bench->add_option("--steps", bench_options.steps, "Timed steps");
  bench->add_option("--threads", bench_options.threads, "OpenMP threads (default: all cores)");
  bench->add_flag("--bonds", bench_options.bonds,
                  "Bond every touching pair (the cemented kernel of the 5 % cases)");

  cemdem::CompareOptions compare_options;
  std::string dir_a, dir_b, report_dir;
  CLI::App* compare = app.add_subcommand(
      "compare", "Report two finished triaxial runs side by side (report.md and PNGs)");
  compare->add_option("dir_a", dir_a, "Output directory of run A")->required();
  compare->add_option("dir_b", dir_b, "Output directory of run B")->required();
  compare->add_option("--output,-o", report_dir,
                      "Report directory (default: compare_<name A>_vs_<name B>)");
  compare
      ->add_option("--at-strain", compare_options.at_strain,
                   "Axial strains of the radius profiles and breakage maps, comma-separated: "
                   "numbers (0.05 or 5%), peak, end")
      ->delimiter(',')
      ->capture_default_str();
  compare
      ->add_option("--dilation-window", compare_options.metrics.dilation_window,
                   "Axial-strain window of the dilation-rate fit [-] (0: row to row)")
      ->capture_default_str();

  cemdem::GapCommandOptions gap_options;
  CLI::App* gap = app.add_subcommand(
      "gap", "Sim-to-real gap: where a model misses reference data, which unmodelled effect "
             "causes it, how far adding it closes the gap on held-out data");
  gap->require_subcommand(1);
  CLI::App* diagnose = gap->add_subcommand("diagnose", "Diagnose a reference file's gap");
  diagnose->add_option("--reference", gap_options.reference, "Reference CSV (gap/README.md)")
      ->required();
  diagnose->add_option("--campaign", gap_options.campaign, "Campaign .prm: templates per test")
      ->required();
  diagnose->add_option("--effects", gap_options.effects,
                       "Comma-separated candidate effects (default: all; `cemdem gap effects`)");
  diagnose->add_option("--calibrate-on", gap_options.calibrate_on,
                       "Selection of rows to fit on, e.g. 'test=triaxial' (default: all rows "
                       "not held out)");
  diagnose->add_option("--hold-out", gap_options.hold_out,
                       "Selection of rows never used in the fit, e.g. 'cement_content=0.025'");
  diagnose->add_option("--jobs", gap_options.jobs, "Runs at once")->capture_default_str();
  diagnose->add_option("--cache", gap_options.cache, "Run cache (default: OUTPUT/runs)");
  diagnose->add_flag("--quiet,-q", gap_options.quiet, "No progress line");
  diagnose->add_option("--output,-o", gap_options.output, "Report directory")->required();
  CLI::App* twin = gap->add_subcommand(
      "twin", "Write a reference file from the model with hidden effects and noise");
  twin->add_option("--campaign", gap_options.campaign, "Campaign .prm")->required();
  twin->add_option("--conditions", gap_options.conditions,
                   "Reference CSV whose rows give the conditions and observables")
      ->required();
  twin->add_option("--effect", gap_options.twin_effects, "Hidden effect NAME=MAGNITUDE")
      ->take_all();
  twin->add_option("--noise", gap_options.noise, "Relative 1-sigma noise")->capture_default_str();
  twin->add_option("--seed", gap_options.seed, "Seed of the noise")->capture_default_str();
  twin->add_option("--replicates", gap_options.twin_replicates, "Twin specimens per value")
      ->capture_default_str();
  twin->add_option("--jobs", gap_options.jobs, "Runs at once")->capture_default_str();
  twin->add_option("--cache", gap_options.cache, "Run cache (default: beside OUTPUT, runs/)");
  twin->add_flag("--quiet,-q", gap_options.quiet, "No progress line");
  twin->add_option("--output,-o", gap_options.output, "Reference CSV to write")->required();
  CLI::App* effects = gap->add_subcommand("effects", "List the registered effects");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) // --help
      return app.exit(e);
    // CLI11's own report takes two lines; a bad command line is one, like bad input.
    std::cerr << "cemdem: error: " << e.what() << " (see cemdem --help)\n";
    return 1;
  }

  try {
    if (threads > 0)
      omp_set_num_threads(threads);
    if (*compare) {
      compare_options.dir_a = dir_a;
      compare_options.dir_b = dir_b;
      compare_options.output = report_dir;
      const cemdem::Comparison c = cemdem::prepare_comparison(compare_options);
      std::cout << "cemdem: report in " << cemdem::write_comparison(c).string() << "/report.md\n";
      return 0;
    }
    if (*gap) {
      if (*diagnose)
        return cemdem::run_gap_diagnose(gap_options, std::cout);
      if (*twin)
        return cemdem::run_gap_twin(gap_options, std::cout);
      if (*effects)
        return cemdem::run_gap_effects(std::cout);
    }
    cemdem::DealParameterSet prm;
    cemdem::declare_all_parameters(prm);
    if (*print) {
      prm.print(std::cout);
      return 0;
    }
    if (*bench)
      return cemdem::run_bench(bench_options);
    if (*analyze) {
      cemdem::analysis::AnalyzeOptions o;
      o.dir = analyze_dir;
      o.output = analyze_output;
      if (analyze->count("--at-strain") > 0)
        o.at_strain = cemdem::analysis::parse_strain_list(at_strain);
      cemdem::analysis::analyze(o, std::cout);
      return 0;
    }
    if (*run) {
      prm.parse(case_file, overrides);
      cemdem::RunOptions options;
      options.case_file = case_file;
      // A run directory stands for the checkpoint it holds.
      if (!restart.empty() && std::filesystem::is_directory(restart))
        restart = (std::filesystem::path(restart) / "checkpoint.h5").string();
      options.restart = restart;
      options.stop_after_steps = stop_after;
      options.overrides = overrides;
      options.output_dir = !output_dir.empty() ? std::filesystem::path(output_dir)
                           : !restart.empty()  ? std::filesystem::path(restart).parent_path()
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
    return e.exit_status();
  } catch (const cemdem::WriteError& e) {
    std::cerr << "cemdem: error: " << e.what() << '\n';
    return kWriteFailed;
  } catch (const std::system_error& e) {
    // A directory that cannot be made, a file that cannot be renamed
    // (std::filesystem): the same failure as a write's when the device says so.
    std::cerr << "cemdem: error: " << e.what() << '\n';
    return cemdem::is_write_failure(e.code()) ? kWriteFailed : 1;
  } catch (const std::exception& e) {
    std::cerr << "cemdem: error: " << cemdem::one_line_message(e) << '\n';
    return 1;
  }
  return 0;
}
