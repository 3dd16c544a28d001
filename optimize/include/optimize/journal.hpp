#pragma once
#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "optimize/design_space.hpp"
#include "optimize/evaluator.hpp"

// The journal: one JSON object per line, one line per finished evaluation,
// appended as it finishes (DIR/journal.jsonl). It is both the record of a
// study and its cache: a resumed study replays the optimizer from the start
// and takes every evaluation it finds here instead of running it again.
namespace optimize {

using NamedValues = std::map<std::string, double>;

// One journal line: what was evaluated, and what became of it. An optional
// field is one a line may lack (absent, or null for objective and value);
// the rest every line has.
struct EvaluationRecord {
  int n = 0;                                   // 1-based line number
  std::string key;                             // the cache key: fidelity, layout, evaluator key or verdict
  std::optional<std::string> run_key;          // the run itself ("fidelity|evaluator key"); runs only
  std::string kind;                            // reference, design, compare, fine
  Fidelity fidelity = Fidelity::search;
  std::optional<std::string> label;            // compared case or re-run rank
  std::optional<int> space, start;             // search: which design space and start
  std::optional<int> search_n;                 // fine re-run: the search record it repeats
  std::optional<NamedValues> repaired_from;    // search: the point asked for, when a repair moved it
  // The surrogate search: the batch the design ran in (0: the initial
  // design) and what its model said when it proposed it (expected_improvement;
  // predicted_min and predicted_sd of its minimum).
  std::optional<NamedValues> model;
  std::string family;
  NamedValues params, dims;
  std::string baffles;                         // baffles_text()
  MaterialUse material;
  NamedValues constraints;
  Status status = Status::ok;
  std::optional<std::string> reason;
  std::optional<std::vector<std::string>> scene_hashes;
  std::optional<Parts> parts;
  std::optional<std::vector<Parts>> members;   // an ensemble's members' own parts (parts is their mean)
  std::vector<std::string> notes;              // written only when there are some
  std::optional<double> objective;             // null: not ok, or not scored
  std::optional<double> objective_ci95;        // an ensemble's: the 95 % interval of its members' own objectives
  std::optional<NamedValues> ratios, per_excitation;
  std::optional<double> value;                 // what the optimizer saw
  double seconds = 0.0;
  std::optional<long> guarded;                 // particles the solid guard moved in the run, when known
  std::optional<std::string> finished;         // UTC time the run ended
  std::optional<int> same_run_as;              // n of the record whose run this one reuses
};

// The journal's one writer and one reader of a record's JSON.
nlohmann::json to_json(const EvaluationRecord& record);
EvaluationRecord record_from_json(const nlohmann::json& j);
// Named values as the journal writes them (an invalid verdict's key hashes this text).
std::string named_values_text(const NamedValues& values);

class Journal {
 public:
  // Reads an existing journal. A last line without its newline is what a
  // kill during a write leaves: it is dropped (and cut from the file), so the
  // next append starts on a clean line. Any other unreadable line is an error
  // naming the line. The file is created on the first append.
  explicit Journal(std::filesystem::path file, bool sync = true);

  // The entry with this key, or nullptr.
  const EvaluationRecord* find(const std::string& key) const;

  // Appends one entry (its n is set to its 1-based line number) with one
  // write of the whole line, then flushes it to disk (fsync unless sync is
  // off). Returns the entry as read back from its own text, so a fresh result
  // and a resumed one are the same bits.
  const EvaluationRecord& append(EvaluationRecord entry);

  // Puts the entries from `start` on into `order` (a permutation of the
  // indices start .. size-1): renumbered, each run's first entry in the new
  // order made the one that ran it (same_run_as and seconds moved to match),
  // and the file rewritten whole (a temporary file renamed over it). What
  // searches that ran at once appended in the order they finished becomes
  // the order a serial search appends (Evaluations::concurrently). Entries
  // stay where they are in memory, so a reference now names the entry moved
  // there; `moved` maps each old address to the entry's new one.
  void reorder_tail(std::size_t start, const std::vector<std::size_t>& order,
                    std::map<const EvaluationRecord*, const EvaluationRecord*>& moved);
  // A deque: references handed out by find() and append() stay valid.
  const std::deque<EvaluationRecord>& entries() const { return entries_; }
  std::size_t loaded() const { return loaded_; }     // entries found when opened
  bool dropped_partial_line() const { return dropped_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  bool sync_ = true;
  std::deque<EvaluationRecord> entries_;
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
Layout layout_of(const EvaluationRecord& record);

}  // namespace optimize
