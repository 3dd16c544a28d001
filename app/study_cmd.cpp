// slosh study: a thin layer over studies::run_cases, which owns the rules for
// what is reused and what is rerun. Every case of a study file (or the named
// ones) into one folder, resumable; DIR/summary.csv with one row per case
// (docs/studies.md).
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include "studies/envelope.hpp"
#include "studies/study_file.hpp"
#include "studies/study_runner.hpp"
#include "commands.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

namespace fs = std::filesystem;

struct StudyArgs {
  std::string study, out;
  std::vector<std::string> cases, overrides;
  int parallel_cases = 1;
  int replicas = 0;
  bool dry_run = false, no_progress = false;
};

void add_study_options(CLI::App& sub, StudyArgs& a) {
  sub.add_option("study", a.study, "study YAML file (study, base, cases)")->required()->check(CLI::ExistingFile);
  add_out_option(sub, a.out, "output folder: DIR/<case>/ per case, DIR/summary.csv");
  sub.add_option("--case", a.cases, "run only this case (repeatable; default: every case)");
  add_set_option(sub, a.overrides, "override a scene key of every case: key.path=value (repeatable)");
  sub.add_option("--parallel-cases", a.parallel_cases,
                 "cases run at the same time, each with max(1, threads / N) OpenMP threads")
      ->check(CLI::PositiveNumber);
  add_replicas_option(sub, a.replicas);
  sub.add_flag("--dry-run", a.dry_run, "say which cases would be skipped or run; write nothing");
  add_no_progress_flag(sub, a.no_progress, "no progress line within a case");
}

int cmd_study(const StudyArgs& a) {
  if (!studies::is_study_file(a.study))
    throw std::runtime_error(fmt::format("{} is a scene file, not a study file (a study has the top-level keys study, "
                                         "base and cases); run a scene with slosh run",
                                         a.study));
  const studies::Study st = studies::load_study(a.study);
  // Checked before anything runs: a bad envelope is bad input.
  const std::optional<studies::EnvelopeSpec> envelope = studies::read_envelope(st);
  studies::StudyRunOptions opt;
  opt.out = a.out;
  opt.cases = a.cases;
  // The linear screen (envelope.screen) leaves out the conditions it judged
  // to excite little, for every design.
  if (envelope && !envelope->screen.empty()) {
    std::vector<std::string> wanted, dropped;
    for (const auto& c : envelope->screen)
      if (!c.kept) dropped.push_back(fmt::format("{} ({:.2g})", c.condition, c.fraction));
    const std::vector<std::string> names = a.cases.empty() ? st.designs : a.cases;
    for (const auto& n : names)
      for (const auto& c : studies::cases_of(st, n)) {
        const auto it = std::find(st.case_names.begin(), st.case_names.end(), c);
        // An unknown name stays, so that the runner names the choices.
        if (it == st.case_names.end() ||
            envelope->kept(st.conditions[st.condition_of[static_cast<std::size_t>(it - st.case_names.begin())]].name))
          wanted.push_back(c);
      }
    std::printf("screen: %zu of %zu condition(s) run; below %.3g of the largest linear wall force: %s\n",
                envelope->screen.size() - dropped.size(), envelope->screen.size(), envelope->screen_below,
                dropped.empty() ? "none" : fmt::format("{}", fmt::join(dropped, ", ")).c_str());
    if (wanted.empty()) {
      std::printf("screen: every selected case is screened out; nothing to run\n");
      return 0;
    }
    opt.cases = wanted;
  }
  opt.overrides = with_replicas(a.overrides, a.replicas);
  opt.parallel_cases = a.parallel_cases;
  // Cases side by side share the cores; one case alone keeps --threads as given.
  if (a.parallel_cases > 1) opt.threads_per_case = std::max(1, omp_get_max_threads() / a.parallel_cases);
  opt.dry_run = a.dry_run;
  opt.progress = !a.no_progress;
  const auto t0 = std::chrono::steady_clock::now();
  const studies::StudyRunResult r = studies::run_cases(st, opt);
  if (a.dry_run) return r.busy > 0 ? 4 : 0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("study %s: %zu case(s): %d ran, %d skipped, %d busy, %d unstable in %.1f s; summary %s\n",
              st.name.c_str(), r.cases.size(), r.ran, r.skipped, r.busy, r.unstable, wall, r.summary_csv.c_str());
  if (fs::exists(r.summary_csv.parent_path() / "ensemble.csv"))
    std::printf("ensembles: %s (replica means and 95%% intervals)\n", (r.summary_csv.parent_path() / "ensemble.csv").c_str());
  if (envelope) {
    const studies::EnvelopeTable t = studies::envelope_table(st, *envelope, a.out);
    studies::write_envelope(t, a.out);
    std::size_t scored = 0;
    for (const auto& d : t.designs) scored += d.weighted ? 1 : 0;
    std::printf("envelope: %s (%zu of %zu design(s) scored under all %zu conditions)\n",
                (fs::path(a.out) / "envelope.csv").c_str(), scored, t.designs.size(), t.conditions.size());
  }
  std::vector<std::string> unstable, busy;
  for (const auto& c : r.cases) {
    if (c.status == "unstable") unstable.push_back(c.name);
    if (c.action == "busy") busy.push_back(c.name);
  }
  // An incomplete study outranks an unstable case: its summary is not final.
  if (!busy.empty()) {
    std::fprintf(stderr, "slosh: %zu case(s) busy, being written by another process (%s): rerun when they finish\n",
                 busy.size(), fmt::format("{}", fmt::join(busy, ", ")).c_str());
    return 4;
  }
  if (!unstable.empty()) {
    std::fprintf(stderr, "slosh: %zu case(s) unstable (%s): see their summary.json diagnosis\n", unstable.size(),
                 fmt::format("{}", fmt::join(unstable, ", ")).c_str());
    return 3;
  }
  return 0;
}

}  // namespace

Subcommand study_subcommand() {
  return make_subcommand("study", "run every case of a study into one folder, resumably, with a summary CSV", add_study_options, cmd_study);
}

}  // namespace slosh
