// slosh tradeoff STUDY.yaml --out DIR: material against load. The study's
// search under each material budget, the paper's designs on the same axes,
// the front re-run at the fine dx (docs/tradeoff.md); resumed from
// DIR/journal.jsonl when run again.
#include <cstdio>
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include "optimize/study.hpp"
#include "optimize_cmd.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

struct TradeoffArgs {
  std::string study, out;
  std::vector<std::string> overrides;
  int replicas = 0;  // 0: as the study's base scene says
  bool no_progress = false;
};

void add_tradeoff_options(CLI::App& cmd, TradeoffArgs& a) {
  cmd.add_option("study", a.study, "trade-off study YAML (studies/optimize/tradeoff_*.yaml)")->required()->check(CLI::ExistingFile);
  add_out_option(cmd, a.out, "output folder: journal.jsonl, front.csv, front.json, designs.csv; an existing journal is resumed");
  add_set_option(cmd, a.overrides, "override a study key: key.path=value (repeatable), e.g. optimizer.max_evals=8");
  add_replicas_option(cmd, a.replicas);
  add_no_progress_flag(cmd, a.no_progress);
}

int cmd_tradeoff(const TradeoffArgs& a) {
  if (!optimize::is_tradeoff_file(a.study))
    throw std::runtime_error(fmt::format("{}: not a trade-off study (an optimization study with a 'tradeoff' key, "
                                         "docs/tradeoff.md); for an optimization use slosh optimize",
                                         a.study));
  const optimize::OptimizationStudy study = optimize::load_optimization_study(a.study, study_replicas(a.overrides, a.replicas));
  note_serial_under_mpi("tradeoff");
  optimize::StudyRunOptions opt;
  opt.out = a.out;
  StudyConsole console(a.no_progress);
  console.attach(opt);
  const nlohmann::json front = optimize::run_tradeoff(study, opt);
  console.clear();
  std::printf("outputs: %s/front.csv, front.json, designs.csv, journal.jsonl, recommended/\n", a.out.c_str());
  std::printf("report: slosh report %s --html\n", a.out.c_str());
  if (front["front"].empty()) {
    std::fprintf(stderr, "slosh: tradeoff: no feasible design completed (see %s/journal.jsonl)\n", a.out.c_str());
    return 4;
  }
  return 0;
}

}  // namespace

Subcommand tradeoff_subcommand() {
  return make_subcommand("tradeoff", "material against load: a design search per material budget, and its front",
                         add_tradeoff_options, cmd_tradeoff);
}

}  // namespace slosh
