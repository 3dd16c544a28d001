// The staged output folder of a run (private to studies/src).
#pragma once

#include <filesystem>

namespace studies {

// A run's folder as one unit. The run writes into a hidden sibling,
// ".<name>.partial", and the finished folder takes the place of the old one
// in one rename (renameat2 RENAME_EXCHANGE, then the old one is removed), so
// that a kill, a full disk or an error at any moment leaves either the
// previous run's complete outputs or the new run's, never a mix of the two
// or a truncated file that a study's resume would trust. A kill leaves at
// most the hidden folder, which the next run into the same folder removes.
class StagedFolder {
 public:
  // Checks out (the final folder) and makes the hidden sibling to write into;
  // throws a one-line std::runtime_error naming the folder.
  // `marker`: the file that shows an existing folder is an earlier output of
  // the same writer (a run's summary.json; slosh extremes' extremes.json),
  // so it may be replaced whole.
  explicit StagedFolder(const std::filesystem::path& out, const char* marker = "summary.json");
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  ~StagedFolder();

  const std::filesystem::path& stage() const { return stage_; }

  // The staged folder takes the final one's place in one rename.
  void publish();

 private:
  std::filesystem::path final_, stage_;
  bool published_ = false;
};

}  // namespace studies
