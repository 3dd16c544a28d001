// The trade-off driver (docs/tradeoff.md): the study's search under each
// material budget, the compared designs, the fine re-runs, and the front.
// Every evaluation goes through the one journal of the trade-off, so a design
// met under two budgets runs once, and a killed trade-off started again
// replays to where it stopped.
#include <algorithm>
#include <functional>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <fmt/format.h>
#include "driver_parts.hpp"
#include "optimize/pareto.hpp"
#include "optimize/sph_evaluator.hpp"
#include "optimize/study.hpp"
#include "sph/csv.hpp"
#include "sph/io.hpp"

namespace optimize {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace detail;

namespace {

struct BudgetSearch {
  Budget budget;
  std::vector<std::string> searched, without_feasible;  // families
  SearchOutcome outcome;
  std::vector<int> history;   // journal n of each completed design the search met, in its order
};

// The space searched under a larger budget: it starts from the best design of
// its family the smaller budgets' searches completed (a continuation along
// the front: that design is feasible here, and the search goes on from it
// rather than repeating the same first steps). Designs are matched to the
// space by family and free parameter names.
DesignSpace warm_started(const DesignSpace& sp, const Evaluations& ev, const std::vector<BudgetSearch>& done) {
  const EvaluationRecord* best = nullptr;
  for (const auto& bs : done)
    for (const EvaluationRecord* r : bs.outcome.ranked) {
      if (r->family != sp.family) continue;
      const bool same_space = std::all_of(sp.free.begin(), sp.free.end(), [&](const Param& p) { return r->params.count(p.name); });
      if (same_space && (!best || ev.objective_of(*r) < ev.objective_of(*best))) best = r;
    }
  DesignSpace out = sp;
  if (best)
    for (Param& p : out.free) p.start = std::clamp(best->params.at(p.name), p.lo, p.hi);
  return out;
}

// One design on the material-score plane: a searched design or a compared one.
struct Point {
  const EvaluationRecord* search = nullptr;
  const EvaluationRecord* fine = nullptr;   // its re-run at the fine dx, when there is one
  std::string source;                      // design | paper
  std::string label;                       // the paper case's name; "" for searched designs
  bool on_front = false;
  std::vector<std::string> recommended_for;  // budget labels
  std::optional<int> dominated_by;           // a compared design: the front design (journal n) that beats it
  bool on_plane = true;                      // false: a compared design that is a searched one's run again
};

struct Front {
  std::vector<Point> points;        // searched designs (distinct runs) then the compared ones
  std::vector<std::size_t> front;   // indices into points, by ascending material
  std::map<std::string, std::size_t> recommended;  // budget label -> point
  double rms_resolution = NAN;      // RMS of |fine - search| over the re-run designs
};

// Every completed searched design, once each (a design met again under a
// later budget is the same journal record).
std::vector<Point> searched_points(const std::vector<BudgetSearch>& searches) {
  std::vector<Point> pts;
  std::set<int> seen;
  for (const auto& bs : searches)
    for (const EvaluationRecord* r : bs.outcome.ranked)
      if (seen.insert(r->same_run_as.value_or(r->n)).second) pts.push_back({r, nullptr, "design", "", false, {}, {}});
  std::stable_sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.search->n < b.search->n; });
  return pts;
}

// The compared designs that completed, as points. One that is the same run
// as a searched design (the search met the paper's layout) is that point
// again: it is listed, but stands on the plane once, as the searched design.
void add_compared(const OptimizationStudy& st, const std::vector<const EvaluationRecord*>& compare, Front& f) {
  std::set<int> runs;
  for (const Point& p : f.points) runs.insert(p.search->same_run_as.value_or(p.search->n));
  for (std::size_t k = 0; k < st.compare.size(); ++k)
    if (compare[k]->status == Status::ok) {
      Point p{compare[k], nullptr, "paper", st.compare[k].name, false, {}, {}};
      p.on_plane = !runs.count(compare[k]->same_run_as.value_or(compare[k]->n));
      f.points.push_back(p);
    }
}

// A budget's recommended design: the best known design within it, whichever
// way it was found: searched under any budget (a cheap design met while
// searching a larger budget counts for the smaller one too) or one of the
// paper's compared designs scored in the same scene at the same dx.
void recommend(const std::vector<BudgetSearch>& searches, const std::vector<std::size_t>& on_plane,
               const std::vector<TradeoffPoint>& plane, Front& f) {
  const double tol = 1.0 + 1e-9;
  for (const auto& bs : searches) {
    std::optional<std::size_t> best;  // into plane
    for (std::size_t j = 0; j < plane.size(); ++j)
      if (plane[j].material <= bs.budget.area * tol && (!best || plane[j].score < plane[*best].score)) best = j;
    if (best) {
      f.recommended[bs.budget.label] = on_plane[*best];
      f.points[on_plane[*best]].recommended_for.push_back(bs.budget.label);
    }
  }
}

// The front over every design scored in the same scene and fidelity, the
// paper's compared designs included, and each budget's recommendation.
Front make_front(const OptimizationStudy& st, const Evaluations& ev, const std::vector<BudgetSearch>& searches,
                 const std::vector<const EvaluationRecord*>& compare) {
  Front f;
  f.points = searched_points(searches);
  add_compared(st, compare, f);
  auto at = [&](const Point& p) { return TradeoffPoint{p.search->material.area, ev.objective_of(*p.search)}; };
  std::vector<TradeoffPoint> plane;
  std::vector<std::size_t> on_plane;  // plane index -> point
  for (std::size_t i = 0; i < f.points.size(); ++i)
    if (f.points[i].on_plane) {
      plane.push_back(at(f.points[i]));
      on_plane.push_back(i);
    }
  for (std::size_t j : non_dominated(plane)) f.front.push_back(on_plane[j]);
  for (std::size_t i : f.front) f.points[i].on_front = true;
  recommend(searches, on_plane, plane, f);
  // A compared design off the front: the front design that beats it.
  for (Point& p : f.points)
    if (p.source == "paper" && !p.on_front) {
      for (std::size_t i : f.front)
        if (dominates(at(f.points[i]), at(p))) {
          p.dominated_by = f.points[i].search->n;
          break;
        }
    }
  return f;
}

// The fine re-runs: the recommended design of each budget (or every design of
// the front), and the compared designs marked for it.
void rerun_fine(const OptimizationStudy& st, Evaluations& ev, Front& f) {
  const std::string& which = st.tradeoff->fine;
  if (which == "none" || st.plan.fine_dx <= 0 || f.front.empty()) return;
  ev.reference(Fidelity::fine);
  std::vector<std::size_t> todo;
  if (which == "front") {
    todo = f.front;
  } else {
    for (const auto& b : st.tradeoff->budgets)
      if (f.recommended.count(b.label) && std::find(todo.begin(), todo.end(), f.recommended.at(b.label)) == todo.end())
        todo.push_back(f.recommended.at(b.label));
  }
  // Independent runs (the fine reference, which scores them, is known
  // first): under MPI they go out together (Evaluations::concurrently).
  std::vector<std::function<void()>> tasks;
  for (std::size_t i : todo)
    tasks.push_back([&, i] {
      Point& p = f.points[i];
      RecordExtras extra;
      extra.label = "trade-off front";
      extra.search_n = p.search->n;
      extra.material = p.search->material;
      p.fine = ev.evaluate(layout_of(*p.search), {}, Fidelity::fine, "fine", extra).record;
    });
  std::vector<const EvaluationRecord*> compared(st.compare.size(), nullptr);
  for (std::size_t k = 0; k < st.compare.size(); ++k)
    if (st.compare[k].fine)
      tasks.push_back([&, k] {
        RecordExtras extra;
        extra.label = st.compare[k].name;
        compared[k] = ev.evaluate(st.compare[k].layout, {}, Fidelity::fine, "compare", extra).record;
      });
  const Evaluations::Moved moved = ev.concurrently(tasks);
  for (std::size_t i : todo) f.points[i].fine = moved(f.points[i].fine);
  for (std::size_t k = 0; k < st.compare.size(); ++k)
    if (compared[k])
      for (Point& p : f.points)
        if (p.source == "paper" && p.label == st.compare[k].name) p.fine = moved(compared[k]);
  double sum = 0.0;
  int n = 0;
  for (const Point& p : f.points)
    if (p.fine && p.fine->status == Status::ok) {
      const double d = ev.objective_of(*p.fine) - ev.objective_of(*p.search);
      sum += d * d;
      ++n;
    }
  if (n > 0) f.rms_resolution = std::sqrt(sum / n);
}

// A point's uncertainty: the resolution error it was measured to have
// (|fine - search|), else the RMS of the measured ones (estimated), else none.
std::pair<double, std::string> uncertainty(const Evaluations& ev, const Front& f, const Point& p) {
  if (p.fine && p.fine->status == Status::ok)
    return {std::abs(ev.objective_of(*p.fine) - ev.objective_of(*p.search)), "fine-search"};
  if (std::isfinite(f.rms_resolution)) return {f.rms_resolution, "estimated"};
  return {NAN, "none"};
}

// Whether the front held at the fine dx: among the re-run designs of the
// plane (searched and compared), none is dominated by another at the fine dx.
json front_held(const Evaluations& ev, const Front& f) {
  std::vector<const Point*> rerun;
  for (const Point& p : f.points)
    if (p.on_plane && p.fine && p.fine->status == Status::ok) rerun.push_back(&p);
  json dropped = json::array();
  for (const Point* a : rerun)
    for (const Point* b : rerun)
      if (a != b && dominates({b->search->material.area, ev.objective_of(*b->fine)},
                              {a->search->material.area, ev.objective_of(*a->fine)})) {
        dropped.push_back({{"journal_n", a->search->n}, {"dominated_by", b->search->n}});
        break;
      }
  if (rerun.size() < 2) return {{"rerun", rerun.size()}, {"holds", nullptr}, {"dropped", dropped}};
  return {{"rerun", rerun.size()}, {"holds", dropped.empty()}, {"dropped", dropped}};
}

// The scene hash of a record (one per excitation: joined).
std::string hashes_text(const EvaluationRecord& r) {
  std::string s;
  for (const auto& h : r.scene_hashes.value_or(std::vector<std::string>{})) s += (s.empty() ? "" : ";") + h;
  return s;
}

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); }

json point_json(const Evaluations& ev, const Front& f, const Point& p) {
  json j = brief(ev, *p.search);
  j["source"] = p.source;
  if (!p.label.empty()) j["label"] = p.label;
  j["on_front"] = p.on_front;
  j["recommended_for"] = p.recommended_for;
  j["journal_n"] = p.search->n;
  if (p.source == "paper") j["dominated_by"] = p.dominated_by ? json(*p.dominated_by) : json(nullptr);
  const auto [u, src] = uncertainty(ev, f, p);
  j["uncertainty"] = std::isfinite(u) ? json(u) : json(nullptr);
  j["uncertainty_source"] = src;
  if (p.fine) {
    j["fine"] = brief(ev, *p.fine);
    j["fine_objective"] = p.fine->status == Status::ok ? json(ev.objective_of(*p.fine)) : json(nullptr);
  }
  return j;
}

// front.csv and designs.csv: one row per point; the same columns.
std::string points_csv(const OptimizationStudy& st, const Evaluations& ev, const Front& f,
                       const std::vector<const Point*>& rows) {
  const std::vector<std::string> parts = design_parts(st.objective);
  std::ostringstream csv;
  csv << "journal_n,source,label,family,params,material_area,material_length,objective";
  for (const auto& e : st.objective.excitations)
    if (st.objective.excitations.size() > 1) csv << "," << sph::io::csv_text("objective " + e.name);
  for (const auto& c : parts) csv << "," << sph::io::csv_text(c + " ratio");
  csv << ",fine_objective,uncertainty,uncertainty_source,on_front,recommended_for,status,seconds,guarded,scene_hash\n";
  for (const Point* p : rows) {
    const EvaluationRecord& r = *p->search;
    const auto sc = ev.score_of(r);
    csv << r.n << "," << p->source << "," << sph::io::csv_text(p->label) << "," << r.family << "," << sph::io::csv_text(params_text(r)) << ","
        << number(r.material.area) << "," << number(r.material.length) << "," << (sc ? number(sc->value) : "");
    if (st.objective.excitations.size() > 1)
      for (const auto& e : st.objective.excitations)
        csv << "," << (sc && sc->per_excitation.count(e.name) ? number(sc->per_excitation.at(e.name)) : "");
    for (const auto& c : parts) csv << "," << (sc && sc->ratios.count(c) ? number(sc->ratios.at(c)) : "");
    const auto [u, src] = uncertainty(ev, f, *p);
    csv << "," << (p->fine && p->fine->status == Status::ok ? number(ev.objective_of(*p->fine)) : "") << "," << number(u)
        << "," << src << "," << (p->on_front ? "yes" : "no") << ","
        << sph::io::csv_text(fmt::format("{}", fmt::join(p->recommended_for, ";"))) << "," << to_string(r.status) << ","
        << number(r.seconds + (p->fine ? p->fine->seconds : 0.0)) << "," << (r.guarded ? std::to_string(*r.guarded) : "")
        << "," << hashes_text(r) << "\n";
  }
  return csv.str();
}

// A file name for a budget's label ("case11", "0.0058").
std::string budget_file(const Budget& b) {
  std::string s = b.label;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  return "budget_" + s;
}

void log_tradeoff_end(const OptimizationStudy& st, const Evaluations& ev, const Tracker& tr, const Front& f,
                      const std::vector<BudgetSearch>& searches, const json& held, const Spent& sp) {
  tr.log(fmt::format("front: {} of {} designs are non-dominated; {} solver runs, {} solver time in all", f.front.size(),
                     std::count_if(f.points.begin(), f.points.end(), [](const Point& p) { return p.on_plane; }),
                     sp.runs, hms(sp.solver_seconds)));
  for (const auto& bs : searches) {
    if (!f.recommended.count(bs.budget.label)) {
      tr.log(fmt::format("recommended under {} ({:.5g} m^2/m): none (no feasible design completed)", bs.budget.label, bs.budget.area));
      continue;
    }
    const Point& p = f.points[f.recommended.at(bs.budget.label)];
    const double v = ev.objective_of(*p.search);
    const auto [u, src] = uncertainty(ev, f, p);
    std::string fine;
    if (p.fine && p.fine->status == Status::ok) fine = fmt::format(", {:.3f} at the fine dx {}", ev.objective_of(*p.fine), st.plan.fine_dx);
    const std::string design = p.source == "paper" ? fmt::format("the paper's {} ({})", p.label, p.search->family)
                                                   : fmt::format("{} {}", p.search->family, params_text(*p.search));
    tr.log(fmt::format("recommended under {} ({:.5g} m^2/m): {} ({:.5g} m^2/m): objective {:.3f}{} at the search dx{}, "
                       "a {:.0f} % load reduction",
                       bs.budget.label, bs.budget.area, design, p.search->material.area, v,
                       std::isfinite(u) ? fmt::format(" +- {:.3f} ({})", u, src) : "", fine, 100.0 * (1.0 - v)));
  }
  if (!held["holds"].is_null())
    tr.log(fmt::format("fine dx {}: the front {} ({} designs re-run)", st.plan.fine_dx,
                       held["holds"].get<bool>() ? "holds" : "does not hold", held["rerun"].get<int>()));
}

void log_tradeoff_start(const OptimizationStudy& st, const Journal& journal, const std::string& resumed_other,
                        const Tracker& tr) {
  const auto& budgets = st.tradeoff->budgets;
  if (journal.loaded() > 0)
    tr.log(fmt::format("resuming from {}: {} evaluations journalled{}{}", journal.file().string(), journal.loaded(),
                       journal.dropped_partial_line() ? " (a partial last line, from a kill mid-write, was dropped)" : "",
                       resumed_other.empty() ? "" : "; study.yaml differed: runs are reused where a scene is the same"));
  tr.log(fmt::format("trade-off {}: {} ({} families x {} budgets), algorithm {}, {} runs per budget, search dx {}{}", st.name,
                     st.description.empty() ? "-" : st.description, st.spaces.size(), budgets.size(),
                     st.optimizer.algorithm, st.optimizer.max_evals, st.plan.search_dx,
                     st.tradeoff->fine == "none" ? "" : fmt::format(", {} re-run at dx {}", st.tradeoff->fine, st.plan.fine_dx)));
  if (!st.screen_note.empty()) tr.log(st.screen_note);
}

// One budget's search: the spaces with a feasible point under it, each
// warm-started from the smaller budgets' searches (done).
BudgetSearch search_budget(const OptimizationStudy& st, Evaluations& ev, Tracker& tr, const Budget& b,
                           const std::vector<BudgetSearch>& done, int runs_before) {
  BudgetSearch bs;
  bs.budget = b;
  ConstraintSpec c = st.constraints;
  c.material_area = b.area;
  std::vector<DesignSpace> spaces;
  for (const DesignSpace& sp : st.spaces) {
    if (!no_feasible_start(sp, st.optimizer.seed, st.context, c)) {
      spaces.push_back(warm_started(sp, ev, done));
      bs.searched.push_back(sp.family);
    } else {
      bs.without_feasible.push_back(sp.family);
    }
  }
  tr.log(fmt::format("budget {} ({:.5g} m^2/m): searching {}{}", b.label, b.area,
                     bs.searched.empty() ? "nothing" : fmt::format("{}", fmt::join(bs.searched, ", ")),
                     bs.without_feasible.empty()
                         ? ""
                         : fmt::format("; no feasible {} under it", fmt::join(bs.without_feasible, ", "))));
  // The designs met, by space and in each space's order (the order of a
  // serial search, also when the spaces are searched at once), as keys
  // until the search's journal order is final.
  std::vector<std::pair<int, std::string>> met;  // space, key
  if (!spaces.empty())
    bs.outcome = search(spaces, st.context, c, ev, st.optimizer, [&](const SearchProgress& p) {
      if (p.result->record->status == Status::ok)
        met.emplace_back(p.space, p.result->record->key);
      SearchProgress q = p;
      q.runs += runs_before;
      q.budget = tr.budget;
      log_progress(tr, ev, q);
    });
  std::stable_sort(met.begin(), met.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [space, key] : met) bs.history.push_back(ev.journal().find(key)->n);
  if (!spaces.empty()) tr.best = bs.outcome.best;  // the progress's pointer may name another entry after the reorder
  for (const auto& s : bs.outcome.stops) tr.log(fmt::format("search under {}: {}", b.label, s));
  return bs;
}

// front.json: the study, each budget's search, the points, whether the front
// held at the fine dx, and the whole journal's counts.
json front_json(const OptimizationStudy& st, const Evaluations& ev, const Journal& journal, const EvaluationRecord& bare,
                const std::vector<BudgetSearch>& searches, const Front& f, const json& held, const Spent& sp) {
  json out;
  out["study"] = st.name;
  out["description"] = st.description;
  out["file"] = st.file.string();
  out["algorithm"] = st.optimizer.algorithm;
  out["search_dx"] = st.plan.search_dx;
  out["fine_dx"] = st.plan.fine_dx;
  out["excitations"] = json::array();
  for (const auto& e : st.objective.excitations) out["excitations"].push_back({{"name", e.name}, {"weight", e.weight}});
  out["combine"] = st.objective.combine;
  out["bare"] = brief(ev, bare);
  for (const auto& e : journal.entries())
    if (e.kind == "reference" && e.fidelity == Fidelity::fine) out["bare_fine"] = brief(ev, e);
  out["budgets"] = json::array();
  for (const auto& bs : searches) {
    json b = {{"label", bs.budget.label}, {"material_area", bs.budget.area}, {"families", bs.searched},
              {"families_without_feasible", bs.without_feasible}, {"runs", bs.outcome.runs}, {"stops", bs.outcome.stops},
              {"history", bs.history}};
    b["recommended"] = f.recommended.count(bs.budget.label) ? json(f.points[f.recommended.at(bs.budget.label)].search->n)
                                                            : json(nullptr);
    if (f.recommended.count(bs.budget.label)) b["scene"] = "recommended/" + budget_file(bs.budget) + ".yaml";
    out["budgets"].push_back(b);
  }
  json jfront = json::array(), jdesigns = json::array(), jpaper = json::array();
  for (std::size_t i : f.front) jfront.push_back(point_json(ev, f, f.points[i]));
  for (const Point& p : f.points) (p.source == "paper" ? jpaper : jdesigns).push_back(point_json(ev, f, p));
  out["front"] = jfront;
  out["designs"] = jdesigns;
  out["paper"] = jpaper;
  out["fine"] = held;
  out["uncertainty"] = {{"rms_resolution", std::isfinite(f.rms_resolution) ? json(f.rms_resolution) : json(nullptr)},
                        {"definition",
                         "|objective at the fine dx - objective at the search dx| for a re-run design; the RMS of those "
                         "for the others (estimated); one run per design, so the run-to-run spread of impacts is not in it"}};
  // Counts over the whole journal only: front.json is the same however many
  // sessions it took (this session's counts are in summary.json).
  out["evaluations"] = {{"journal_entries", journal.entries().size()}, {"solver_runs", sp.runs},
                        {"invalid_points", sp.invalid}, {"failed_or_unstable", sp.failed}};
  out["solver_seconds"] = sp.solver_seconds;
  return out;
}

// DIR/recommended/<budget>.yaml, front.json, front.csv, designs.csv and summary.json.
void write_tradeoff(const OptimizationStudy& st, const StudyRunOptions& opt, const Evaluations& ev, const Journal& journal,
                    const Tracker& tr, const Front& f, const json& out, const Spent& sp) {
  std::vector<const Point*> front_rows, design_rows;
  for (std::size_t i : f.front) front_rows.push_back(&f.points[i]);
  for (const Point& p : f.points) design_rows.push_back(&p);
  fs::create_directories(opt.out / "recommended");
  for (const Budget& b : st.tradeoff->budgets)
    if (f.recommended.count(b.label)) {
      const Point& p = f.points[f.recommended.at(b.label)];
      write_design_yaml(st, ev, *p.search, p.fine, fmt::format("Recommended design under budget {} ({:.5g} m^2/m)", b.label, b.area),
                        opt.out / "recommended" / (budget_file(b) + ".yaml"));
    }
  sph::io::write_text_atomic(opt.out / "front.json", out.dump(2) + "\n");
  sph::io::write_text_atomic(opt.out / "front.csv", points_csv(st, ev, f, front_rows));
  sph::io::write_text_atomic(opt.out / "designs.csv", points_csv(st, ev, f, design_rows));
  json summary = {{"study", st.name},
                  {"kind", "tradeoff"},
                  {"file", st.file.string()},
                  {"evaluations", evaluations_json(journal, ev, sp)},
                  {"time", {{"solver_seconds", sp.solver_seconds},
                            {"solver_seconds_this_session", ev.fresh_seconds},
                            {"wall_seconds_this_session", tr.elapsed()}}},
                  {"front", "front.json"},
                  {"provenance", provenance(opt)}};
  sph::io::write_text_atomic(opt.out / "summary.json", summary.dump(2) + "\n");
}

}  // namespace

json run_tradeoff(const OptimizationStudy& st, const StudyRunOptions& opt) {
  if (!st.tradeoff) throw StudyError(fmt::format("{}: not a trade-off study (no 'tradeoff' key)", st.file.string()));
  StudySession session(st, opt);
  Journal& journal = session.journal;
  Evaluations& ev = session.ev;
  const auto& budgets = st.tradeoff->budgets;
  Tracker tr;
  tr.st = &st;
  tr.opt = &opt;
  tr.ev = &ev;
  tr.budget = st.optimizer.max_evals * static_cast<int>(budgets.size());
  tr.fine_cost = session.evaluator->relative_cost(Fidelity::fine);
  tr.after_planned = static_cast<double>(st.compare.size()) +
                     (st.tradeoff->fine == "none" ? 0.0 : (1.0 + static_cast<double>(budgets.size())) * tr.fine_cost);
  ev.on_result = [&](const Evaluations::Result& r) { tr.record(r); };
  log_tradeoff_start(st, journal, session.resumed_other, tr);

  // 1. The bare tank; 2. the search under each budget, smallest first.
  const EvaluationRecord& bare = ev.reference(Fidelity::search);
  std::vector<BudgetSearch> searches;
  int runs_before = 0;
  for (const Budget& b : budgets) {
    BudgetSearch bs = search_budget(st, ev, tr, b, searches, runs_before);
    runs_before += bs.outcome.runs;
    tr.budget -= st.optimizer.max_evals - bs.outcome.runs;  // a search that converged early leaves nothing to wait for
    searches.push_back(std::move(bs));
  }
  // 3. The compared designs; the front; 4. the fine re-runs.
  const std::vector<const EvaluationRecord*> compare = compare_at_search(st, ev);
  Front f = make_front(st, ev, searches, compare);
  rerun_fine(st, ev, f);
  const json held = front_held(ev, f);

  // 5. Outputs.
  const Spent sp = spent_of(journal);
  json out = front_json(st, ev, journal, bare, searches, f, held, sp);
  write_tradeoff(st, opt, ev, journal, tr, f, out, sp);
  log_tradeoff_end(st, ev, tr, f, searches, held, sp);
  return out;
}

}  // namespace optimize
