#include "optimize/journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <fmt/format.h>
#include "sph/io.hpp"
#include <yaml-cpp/yaml.h>
#include "geometry/baffle.hpp"

namespace optimize {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

template <class T>
void put(json& j, const char* name, const std::optional<T>& v) {
  if (v) j[name] = *v;
}

template <class T>
std::optional<T> get_optional(const json& j, const char* name) {
  if (!j.contains(name) || j[name].is_null()) return std::nullopt;
  return j[name].get<T>();
}

}  // namespace

// The keys, their presence and their number types are the journal's format:
// a resumed study compares lines written by earlier versions bit for bit.
json to_json(const EvaluationRecord& r) {
  json j = json::object();
  j["n"] = r.n;
  j["key"] = r.key;
  put(j, "run_key", r.run_key);
  j["kind"] = r.kind;
  j["fidelity"] = to_string(r.fidelity);
  put(j, "label", r.label);
  put(j, "space", r.space);
  put(j, "start", r.start);
  put(j, "search_n", r.search_n);
  put(j, "repaired_from", r.repaired_from);
  put(j, "model", r.model);
  j["family"] = r.family;
  j["params"] = r.params;
  j["dims"] = r.dims;
  j["baffles"] = r.baffles;
  j["material"] = {{"area", r.material.area}, {"length", r.material.length}};
  j["constraints"] = r.constraints;
  j["status"] = to_string(r.status);
  put(j, "reason", r.reason);
  put(j, "scene_hashes", r.scene_hashes);
  put(j, "parts", r.parts);
  put(j, "members", r.members);
  if (!r.notes.empty()) j["notes"] = r.notes;
  j["objective"] = r.objective ? json(*r.objective) : json(nullptr);
  put(j, "objective_ci95", r.objective_ci95);
  put(j, "ratios", r.ratios);
  put(j, "per_excitation", r.per_excitation);
  j["value"] = r.value ? json(*r.value) : json(nullptr);
  j["seconds"] = r.seconds;
  put(j, "guarded", r.guarded);
  put(j, "finished", r.finished);
  put(j, "same_run_as", r.same_run_as);
  return j;
}

EvaluationRecord record_from_json(const json& j) {
  EvaluationRecord r;
  r.n = j.value("n", 0);
  r.key = j.at("key").get<std::string>();
  r.run_key = get_optional<std::string>(j, "run_key");
  r.kind = j.value("kind", "");
  r.fidelity = j.value("fidelity", "") == to_string(Fidelity::fine) ? Fidelity::fine : Fidelity::search;
  r.label = get_optional<std::string>(j, "label");
  r.space = get_optional<int>(j, "space");
  r.start = get_optional<int>(j, "start");
  r.search_n = get_optional<int>(j, "search_n");
  r.repaired_from = get_optional<NamedValues>(j, "repaired_from");
  r.model = get_optional<NamedValues>(j, "model");
  r.family = j.value("family", "");
  r.params = j.value("params", NamedValues{});
  r.dims = j.value("dims", NamedValues{});
  r.baffles = j.value("baffles", "[]");
  if (j.contains("material")) r.material = {j["material"].value("area", 0.0), j["material"].value("length", 0.0)};
  r.constraints = j.value("constraints", NamedValues{});
  if (j.contains("status")) r.status = parse_status(j["status"].get<std::string>());
  r.reason = get_optional<std::string>(j, "reason");
  r.scene_hashes = get_optional<std::vector<std::string>>(j, "scene_hashes");
  r.parts = get_optional<Parts>(j, "parts");
  r.members = get_optional<std::vector<Parts>>(j, "members");
  r.notes = j.value("notes", std::vector<std::string>{});
  r.objective = get_optional<double>(j, "objective");
  r.objective_ci95 = get_optional<double>(j, "objective_ci95");
  r.ratios = get_optional<NamedValues>(j, "ratios");
  r.per_excitation = get_optional<NamedValues>(j, "per_excitation");
  r.value = get_optional<double>(j, "value");
  r.seconds = j.value("seconds", 0.0);
  r.guarded = get_optional<long>(j, "guarded");
  r.finished = get_optional<std::string>(j, "finished");
  r.same_run_as = get_optional<int>(j, "same_run_as");
  return r;
}

std::string named_values_text(const NamedValues& values) { return json(values).dump(); }

Journal::Journal(fs::path file, bool sync) : file_(std::move(file)), sync_(sync) {
  std::error_code ec;
  if (!fs::exists(file_, ec)) return;
  std::ifstream in(file_, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("journal {}: cannot read", file_.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0, line_no = 0, good_end = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    ++line_no;
    if (nl == std::string::npos) {
      // A kill mid-write leaves the start of a line and no newline.
      dropped_ = true;
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (line.empty()) {
      good_end = pos;
      continue;
    }
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(fmt::format("journal {}:{}: not a JSON object ({}); the journal is damaged",
                                           file_.string(), line_no, e.what()));
    }
    if (!j.is_object() || !j.contains("key"))
      throw std::runtime_error(fmt::format("journal {}:{}: not a journal entry (no 'key')", file_.string(), line_no));
    // A field of the wrong type or an unknown status is damage too (found by
    // fuzz_journal: such a line escaped as std::invalid_argument or a JSON
    // type error, not the journal's one-line error).
    try {
      entries_.push_back(record_from_json(j));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("journal {}:{}: not a journal entry ({}); the journal is damaged",
                                           file_.string(), line_no, e.what()));
    }
    index_.emplace(entries_.back().key, entries_.size() - 1);
    good_end = pos;
  }
  loaded_ = entries_.size();
  if (dropped_) fs::resize_file(file_, good_end);
}

const EvaluationRecord* Journal::find(const std::string& key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &entries_[it->second];
}

const EvaluationRecord& Journal::append(EvaluationRecord entry) {
  entry.n = static_cast<int>(entries_.size() + 1);
  const std::string line = to_json(entry).dump() + "\n";
  const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("journal {}: cannot open ({})", file_.string(), std::strerror(errno)));
  // One write of the whole line: a reader, or a kill, sees all of it or a
  // prefix without its newline, never a line mixed with another.
  struct stat before {};
  const bool sized = ::fstat(fd, &before) == 0;
  if (const int err = sph::io::write_all(fd, line)) {
    // A full disk takes part of the line: cut it off again, so that the
    // journal ends with a whole line however the writes go on. Should the
    // cut fail too, the next load drops the line (it has no newline).
    [[maybe_unused]] const int cut = sized ? ::ftruncate(fd, before.st_size) : 0;
    ::close(fd);
    throw std::runtime_error(fmt::format("journal {}: write failed ({})", file_.string(), std::strerror(err)));
  }
  if (sync_) ::fdatasync(fd);
  ::close(fd);
  entries_.push_back(record_from_json(nlohmann::json::parse(line)));
  index_.emplace(entries_.back().key, entries_.size() - 1);
  return entries_.back();
}

void Journal::reorder_tail(std::size_t start, const std::vector<std::size_t>& order,
                           std::map<const EvaluationRecord*, const EvaluationRecord*>& moved) {
  const std::size_t end = entries_.size();
  if (order.size() != end - start) throw std::logic_error("Journal::reorder_tail: not a permutation of the tail");
  std::vector<EvaluationRecord> tail;
  std::map<int, int> new_n;  // old n -> new n, tail entries
  for (std::size_t i = 0; i < order.size(); ++i) {
    tail.push_back(entries_[order[i]]);
    new_n[entries_[order[i]].n] = static_cast<int>(start + i + 1);
    moved[&entries_[order[i]]] = &entries_[start + i];
  }
  for (EvaluationRecord& e : tail) {
    e.n = new_n.at(e.n);
    if (e.same_run_as && new_n.count(*e.same_run_as)) e.same_run_as = new_n.at(*e.same_run_as);
  }
  // A run that ran in the tail belongs to its first entry in the new order:
  // in a serial search that is the one that ran it, the rest reuse it.
  std::map<int, std::size_t> at;  // n -> position in tail
  for (std::size_t i = 0; i < tail.size(); ++i) at[tail[i].n] = i;
  std::map<int, std::vector<std::size_t>> group;  // runner's n -> the tail entries of its run, new order
  for (std::size_t i = 0; i < tail.size(); ++i) {
    const int runner = tail[i].same_run_as.value_or(tail[i].n);
    if (at.count(runner)) group[runner].push_back(i);
  }
  for (auto& [runner, members] : group) {
    EvaluationRecord& was = tail[at.at(runner)];
    EvaluationRecord& first = tail[members.front()];
    if (&was == &first) continue;
    const double seconds = was.seconds;
    const auto finished = was.finished;
    for (const std::size_t i : members) {
      tail[i].same_run_as = first.n;
      tail[i].seconds = 0.0;
    }
    first.same_run_as.reset();
    first.seconds = seconds;
    first.finished = finished;
  }
  std::string text;
  for (std::size_t i = 0; i < start; ++i) text += to_json(entries_[i]).dump() + "\n";
  for (const EvaluationRecord& e : tail) text += to_json(e).dump() + "\n";
  sph::io::write_text_atomic(file_, text);
  for (std::size_t i = 0; i < tail.size(); ++i) {
    entries_[start + i] = std::move(tail[i]);
    index_[entries_[start + i].key] = start + i;
  }
}

std::string baffles_text(const Layout& layout) {
  YAML::Emitter e;
  e << YAML::Flow << (layout.written.IsSequence() ? layout.written : geometry::baffles_yaml(layout.baffles));
  return e.c_str();
}

Layout layout_of(const EvaluationRecord& record) {
  Layout l;
  l.family = record.family;
  l.params.assign(record.params.begin(), record.params.end());
  l.dims.assign(record.dims.begin(), record.dims.end());
  try {
    l.written = YAML::Load(record.baffles);
  } catch (const YAML::Exception& e) {
    // Found by fuzz_journal: a damaged baffles text escaped as yaml-cpp's exception.
    std::string shown = record.baffles.substr(0, 80);
    std::replace_if(shown.begin(), shown.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    throw geometry::SceneError(fmt::format("journal entry {}: baffles '{}' are not YAML ({})", record.n, shown, e.msg));
  }
  l.baffles = geometry::read_baffles(l.written);
  return l;
}

}  // namespace optimize
