#pragma once
#include <deque>
#include <filesystem>
#include <map>
#include <string>
#include <nlohmann/json.hpp>
#include "optimize/design_space.hpp"

// The journal: one JSON object per line, one line per finished evaluation,
// appended as it finishes (DIR/journal.jsonl). It is both the record of a
// study and its cache: a resumed study replays the optimizer from the start
// and takes every evaluation it finds here instead of running it again.
namespace optimize {

class Journal {
 public:
  // Reads an existing journal. A last line without its newline is what a
  // kill during a write leaves: it is dropped (and cut from the file), so the
  // next append starts on a clean line. Any other unreadable line is an error
  // naming the line. The file is created on the first append.
  explicit Journal(std::filesystem::path file, bool sync = true);

  // The entry with this "key", or nullptr.
  const nlohmann::json* find(const std::string& key) const;

  // Appends one entry (its "n" is set to its 1-based line number) with one
  // write of the whole line, then flushes it to disk (fsync unless sync is
  // off). Returns the entry as read back from its own text, so a fresh result
  // and a resumed one are the same bits.
  const nlohmann::json& append(nlohmann::json entry);

  // A deque: references handed out by find() and append() stay valid.
  const std::deque<nlohmann::json>& entries() const { return entries_; }
  std::size_t loaded() const { return loaded_; }     // entries found when opened
  bool dropped_partial_line() const { return dropped_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  bool sync_ = true;
  std::deque<nlohmann::json> entries_;
  std::map<std::string, std::size_t> index_;
  std::size_t loaded_ = 0;
  bool dropped_ = false;
};

// The journal's text for a layout's baffles: the scene's baffles list as one
// line of flow YAML (a record is enough to rebuild its scene: best.yaml).
std::string baffles_text(const Layout& layout);

// The layout a record describes (family, params, dims and baffles; not its
// plates, which the scene lays out again): a journalled design run again at
// another dx. Throws geometry::SceneError for baffles it cannot read.
Layout layout_of(const nlohmann::json& record);

}  // namespace optimize
