#include "convergence_cmd.hpp"

#include <cstdio>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include "commands.hpp"
#include "studies/convergence.hpp"

namespace slosh {

void add_convergence_options(CLI::App& sub, ConvergenceArgs& a) {
  sub.add_option("scene", a.scene, "scene or study YAML file")->required()->check(CLI::ExistingFile);
  sub.add_option("--out", a.out, "output folder: one folder per spacing, convergence.{csv,md,json}, error_vs_time.png")
      ->required();
  sub.add_option("--case", a.case_name, "case of a study file");
  sub.add_option("--set", a.overrides, "override a scene key: key.path=value (repeatable)");
  sub.add_option("--dx", a.dx, "spacings, comma-separated (default: the paper's 0.015,0.01,0.008,0.006,0.005)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  sub.add_option("--adaptive-dx", a.adaptive_dx, "also run the adaptive time step at this spacing")
      ->check(CLI::PositiveNumber);
  sub.add_flag("--no-progress", a.no_progress, "no progress line");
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
  const nlohmann::json table = studies::run_convergence(loader, opt);
  std::fputs(studies::convergence_markdown(table).c_str(), stdout);
  std::printf("written: %s/convergence.{csv,md,json}\n", a.out.c_str());
  for (const auto& r : table["rows"])
    if (r["status"] != "completed") return 3;
  return 0;
}

}  // namespace slosh
