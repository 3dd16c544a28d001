// The options of slosh run and slosh validate; what they do is in commands.cpp.
#include <CLI/CLI.hpp>
#include "commands.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

void add_run_options(CLI::App& sub, RunArgs& a) {
  add_scene_argument(sub, a.scene);
  add_out_option(sub, a.out, "output folder");
  add_case_option(sub, a.case_name, "case of a study file to run");
  add_set_option(sub, a.overrides);
  add_replicas_option(sub, a.replicas);
  add_no_progress_flag(sub, a.no_progress);
}

void add_validate_options(CLI::App& sub, ValidateArgs& a) {
  sub.add_option("--scene", a.scene, "case 1 scene (default studies/paper/case01.yaml)");
  sub.add_option("--out", a.out, "output folder (default out/case01)");
  add_set_option(sub, a.overrides);
  sub.add_flag("--reuse", a.reuse, "reuse a finished run in the output folder if its scene matches");
  sub.add_option("--plot", a.plot, "write a PNG of the P1 history here");
}

}  // namespace

Subcommand run_subcommand() {
  return make_subcommand("run", "run one scene (or one case of a study) and write its outputs", add_run_options,
                         cmd_run);
}

Subcommand validate_subcommand() {
  return make_subcommand("validate", "run the paper's case 1 and print its Table 1 beside ours", add_validate_options,
                         cmd_validate);
}

}  // namespace slosh
