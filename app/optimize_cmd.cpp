// slosh optimize STUDY.yaml --out DIR: run an optimization study to the end,
// or resume it from DIR/journal.jsonl.
#include "optimize_cmd.hpp"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include "optimize/study.hpp"
#include "studies/cluster.hpp"
#include "subcommand.hpp"

namespace slosh {

void add_optimize_options(CLI::App& cmd, OptimizeArgs& a) {
  cmd.add_option("study", a.study, "optimization study YAML (studies/optimize/*.yaml)")->required()->check(CLI::ExistingFile);
  cmd.add_option("--out", a.out, "output folder: journal.jsonl, best.yaml, summary.json, summary.csv; an existing journal is resumed")
      ->required();
  cmd.add_option("--set", a.overrides, "override a study key: key.path=value (repeatable), e.g. optimizer.max_evals=8");
  add_replicas_option(cmd, a.replicas);
  cmd.add_flag("--no-progress,--quiet", a.no_progress, "no progress line on the terminal");
}

StudyConsole::StudyConsole(bool no_progress) : tty_(!no_progress && ::isatty(::fileno(stderr))) {}
StudyConsole::~StudyConsole() { clear(); }

void StudyConsole::clear() {
  if (!shown_) return;
  std::fprintf(stderr, "\r\033[K");
  shown_ = false;
}

void StudyConsole::attach(optimize::StudyRunOptions& opt) {
  opt.command = command_line();
  opt.log = [this](const std::string& line) {
    clear();
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  };
  if (tty_)
    opt.status = [this](const std::string& line) {
      std::fprintf(stderr, "\r\033[K%s", line.c_str());
      std::fflush(stderr);
      shown_ = true;
    };
}

void note_serial_under_mpi(const char* command) {
  if (studies::cluster::farming())
    std::fprintf(stderr,
                 "slosh: note: %s over %d ranks: the design spaces are searched at once, and an evaluation's runs "
                 "(excitations, replicas), a gp batch's designs, the comparisons and the fine re-runs go out "
                 "together; the starts of one space and a trade-off's budgets stay in order (docs/cluster.md)\n",
                 command, studies::cluster::size());
}

std::vector<std::string> study_replicas(std::vector<std::string> overrides, int replicas) {
  // Every scene of the study is the base scene with its study keys merged
  // on: the ensemble's size set there reaches every design, compared case
  // and bare-tank run (docs/ensembles.md).
  if (replicas > 0) overrides.push_back(fmt::format("base.ensemble.replicas={}", replicas));
  return overrides;
}

int cmd_optimize(const OptimizeArgs& a) {
  // Everything that can refuse the input is checked here, before the output
  // folder is touched.
  if (optimize::is_tradeoff_file(a.study))
    throw std::runtime_error(fmt::format("{}: a trade-off study (it has a 'tradeoff' key): run slosh tradeoff {} --out DIR",
                                         a.study, a.study));
  const optimize::OptimizationStudy study = optimize::load_optimization_study(a.study, study_replicas(a.overrides, a.replicas));
  note_serial_under_mpi("optimize");
  optimize::StudyRunOptions opt;
  opt.out = a.out;
  StudyConsole console(a.no_progress);
  console.attach(opt);
  const nlohmann::json summary = optimize::run_study(study, opt);
  console.clear();
  std::printf("outputs: %s/journal.jsonl, summary.json, summary.csv%s\n", a.out.c_str(),
              summary["best"].is_null() ? "" : ", best.yaml");
  if (summary["best"].is_null()) {
    std::fprintf(stderr, "slosh: optimize: no feasible design completed (see %s/journal.jsonl)\n", a.out.c_str());
    return 4;
  }
  return 0;
}

}  // namespace slosh
