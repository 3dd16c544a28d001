#pragma once
#include <string>
#include <vector>

namespace CLI { class App; }

namespace slosh {

// slosh study: every case of a study file (or the named ones) into one folder,
// resumable; DIR/summary.csv with one row per case (docs/studies.md).
struct StudyArgs {
  std::string study, out;
  std::vector<std::string> cases, overrides;
  int parallel_cases = 1;
  bool dry_run = false, no_progress = false;
};

void add_study_options(CLI::App& sub, StudyArgs& a);
int cmd_study(const StudyArgs& a);

}  // namespace slosh
