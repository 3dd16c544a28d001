// The evaluation cache: each evaluation checked, looked up in the journal,
// run (also from several searches at once) and journalled. The search that
// asks for them is search.cpp.
#include "optimize/evaluations.hpp"

#include "studies/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <fmt/format.h>
#include "studies/cluster.hpp"
#include "studies/scene_record.hpp"

namespace optimize {

namespace {

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

Parts parts_of(const EvaluationRecord& rec) { return rec.parts ? *rec.parts : Parts{}; }

}  // namespace

Evaluations::Evaluations(Evaluator& evaluator, Journal& journal, ObjectiveSpec objective, PenaltySpec penalty,
                         double tolerance)
    : ev_(evaluator), journal_(journal), objective_(std::move(objective)), penalty_(penalty), tol_(tolerance) {
  for (const auto& e : journal_.entries()) index_run(e);
}

void Evaluations::index_run(const EvaluationRecord& rec) {
  // Completed and unstable runs are what the scene gives; a run that threw
  // (a full disk, say) may not be, and is run again when asked for.
  if (rec.run_key && (rec.status == Status::ok || rec.status == Status::unstable)) runs_.emplace(*rec.run_key, &rec);
}

namespace {

// Where this thread's journal entries go in the serial order: the path of
// concurrently() tasks it is running ({task} at the top, {task, at, sub} in a
// nested call made at the task's entry `at`; {-1} outside any), and how many
// entries it has appended on that path.
thread_local std::vector<int> tl_path{-1};
thread_local int tl_seq = 0;

}  // namespace

void Evaluations::touched(const EvaluationRecord& rec) {
  if (!in_section_) return;
  std::vector<int> tag = tl_path;
  tag.push_back(tl_seq++);
  section_touched_.emplace(static_cast<std::size_t>(rec.n - 1), std::move(tag));  // the first touch stays
}

Evaluations::Moved Evaluations::concurrently(const std::vector<std::function<void()>>& tasks) {
  Moved moved;
  bool nested = false;
  {
    std::lock_guard<std::mutex> g(mu_);
    nested = in_section_;
    if (!nested) {
      in_section_ = true;
      section_start_ = journal_.entries().size();
      section_touched_.clear();
    }
  }
  if (nested) {
    // A task's own independent evaluations (a surrogate batch in one of
    // several spaces searched at once): side by side as well, their entries
    // put, when the enclosing section ends, where a serial run appends
    // them: inside the task's, sub-task by sub-task.
    const std::vector<int> path = tl_path;
    const int at = tl_seq++;
    std::vector<std::function<void()>> sub;
    for (std::size_t k = 0; k < tasks.size(); ++k)
      sub.push_back([&, k] {
        tl_path = path;
        tl_path.push_back(at);
        tl_path.push_back(static_cast<int>(k));
        tl_seq = 0;
        tasks[k]();
      });
    std::exception_ptr error;
    try {
      studies::cluster::concurrently(sub);
    } catch (...) {
      error = std::current_exception();
    }
    tl_path = path;
    tl_seq = at + 1;
    if (error) std::rethrow_exception(error);
    return moved;
  }
  std::vector<std::function<void()>> tagged;
  for (std::size_t k = 0; k < tasks.size(); ++k)
    tagged.push_back([&, k] {
      tl_path = {static_cast<int>(k)};
      tl_seq = 0;
      tasks[k]();
      tl_path = {-1};
    });
  std::exception_ptr error;
  try {
    studies::cluster::concurrently(tagged);
  } catch (...) {
    error = std::current_exception();
  }
  std::lock_guard<std::mutex> g(mu_);
  in_section_ = false;
  // The serial order: task by task, each in its own order, from the first
  // entry the tasks were handed. A resumed section finds the entries a
  // killed one left in the order they finished; they are the journal's
  // tail with what it appends now, and go into that order too. Should an
  // entry the tasks did not touch lie among them (a journal of another
  // study), only what was appended now is ordered. Done even when a task
  // failed, so the journal a resume reads is the one a serial run would
  // have left as far as it went.
  const std::size_t end = journal_.entries().size();
  std::size_t lo = section_start_;
  if (!section_touched_.empty() && section_touched_.begin()->first < lo &&
      section_touched_.size() == end - section_touched_.begin()->first)
    lo = section_touched_.begin()->first;
  std::vector<std::size_t> order;
  for (std::size_t i = lo; i < end; ++i) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return section_touched_.at(a) < section_touched_.at(b); });
  bool same = true;
  for (std::size_t i = 0; i < order.size(); ++i) same = same && order[i] == lo + i;
  if (!same) {
    journal_.reorder_tail(lo, order, moved.to);
    runs_.clear();
    for (const auto& e : journal_.entries()) index_run(e);
  }
  if (error) std::rethrow_exception(error);
  return moved;
}

std::optional<double> Evaluations::objective_interval(const EvaluationRecord& rec) const {
  const auto s = objective_spread(rec);
  return s ? std::optional<double>(s->ci95) : std::nullopt;
}

std::optional<studies::Spread> Evaluations::objective_spread(const EvaluationRecord& rec) const {
  const auto it = reference_parts_.find(to_string(rec.fidelity));
  if (!rec.members || rec.members->size() < 2 || it == reference_parts_.end()) return std::nullopt;
  // Each member scored on its own against the bare tank's (mean) parts: the
  // spread of the objective itself, with the correlation of its terms kept.
  std::vector<double> v;
  for (const Parts& m : *rec.members) v.push_back(score(objective_, m, it->second).value);
  return studies::spread(v);
}

double Evaluations::objective_of(const EvaluationRecord& rec) const {
  const auto it = reference_parts_.find(to_string(rec.fidelity));
  if (it == reference_parts_.end()) throw std::logic_error("objective_of: no reference at this fidelity");
  return score(objective_, parts_of(rec), it->second).value;
}

std::optional<Score> Evaluations::score_of(const EvaluationRecord& rec) const {
  const auto it = reference_parts_.find(to_string(rec.fidelity));
  if (it == reference_parts_.end() || rec.status != Status::ok) return std::nullopt;
  return score(objective_, parts_of(rec), it->second);
}

const EvaluationRecord& Evaluations::reference(Fidelity f) {
  const Result r = evaluate(bare_layout(), {}, f, "reference");
  const EvaluationRecord& rec = *r.record;
  if (rec.status != Status::ok)
    throw std::runtime_error(fmt::format("the tank without baffles at {} fidelity did not complete ({}: {}); every "
                                         "objective part is normalised by it",
                                         to_string(f), to_string(rec.status), rec.reason.value_or("")));
  reference_parts_[to_string(f)] = parts_of(rec);
  // Every normaliser must be there and positive: checked once, here.
  score(objective_, parts_of(rec), parts_of(rec));
  return rec;
}

namespace {

// A record's description of what is evaluated: the layout, its material and
// constraint values, and the caller's extra fields.
EvaluationRecord describe(const Layout& layout, const std::vector<ConstraintValue>& cs, Fidelity f,
                          const std::string& kind, const RecordExtras& extra) {
  EvaluationRecord rec;
  rec.kind = kind;
  rec.fidelity = f;
  rec.family = layout.family;
  rec.params = NamedValues(layout.params.begin(), layout.params.end());
  rec.dims = NamedValues(layout.dims.begin(), layout.dims.end());
  rec.baffles = baffles_text(layout);
  rec.material = material_of(layout);
  for (const auto& c : cs) rec.constraints[c.name] = c.value;
  rec.label = extra.label;
  rec.space = extra.space;
  rec.start = extra.start;
  rec.search_n = extra.search_n;
  rec.repaired_from = extra.repaired_from;
  rec.model = extra.model;
  if (extra.constraints) rec.constraints = *extra.constraints;
  if (extra.material) rec.material = *extra.material;
  return rec;
}

// An outcome as a journalled run of the same scene recorded it.
Outcome outcome_of_record(const EvaluationRecord& same) {
  Outcome o;
  o.status = same.status;
  o.reason = same.reason.value_or("");
  o.parts = parts_of(same);
  o.member_parts = same.members.value_or(std::vector<Parts>{});
  o.scene_hashes = same.scene_hashes.value_or(std::vector<std::string>{});
  o.notes = same.notes;
  o.guarded = same.guarded;
  return o;
}

}  // namespace

Evaluations::Result Evaluations::finish_invalid(EvaluationRecord rec, const Layout& layout, const std::string& reason,
                                                double value) {
  // Invalid points are rechecked every time (it is cheap, and a changed dx
  // or clearance must not be served an old verdict); the key carries the
  // verdict so the journal holds each once.
  rec.key = fmt::format("{}|{}|invalid:{}", to_string(rec.fidelity), layout.text(),
                        studies::fnv1a_hex(reason + named_values_text(rec.constraints)));
  rec.status = Status::invalid;
  rec.reason = reason;
  rec.objective.reset();
  rec.value = value;
  rec.seconds = 0.0;
  Result res;
  std::lock_guard<std::mutex> g(mu_);
  const EvaluationRecord* have = journal_.find(rec.key);
  res.fresh = have == nullptr;
  res.record = have ? have : &journal_.append(std::move(rec));
  touched(*res.record);
  res.value = value;
  ++invalid;
  if (on_result) on_result(res);
  return res;
}

Outcome Evaluations::run(const Layout& layout, Fidelity f) {
  Outcome o;
  try {
    o = ev_.evaluate(layout, f);
  } catch (const std::exception& e) {
    // A run that throws is one bad point, not the end of the study.
    o.status = Status::failed;
    o.reason = e.what();
  }
  for (const auto& [q, v] : o.parts)
    if (o.status == Status::ok && !std::isfinite(v)) {
      o.status = Status::failed;
      o.reason = fmt::format("quantity {} is not finite", q);
    }
  if (o.status != Status::ok) o.parts.clear();
  return o;
}

void Evaluations::record_outcome(EvaluationRecord& rec, const Outcome& o, bool reused) const {
  const std::string fid = to_string(rec.fidelity);
  rec.scene_hashes = o.scene_hashes;
  rec.status = o.status;
  if (!o.reason.empty()) rec.reason = o.reason;
  rec.parts = o.parts;
  if (!o.member_parts.empty()) rec.members = o.member_parts;
  rec.notes = o.notes;
  rec.guarded = o.guarded;
  rec.seconds = reused ? 0.0 : o.seconds;
  rec.finished = now_utc();
  rec.objective.reset();
  if (o.status == Status::ok) {
    if (rec.kind == "reference") {
      rec.objective = 1.0;
    } else if (reference_parts_.count(fid)) {
      const Score s = score(objective_, o.parts, reference_parts_.at(fid));
      rec.objective = s.value;
      rec.objective_ci95 = objective_interval(rec);  // rec.members is set above
      rec.ratios = s.ratios;
      if (s.per_excitation.size() > 1) rec.per_excitation = s.per_excitation;
    }
  }
  rec.value = o.status == Status::ok ? rec.objective : std::optional<double>(penalty_.failed);
}


Evaluations::Result Evaluations::evaluate(const Layout& layout, const std::vector<ConstraintValue>& cs, Fidelity f,
                                          const std::string& kind, const RecordExtras& extra) {
  EvaluationRecord rec = describe(layout, cs, f, kind, extra);
  const std::string fid = to_string(f);
  if (const ConstraintValue* w = worst_violation(cs, tol_)) {
    double violation = 0.0;
    for (const auto& c : cs) violation += std::max(0.0, c.value);
    return finish_invalid(std::move(rec), layout, fmt::format("constraint {} = {:.4g} > 0: {}", w->name, w->value, w->detail),
                          penalty_.infeasible + penalty_.slope * violation);
  }
  std::string evkey;
  try {
    evkey = ev_.resolve(layout, f);
  } catch (const InvalidDesign& e) {
    return finish_invalid(std::move(rec), layout, e.what(), penalty_.infeasible);
  }
  const std::string key = fmt::format("{}|{}|{}", fid, layout.text(), evkey);
  // The run itself is named by the evaluator's key alone: the paper's case 10
  // and the design (1.0 D, 0.6 m) are one scene, run once.
  const std::string run_key = fmt::format("{}|{}", fid, evkey);
  Result res;
  std::unique_lock<std::mutex> g(mu_);
  const EvaluationRecord* same = nullptr;
  const EvaluationRecord* have = look_up(key, run_key, g, same);
  if (!have) {
    have = &journal_outcome(std::move(rec), layout, key, run_key, same, g, res);
  } else {
    res.cache_hit = true;
    ++cache_hits;
  }
  res.record = have;
  touched(*have);
  res.ran = true;
  res.ok = have->status == Status::ok;
  res.value = res.ok ? (kind == "reference" ? 1.0 : objective_of(*have)) : penalty_.failed;
  if (!res.ok) ++failed;
  if (on_result) on_result(res);
  return res;
}

const EvaluationRecord* Evaluations::look_up(const std::string& key, const std::string& run_key,
                                             std::unique_lock<std::mutex>& g, const EvaluationRecord*& same) {
  while (true) {
    if (const EvaluationRecord* have = journal_.find(key)) return have;
    const auto it = runs_.find(run_key);
    same = it != runs_.end() ? it->second : nullptr;
    if (same || !running_.count(run_key)) return nullptr;
    run_done_.wait(g);  // another search is running this scene: its result serves both
  }
}

const EvaluationRecord& Evaluations::journal_outcome(EvaluationRecord rec, const Layout& layout, const std::string& key,
                                                     const std::string& run_key, const EvaluationRecord* same,
                                                     std::unique_lock<std::mutex>& g, Result& res) {
  Outcome o;
  if (same) {
    o = outcome_of_record(*same);
  } else {
    running_.insert(run_key);
    g.unlock();
    o = run(layout, rec.fidelity);  // catches what the run throws
    g.lock();
    running_.erase(run_key);
    run_done_.notify_all();
  }
  if (same) rec.same_run_as = same->n;
  rec.key = key;
  rec.run_key = run_key;
  record_outcome(rec, o, same != nullptr);
  const EvaluationRecord& have = journal_.append(std::move(rec));
  index_run(have);
  if (same) {
    res.cache_hit = true;
    ++cache_hits;
  } else {
    res.fresh = true;
    ++fresh_runs;
    fresh_seconds += o.seconds;
  }
  return have;
}

}  // namespace optimize
