// slosh convergence: one scene at several spacings; accuracy against run time.
#include <cstdio>
#include <string>
#include <vector>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include "commands.hpp"
#include "studies/convergence.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

struct ConvergenceArgs {
  std::string scene, out, case_name;
  std::vector<std::string> overrides;
  std::vector<double> dx = {0.015, 0.01, 0.008, 0.006, 0.005};  // the paper's five spacings
  double adaptive_dx = 0.0;
  bool no_progress = false;
};

void add_convergence_options(CLI::App& sub, ConvergenceArgs& a) {
  add_scene_argument(sub, a.scene);
  add_out_option(sub, a.out, "output folder: one folder per spacing, convergence.{csv,md,json}, error_vs_time.png");
  add_case_option(sub, a.case_name);
  add_set_option(sub, a.overrides);
  sub.add_option("--dx", a.dx, "spacings, comma-separated (default: the paper's 0.015,0.01,0.008,0.006,0.005)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  sub.add_option("--adaptive-dx", a.adaptive_dx, "also run the adaptive time step at this spacing")
      ->check(CLI::PositiveNumber);
  add_no_progress_flag(sub, a.no_progress);
}

int cmd_convergence(const ConvergenceArgs& a) {
  studies::ConvergenceOptions opt;
  opt.dx = a.dx;
  opt.adaptive_dx = a.adaptive_dx;
  opt.out = a.out;
  opt.progress = !a.no_progress;
  const auto loader = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> o = a.overrides;
    o.insert(o.end(), extra.begin(), extra.end());
    return load_scene_or_case(a.scene, a.case_name, o);
  };
  opt.document = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> o = a.overrides;
    o.insert(o.end(), extra.begin(), extra.end());
    return scene_document_or_case(a.scene, a.case_name, o).text;
  };
  opt.base_dir = scene_document_or_case(a.scene, a.case_name, a.overrides).base_dir;
  const nlohmann::json table = studies::run_convergence(loader, opt);
  std::fputs(studies::convergence_markdown(table).c_str(), stdout);
  std::printf("written: %s/convergence.{csv,md,json}\n", a.out.c_str());
  for (const auto& r : table["rows"])
    if (r["status"] != "completed") return 3;
  return 0;
}

}  // namespace

Subcommand convergence_subcommand() {
  return make_subcommand("convergence", "run a scene at several spacings: error against run time",
                         add_convergence_options, cmd_convergence);
}

}  // namespace slosh
