#pragma once
#include <string>
#include <vector>

namespace CLI { class App; }
namespace optimize { struct StudyRunOptions; }

namespace slosh {

// slosh optimize: the baffle design optimizer (docs/optimize.md).
struct OptimizeArgs {
  std::string study, out;
  std::vector<std::string> overrides;
  int replicas = 0;  // 0: as the study's base scene says
  bool no_progress = false;
};
void add_optimize_options(CLI::App& cmd, OptimizeArgs& a);
int cmd_optimize(const OptimizeArgs& a);
// Under MPI, how little of this command fans out (yet): one line on stderr.
void note_serial_under_mpi(const char* command);
// --replicas N of optimize and tradeoff, as the study override it stands for.
std::vector<std::string> study_replicas(std::vector<std::string> overrides, int replicas);

// The console of slosh optimize and slosh tradeoff: a line per evaluation and
// stage on stdout, and on a terminal (unless --quiet) the one status line,
// redrawn on stderr and cleared before each line and at the end.
class StudyConsole {
 public:
  explicit StudyConsole(bool no_progress);
  ~StudyConsole();
  // Sets opt's log and status (and its command line, for the provenance).
  void attach(optimize::StudyRunOptions& opt);
  // Clears the status line (before the command's last lines).
  void clear();

 private:
  bool tty_ = false, shown_ = false;
};

}  // namespace slosh
