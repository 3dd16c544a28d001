// slosh stability: the stiff and extreme scenes of the stability suite.
#include <cstdio>
#include <string>
#include <vector>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include "commands.hpp"
#include "studies/stability.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

struct StabilityArgs {
  std::string study, out;
  std::vector<std::string> overrides;
  double dx = 0.0, end_cap = 0.0;
  bool tiny = false, no_progress = false;
};

void add_stability_options(CLI::App& sub, StabilityArgs& a) {
  add_out_option(sub, a.out, "output folder: one folder per case, stability.{md,json}");
  sub.add_option("--study", a.study, "suite study file (default studies/stability/stability.yaml)")
      ->check(CLI::ExistingFile);
  sub.add_option("--dx", a.dx, "run every case at this spacing (fixed steps scaled with it)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--end-cap", a.end_cap, "cut every run to at most this simulated time, s")
      ->check(CLI::PositiveNumber);
  sub.add_flag("--tiny", a.tiny, "CI size: dx = 0.04 and runs cut to 0.5 s (unless --dx/--end-cap say otherwise)");
  add_set_option(sub, a.overrides, "override a key of every case: key.path=value (repeatable)");
  add_no_progress_flag(sub, a.no_progress);
}

int cmd_stability(const StabilityArgs& a) {
  studies::StabilityOptions opt;
  opt.study = a.study.empty() ? source_root() + "/studies/stability/stability.yaml" : a.study;
  opt.out = a.out;
  opt.dx = a.dx > 0 ? a.dx : (a.tiny ? 0.04 : 0.0);
  opt.end_cap = a.end_cap > 0 ? a.end_cap : (a.tiny ? 0.5 : 0.0);
  opt.overrides = a.overrides;
  opt.progress = !a.no_progress;
  const nlohmann::json table = studies::run_stability(opt);
  std::fputs(studies::stability_markdown(table).c_str(), stdout);
  return table["passed"].get<bool>() ? 0 : 4;
}

}  // namespace

Subcommand stability_subcommand() {
  return make_subcommand("stability", "run the stiff and extreme scenes: each completes or is caught",
                         add_stability_options, cmd_stability);
}

}  // namespace slosh
