// slosh: command-line front end. Each subcommand is a thin layer over the
// libraries (subcommand.hpp lists them); errors are one line on stderr and a
// non-zero exit.
#include <omp.h>

#include <cstdio>
#include <exception>
#include <functional>
#include <utility>
#include <vector>
#include <CLI/CLI.hpp>
#include "studies/cluster.hpp"
#include "subcommand.hpp"

namespace {

// In the order of `slosh --help`.
std::vector<slosh::Subcommand> subcommands() {
  using namespace slosh;
  return {run_subcommand(),       bench_subcommand(),     validate_subcommand(),    plot_subcommand(),
          draw_subcommand(),      convergence_subcommand(), stability_subcommand(), study_subcommand(),
          report_subcommand(),    optimize_subcommand(),  tradeoff_subcommand(),    peaks_subcommand(),
          theory_subcommand(),    extremes_subcommand()};
}

}  // namespace

namespace {

// Under MPI every rank parses the same command line (so that --threads and
// bad options act alike everywhere); rank 0 runs the command, the others
// serve it the runs it farms out (docs/cluster.md), and all finalize.
int run_command(const std::vector<std::pair<const CLI::App*, std::function<int()>>>& commands) {
  namespace cluster = studies::cluster;
  if (cluster::rank() > 0) {
    cluster::serve();
    return 0;
  }
  try {
    for (const auto& [sub, run] : commands)
      if (*sub) return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slosh: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  studies::cluster::init(&argc, &argv);
  slosh::set_command_line(argc, argv);
  CLI::App app{"slosh: 2D SPH sloshing in rolling tanks, and baffle design"};
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
  std::vector<std::pair<const CLI::App*, std::function<int()>>> commands;
  for (const slosh::Subcommand& c : subcommands()) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    commands.emplace_back(sub, c.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = studies::cluster::rank() == 0 ? app.exit(e) : e.get_exit_code();
    studies::cluster::finalize();
    return rc;
  }
  // Under MPI each rank runs one case at a time: one thread unless told.
  if (threads > 0) omp_set_num_threads(threads);
  else if (studies::cluster::size() > 1) omp_set_num_threads(1);
  const int rc = run_command(commands);
  studies::cluster::finalize();
  return rc;
}
