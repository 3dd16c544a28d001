// slosh: command-line front end. Each subcommand is a thin layer over the
// libraries; errors are one line on stderr and a non-zero exit.
#include <omp.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include "commands.hpp"
#include "convergence_cmd.hpp"
#include "stability_cmd.hpp"
#include "theory_cmd.hpp"
#include "peaks_cmd.hpp"
#include "draw.hpp"
#include "optimize_cmd.hpp"
#include "plot_cmd.hpp"
#include "report_cmd.hpp"
#include "study_cmd.hpp"

int main(int argc, char** argv) {
  CLI::App app{"slosh: 2D SPH sloshing in rolling tanks, and baffle design"};
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);

  slosh::RunArgs run_args;
  auto* run = app.add_subcommand("run", "run one scene (or one case of a study) and write its outputs");
  run->add_option("scene", run_args.scene, "scene or study YAML file")->required()->check(CLI::ExistingFile);
  run->add_option("--out", run_args.out, "output folder")->required();
  run->add_option("--case", run_args.case_name, "case of a study file to run");
  run->add_option("--set", run_args.overrides, "override a scene key: key.path=value (repeatable)");
  run->add_flag("--no-progress", run_args.no_progress, "no progress line");

  slosh::BenchArgs bench_args;
  auto* bench = app.add_subcommand("bench", "particle-steps per second on case 1 at 1 and 2 threads");
  bench->add_option("--scene", bench_args.scene, "scene to time (default: the paper's case 1)");
  bench->add_option("--steps", bench_args.steps, "steps per repetition")->check(CLI::PositiveNumber);
  bench->add_option("--repeat", bench_args.repeat, "repetitions (the median is reported)")->check(CLI::PositiveNumber);
  bench->add_option("--threads-list", bench_args.threads, "thread counts to time");
  bench->add_option("--json", bench_args.json, "also write the results as JSON here");
  bench->add_flag("--scaling", bench_args.scaling, "also time tanks of about 1e3 to 1e6 particles");
  bench->add_option("--warm", bench_args.warm, "time case 1 from its sloshing state at this simulated time, s")
      ->check(CLI::NonNegativeNumber);

  slosh::ValidateArgs val_args;
  auto* validate = app.add_subcommand("validate", "run the paper's case 1 and print its Table 1 beside ours");
  validate->add_option("--scene", val_args.scene, "case 1 scene (default studies/paper/case01.yaml)");
  validate->add_option("--out", val_args.out, "output folder (default out/case01)");
  validate->add_option("--set", val_args.overrides, "override a scene key: key.path=value (repeatable)");
  validate->add_flag("--reuse", val_args.reuse, "reuse a finished run in the output folder if its scene matches");
  validate->add_option("--plot", val_args.plot, "write a PNG of the P1 history here");

  slosh::PlotArgs plot_args;
  auto* plot = app.add_subcommand("plot", "plot columns of run outputs (CSV) against time on one figure (PNG)");
  slosh::add_plot_options(*plot, plot_args);

  slosh::DrawArgs draw_args;
  auto* draw = app.add_subcommand("draw", "draw a scene's layout to scale, or a snapshot coloured by pressure (PNG)");
  slosh::add_draw_options(*draw, draw_args);

  slosh::ConvergenceArgs conv_args;
  auto* convergence = app.add_subcommand("convergence", "run a scene at several spacings: error against run time");
  slosh::add_convergence_options(*convergence, conv_args);

  slosh::StabilityArgs stab_args;
  auto* stability = app.add_subcommand("stability", "run the stiff and extreme scenes: each completes or is caught");
  slosh::add_stability_options(*stability, stab_args);

  slosh::StudyArgs study_args;
  auto* study = app.add_subcommand("study", "run every case of a study into one folder, resumably, with a summary CSV");
  slosh::add_study_options(*study, study_args);

  slosh::ReportArgs report_args;
  auto* report = app.add_subcommand("report", "the paper's Tables 3 and 4 from finished study folders (markdown, CSV)");
  slosh::add_report_options(*report, report_args);
  slosh::OptimizeArgs opt_args;
  auto* optimize = app.add_subcommand("optimize", "search baffle designs with NLopt under a material budget (docs/optimize.md)");
  slosh::add_optimize_options(*optimize, opt_args);

  slosh::PeaksArgs peaks_args;
  auto* peaks = app.add_subcommand("peaks", "a finished run's impact peaks again at other filter cut-offs (no rerun)");
  slosh::add_peaks_options(*peaks, peaks_args);

  slosh::TheoryArgs theory_args;
  auto* theory = app.add_subcommand("theory", "linear potential-flow pressures at a rolling scene's probes (no SPH)");
  slosh::add_theory_options(*theory, theory_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (threads > 0) omp_set_num_threads(threads);
  try {
    if (*run) return slosh::cmd_run(run_args);
    if (*bench) return slosh::cmd_bench(bench_args);
    if (*validate) return slosh::cmd_validate(val_args);
    if (*draw) return slosh::cmd_draw(draw_args);
    if (*plot) return slosh::cmd_plot(plot_args);
    if (*convergence) return slosh::cmd_convergence(conv_args);
    if (*stability) return slosh::cmd_stability(stab_args);
    if (*study) return slosh::cmd_study(study_args);
    if (*report) return slosh::cmd_report(report_args);
    if (*optimize) return slosh::cmd_optimize(opt_args);
    if (*theory) return slosh::cmd_theory(theory_args);
    if (*peaks) return slosh::cmd_peaks(peaks_args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
