#include "subcommand.hpp"

#include <CLI/CLI.hpp>
#include "optimize_cmd.hpp"

namespace slosh {

CLI::Option* add_out_option(CLI::App& sub, std::string& out, const std::string& help) {
  return sub.add_option("--out", out, help)->required();
}

CLI::Option* add_set_option(CLI::App& sub, std::vector<std::string>& overrides, const std::string& help) {
  return sub.add_option("--set", overrides, help);
}

CLI::Option* add_case_option(CLI::App& sub, std::string& case_name, const std::string& help) {
  return sub.add_option("--case", case_name, help);
}

CLI::Option* add_no_progress_flag(CLI::App& sub, bool& no_progress, const std::string& help) {
  // --quiet is the name batch users look for; both turn the progress lines off.
  return sub.add_flag("--no-progress,--quiet", no_progress, help);
}

CLI::Option* add_replicas_option(CLI::App& sub, int& replicas) {
  return sub
      .add_option("--replicas", replicas,
                  "run each scene as an ensemble of N members, initial positions jittered by a seeded "
                  "1e-4 dx (ensemble.replicas; docs/ensembles.md)")
      ->check(CLI::Range(1, 1000));
}

CLI::Option* add_scene_argument(CLI::App& sub, std::string& scene, const std::string& help) {
  return sub.add_option("scene", scene, help)->required()->check(CLI::ExistingFile);
}

// optimize_cmd.cpp keeps its own option function: the table binds it here.
Subcommand optimize_subcommand() {
  return make_subcommand("optimize", "search baffle designs with NLopt under a material budget (docs/optimize.md)",
                         add_optimize_options, cmd_optimize);
}

}  // namespace slosh

namespace slosh {

namespace {
std::string& command_line_text() {
  static std::string text;
  return text;
}
}  // namespace

void set_command_line(int argc, char** argv) {
  std::string& s = command_line_text();
  s.clear();
  for (int i = 0; i < argc; ++i) {
    const std::string w = i == 0 ? std::string("slosh") : std::string(argv[i]);
    if (!s.empty()) s += ' ';
    s += w.find_first_of(" \t'\"") == std::string::npos ? w : "'" + w + "'";
  }
}

const std::string& command_line() { return command_line_text(); }

}  // namespace slosh
