#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace slosh {

// One subcommand of slosh: its name and one-line help as `slosh --help` lists
// them, and a setup that adds its options to its CLI11 subcommand and returns
// the function that runs it once the command line is parsed (an exit code).
struct Subcommand {
  std::string name, help;
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

// A subcommand from its option struct, the function that adds the options
// (bound to one struct that lives as long as the returned runner) and the
// function that runs it.
template <class Args>
Subcommand make_subcommand(std::string name, std::string help, void (*add_options)(CLI::App&, Args&),
                           int (*run)(const Args&)) {
  return {std::move(name), std::move(help), [add_options, run](CLI::App& sub) -> std::function<int()> {
            auto args = std::make_shared<Args>();
            add_options(sub, *args);
            return [args, run] { return run(*args); };
          }};
}

// Every subcommand, in the order of `slosh --help`; each is defined beside
// its command.
Subcommand run_subcommand();
Subcommand bench_subcommand();
Subcommand validate_subcommand();
Subcommand plot_subcommand();
Subcommand draw_subcommand();
Subcommand convergence_subcommand();
Subcommand stability_subcommand();
Subcommand study_subcommand();
Subcommand report_subcommand();
Subcommand optimize_subcommand();
Subcommand tradeoff_subcommand();
Subcommand peaks_subcommand();
Subcommand theory_subcommand();
Subcommand extremes_subcommand();

// The command line as typed (argv joined, words with spaces quoted), for the
// provenance a command writes into its outputs; set once by main.
void set_command_line(int argc, char** argv);
const std::string& command_line();

// The options several subcommands share, each spelled once. The help text
// is the usual one unless a subcommand says more.
CLI::Option* add_out_option(CLI::App& sub, std::string& out, const std::string& help);  // --out, required
CLI::Option* add_set_option(CLI::App& sub, std::vector<std::string>& overrides,
                            const std::string& help = "override a scene key: key.path=value (repeatable)");
CLI::Option* add_case_option(CLI::App& sub, std::string& case_name, const std::string& help = "case of a study file");
CLI::Option* add_no_progress_flag(CLI::App& sub, bool& no_progress, const std::string& help = "no progress lines");
// --replicas N: the scene key ensemble.replicas (docs/ensembles.md).
CLI::Option* add_replicas_option(CLI::App& sub, int& replicas);
// The positional scene (or study) file, required and existing.
CLI::Option* add_scene_argument(CLI::App& sub, std::string& scene,
                                const std::string& help = "scene or study YAML file");

}  // namespace slosh
