// The study driver: reference, search, comparison with the paper's designs,
// fine re-runs, and the outputs (docs/optimize.md). Every evaluation goes
// through the journal, so a killed study started again replays to the point
// where it stopped and carries on.
#include <algorithm>
#include <omp.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <fstream>
#include <sstream>
#include <fmt/format.h>
#include "driver_parts.hpp"
#include "studies/cluster.hpp"
#include "optimize/sph_evaluator.hpp"
#include "optimize/study.hpp"
#include "sph/csv.hpp"
#include "sph/io.hpp"
#include "studies/build_info.hpp"
#include "studies/run.hpp"

namespace optimize {

namespace fs = std::filesystem;
using nlohmann::json;

namespace detail {

using studies::hms;

std::string params_text(const NamedValues& params) {
  std::string s;
  for (const auto& [k, v] : params) s += fmt::format("{}{}={:.4g}", s.empty() ? "" : " ", k, v);
  return s;
}
std::string params_text(const EvaluationRecord& rec) { return params_text(rec.params); }

// What the outputs say about one record: summary.json's one view of a
// record, its journal fields (as the journal writes them) and its score now.
json brief(const Evaluations& ev, const EvaluationRecord& rec) {
  const json full = to_json(rec);
  json j = json::object();
  for (const char* k : {"n", "kind", "fidelity", "family", "params", "dims", "status", "material", "seconds", "label",
                        "reason", "scene_hashes", "baffles", "parts", "notes", "constraints", "guarded"})
    if (full.contains(k)) j[k] = full[k];
  if (const auto sc = ev.score_of(rec)) {
    j["objective"] = sc->value;
    j["ratios"] = sc->ratios;
    j["per_excitation"] = sc->per_excitation;
    if (rec.members) {
      j["replicas"] = rec.members->size();
      const auto ci = ev.objective_interval(rec);
      j["objective_ci95"] = ci && std::isfinite(*ci) ? json(*ci) : json(nullptr);
    }
  }
  return j;
}


void absolutise(YAML::Node doc, const fs::path& base_dir) {
  auto fix = [&](YAML::Node n) {
    if (n && n.IsScalar()) {
      fs::path p = n.Scalar();
      if (p.is_relative()) n = (base_dir / p).lexically_normal().string();
    }
  };
  if (doc["motion"] && doc["motion"]["file"]) fix(doc["motion"]["file"]);
  if (doc["reference"] && doc["reference"].IsMap())
    for (auto kv : doc["reference"])
      if (kv.second.IsMap() && kv.second["series"]) fix(kv.second["series"]);
}


// DIR/study.yaml: the study as run. Returns the text it replaced when that
// differed (a resumed journal of another version of the study), else "".
std::string write_study_copy(const OptimizationStudy& st, const fs::path& out) {
  YAML::Emitter e;
  e << st.document;
  const std::string text = fmt::format("# {} as run (overrides applied)\n{}\n", st.file.string(), e.c_str());
  std::ifstream old(out / "study.yaml");
  std::stringstream was;
  was << old.rdbuf();
  sph::io::write_text_atomic(out / "study.yaml", text);
  return old && was.str() != text ? was.str() : std::string();
}

void log_start(const OptimizationStudy& st, const Journal& journal, bool other_version, const Tracker& tr) {
  if (journal.loaded() > 0 && other_version)
    tr.log("note: this folder's journal is of another version of the study (study.yaml differed); its runs are "
           "reused where a scene is the same, the rest is run");
  if (journal.loaded() > 0)
    tr.log(fmt::format("resuming from {}: {} evaluations journalled{}", journal.file().string(), journal.loaded(),
                       journal.dropped_partial_line() ? " (a partial last line, from a kill mid-write, was dropped)" : ""));
  tr.log(fmt::format("study {}: {} ({} families), algorithm {}, budget {} runs, search dx {}{}", st.name,
                     st.description.empty() ? "-" : st.description, st.spaces.size(), st.optimizer.algorithm,
                     st.optimizer.max_evals, st.plan.search_dx,
                     st.rerun_best > 0 ? fmt::format(", best {} re-run at dx {}", st.rerun_best, st.plan.fine_dx) : ""));
  if (!st.screen_note.empty()) tr.log(st.screen_note);
  for (std::size_t i = 0; i < st.spaces.size(); ++i) {
    const auto cs = constraints(layout(st.spaces[i], start_point(st.spaces[i], 0, st.optimizer.seed, st.context, st.constraints),
                                       st.context),
                                st.constraints, st.context);
    if (const ConstraintValue* w = worst_violation(cs, st.constraints.tolerance))
      tr.log(fmt::format("note: the start point of {} is infeasible ({} = {:.3g}: {})", st.spaces[i].family, w->name,
                         w->value, w->detail));
  }
}

namespace {
std::string prepared(const OptimizationStudy& st, const StudyRunOptions& opt) {
  studies::prepare_output_dir(opt.out);
  return write_study_copy(st, opt.out);
}
std::unique_ptr<Evaluator> sph_evaluator_unless_given(const OptimizationStudy& st, const StudyRunOptions& opt) {
  if (opt.evaluator) return nullptr;
  return std::make_unique<SphEvaluator>(st.plan, st.peaks == "filtered", opt.out / "runs", st.keep_runs);
}
}  // namespace

StudySession::StudySession(const OptimizationStudy& st, const StudyRunOptions& opt)
    : resumed_other(prepared(st, opt)),
      own_evaluator(sph_evaluator_unless_given(st, opt)),
      evaluator(opt.evaluator ? opt.evaluator : own_evaluator.get()),
      journal(opt.out / "journal.jsonl", opt.sync),
      ev(*evaluator, journal, st.objective, st.penalty, st.constraints.tolerance) {}

json provenance(const StudyRunOptions& opt) {
  const std::time_t now = std::time(nullptr);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"command", opt.command}, {"build", studies::build_id()}, {"finished", when}, {"threads", omp_get_max_threads()}};
}

// The search's progress line for one evaluation.
void log_progress(Tracker& tr, const Evaluations& ev, const SearchProgress& p) {
  std::lock_guard<std::mutex> g(tr.mu);
  tr.runs = p.runs;
  tr.best = p.best;
  const EvaluationRecord& rec = *p.result->record;
  std::string what;
  if (rec.status == Status::ok)
    what = fmt::format("{:.4f}", ev.objective_of(rec));
  else
    what = fmt::format("{} ({})", to_string(rec.status), rec.reason.value_or(""));
  const std::string how = !p.result->ran ? "" : p.result->fresh ? fmt::format(", {}", hms(rec.seconds)) : ", journal";
  const std::string b = p.best ? fmt::format("{:.4f}", ev.objective_of(*p.best)) : "-";
  tr.log(fmt::format("[{}/{}] {} {}: {}{}   best {}", p.runs, p.budget, p.family, params_text(rec), what, how, b));
  tr.status();
}

// The paper's designs at the search dx (not held to the study's
// constraints: they are what the optimum is measured against).
std::vector<const EvaluationRecord*> compare_at_search(const OptimizationStudy& st, Evaluations& ev) {
  // Independent runs: under MPI they go out together (cluster::concurrently).
  std::vector<const EvaluationRecord*> out(st.compare.size(), nullptr);
  std::vector<std::function<void()>> tasks;
  for (std::size_t k = 0; k < st.compare.size(); ++k)
    tasks.push_back([&, k] {
      const CompareCase& cc = st.compare[k];
      RecordExtras extra;
      extra.label = cc.name;
      extra.constraints.emplace();
      for (const auto& c : constraints(cc.layout, st.constraints, st.context)) (*extra.constraints)[c.name] = c.value;
      out[k] = ev.evaluate(cc.layout, {}, Fidelity::search, "compare", extra).record;
    });
  const Evaluations::Moved moved = ev.concurrently(tasks);
  for (auto& r : out) r = moved(r);
  return out;
}

// Multi-fidelity: the best few again at the fine dx, with their own
// reference, and the compared designs marked for it.
struct FineStage {
  json summary = nullptr;                                  // summary.json's "fine"
  std::vector<std::pair<const EvaluationRecord*, const EvaluationRecord*>> reruns;  // search record, fine record
  std::vector<const EvaluationRecord*> compare;                       // per compared case; nullptr when not re-run
};

// Whether the fine runs keep the search's order: summary.json's "fine".
json fine_summary(const OptimizationStudy& st, const Evaluations& ev, const EvaluationRecord& fref, const FineStage& fs_) {
  json rows = json::array();
  std::vector<std::pair<double, std::size_t>> by_fine;
  for (std::size_t i = 0; i < fs_.reruns.size(); ++i) {
    rows.push_back({{"search_rank", i + 1}, {"search", brief(ev, *fs_.reruns[i].first)}, {"fine", brief(ev, *fs_.reruns[i].second)}});
    if (fs_.reruns[i].second->status == Status::ok) by_fine.emplace_back(ev.objective_of(*fs_.reruns[i].second), i);
  }
  std::stable_sort(by_fine.begin(), by_fine.end());
  json order = json::array();
  bool holds = by_fine.size() == fs_.reruns.size();
  for (std::size_t j = 0; j < by_fine.size(); ++j) {
    order.push_back(by_fine[j].second + 1);
    if (by_fine[j].second != j) holds = false;
  }
  return {{"dx", st.plan.fine_dx},
          {"reference", brief(ev, fref)},
          {"reruns", rows},
          {"fine_order_of_search_ranks", order},
          {"order_holds", by_fine.size() >= 2 ? json(holds) : json(nullptr)}};
}

FineStage rerun_fine(const OptimizationStudy& st, const SearchOutcome& so, Evaluations& ev) {
  FineStage out;
  out.compare.assign(st.compare.size(), nullptr);
  if (st.rerun_best <= 0 || so.ranked.empty()) return out;
  const EvaluationRecord& fref = ev.reference(Fidelity::fine);
  const std::size_t K = std::min<std::size_t>(static_cast<std::size_t>(st.rerun_best), so.ranked.size());
  // The re-runs and the fine comparisons are independent runs (the fine
  // reference, which scores them, is known first): under MPI they go out
  // together (cluster::concurrently).
  out.reruns.assign(K, {nullptr, nullptr});
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < K; ++i)
    tasks.push_back([&, i] {
      const EvaluationRecord& sr = *so.ranked[i];
      // Material and clearances do not change with dx; plates come back from the scene.
      const Layout l = layout_of(sr);
      RecordExtras extra;
      extra.label = fmt::format("search rank {}", i + 1);
      extra.search_n = sr.n;
      extra.material = sr.material;
      out.reruns[i] = {&sr, ev.evaluate(l, {}, Fidelity::fine, "fine", extra).record};
    });
  for (std::size_t k = 0; k < st.compare.size(); ++k)
    if (st.compare[k].fine)
      tasks.push_back([&, k] {
        RecordExtras extra;
        extra.label = st.compare[k].name;
        out.compare[k] = ev.evaluate(st.compare[k].layout, {}, Fidelity::fine, "compare", extra).record;
      });
  const Evaluations::Moved moved = ev.concurrently(tasks);
  for (auto& [s, f] : out.reruns) f = moved(f);
  for (auto& c : out.compare) c = moved(c);
  out.summary = fine_summary(st, ev, fref, out);
  return out;
}

Spent spent_of(const Journal& journal) {
  Spent sp;
  for (const auto& e : journal.entries()) {
    if (e.status == Status::invalid) {
      ++sp.invalid;
    } else if (!e.same_run_as) {  // a second description of a scene ran nothing
      ++sp.runs;
      sp.solver_seconds += e.seconds;
      if (e.status != Status::ok) ++sp.failed;
    }
  }
  return sp;
}

// What the study ran and what it found, before the best design's entry.
struct Stages {
  const EvaluationRecord* reference = nullptr;
  SearchOutcome search;
  std::vector<const EvaluationRecord*> compare;
  FineStage fine;
};

json evaluations_json(const Journal& journal, const Evaluations& ev, const Spent& sp) {
  return {{"journal_entries", journal.entries().size()}, {"resumed_with", journal.loaded()},
          {"solver_runs_this_session", ev.fresh_runs}, {"cache_hits_this_session", ev.cache_hits},
          {"solver_runs", sp.runs}, {"invalid_points", sp.invalid}, {"failed_or_unstable", sp.failed}};
}

// The best of each family, by family name.
std::map<std::string, const EvaluationRecord*> best_of_each_family(const SearchOutcome& so) {
  std::map<std::string, const EvaluationRecord*> best;
  for (const EvaluationRecord* r : so.ranked) best.emplace(r->family, r);
  return best;
}

json best_per_family(const Evaluations& ev, const SearchOutcome& so) {
  json per_family = json::object();
  for (const auto& [fam, r] : best_of_each_family(so)) per_family[fam] = brief(ev, *r);
  return per_family;
}

// The best design against the paper's designs of its family.
json against_paper(const OptimizationStudy& st, const Evaluations& ev, const Stages& sg) {
  const EvaluationRecord& best = *sg.search.best;
  const double bv = ev.objective_of(best);
  const auto& reruns = sg.fine.reruns;
  json vs = json::array();
  for (std::size_t k = 0; k < st.compare.size(); ++k) {
    if (st.compare[k].family != best.family || sg.compare[k]->status != Status::ok) continue;
    const double cv = ev.objective_of(*sg.compare[k]);
    json row = {{"case", st.compare[k].name}, {"case_objective", cv}, {"best_minus_case", bv - cv}};
    const EvaluationRecord* cf = sg.fine.compare[k];
    if (cf && cf->status == Status::ok && !reruns.empty() && reruns[0].second->status == Status::ok) {
      const double cfv = ev.objective_of(*cf), bf = ev.objective_of(*reruns[0].second);
      row["fine"] = {{"case_objective", cfv}, {"best_objective", bf}, {"best_minus_case", bf - cfv}};
    }
    vs.push_back(row);
  }
  return vs;
}

json summary_json(const OptimizationStudy& st, const Journal& journal, const Evaluations& ev, const Tracker& tr,
                  const Stages& sg, const Spent& sp) {
  json summary;
  summary["study"] = st.name;
  summary["description"] = st.description;
  summary["file"] = st.file.string();
  summary["algorithm"] = st.optimizer.algorithm;
  summary["families"] = json::array();
  for (const auto& s : st.spaces) summary["families"].push_back(s.family);
  summary["search"] = {{"dx", st.plan.search_dx},
                       {"runs", sg.search.runs},
                       {"budget", st.optimizer.max_evals},
                       {"objective_calls", sg.search.calls},
                       {"stops", sg.search.stops}};
  summary["evaluations"] = evaluations_json(journal, ev, sp);
  summary["provenance"] = provenance(*tr.opt);
  summary["time"] = {{"solver_seconds", sp.solver_seconds},
                     {"solver_seconds_this_session", ev.fresh_seconds},
                     {"wall_seconds_this_session", tr.elapsed()}};
  summary["bare"] = brief(ev, *sg.reference);
  summary["budget"] = {{"material_area", st.constraints.material_area},
                       {"material_length", st.constraints.material_length}};
  json cmp = json::array();
  for (std::size_t k = 0; k < st.compare.size(); ++k) {
    json c = {{"case", st.compare[k].name}, {"family", st.compare[k].family}, {"search", brief(ev, *sg.compare[k])}};
    if (sg.fine.compare[k]) c["fine"] = brief(ev, *sg.fine.compare[k]);
    cmp.push_back(c);
  }
  summary["compare"] = cmp;
  summary["ranked"] = json::array();
  for (std::size_t i = 0; i < sg.search.ranked.size() && i < 10; ++i) summary["ranked"].push_back(brief(ev, *sg.search.ranked[i]));
  summary["fine"] = sg.fine.summary;
  summary["best_per_family"] = best_per_family(ev, sg.search);
  if (sg.search.best) {
    json b = brief(ev, *sg.search.best);
    b["against_paper_same_family"] = against_paper(st, ev, sg);
    summary["best"] = b;
  } else {
    summary["best"] = nullptr;
  }
  return summary;
}

// A design as a scene file: at the fine dx when its fine re-run completed.
void write_design_yaml(const OptimizationStudy& st, const Evaluations& ev, const EvaluationRecord& design,
                       const EvaluationRecord* fine, const std::string& title, const fs::path& file) {
  const bool at_fine = fine && fine->status == Status::ok;
  YAML::Node doc = st.plan.scene_document(layout_of(design).baffles, at_fine ? Fidelity::fine : Fidelity::search, 0);
  if (st.run_output) doc["output"] = YAML::Clone(st.run_output);
  else doc.remove("output");
  doc["name"] = st.name + "-" + file.stem().string();
  absolutise(doc, st.plan.base_dir);
  YAML::Emitter e;
  e << doc;
  std::string head = fmt::format("# {} of {} study {} ({}), journal entry {}\n", title,
                                 st.tradeoff ? "trade-off" : "optimization", st.name, st.file.string(), design.n);
  head += fmt::format("# family {}: {}\n", design.family, params_text(design));
  head += fmt::format("# objective {:.4f} at the search dx {} (the bare tank scores 1)", ev.objective_of(design), st.plan.search_dx);
  if (at_fine) head += fmt::format("; {:.4f} at the fine dx {}", ev.objective_of(*fine), st.plan.fine_dx);
  head += fmt::format("\n# material {:.5g} m^2/m, {:.4g} m of plate\n", design.material.area, design.material.length);
  head += fmt::format("# slosh run {} --out DIR\n", file.filename().string());
  sph::io::write_text_atomic(file, head + e.c_str() + "\n");
}

// summary.csv: one row per scored design, ratios against the bare tank.
std::string summary_csv(const OptimizationStudy& st, const Journal& journal, const Evaluations& ev, const Stages& sg) {
  const std::vector<std::string> cols = design_parts(st.objective);
  std::ostringstream csv;
  csv << "label,kind,fidelity,family,status,objective";
  for (const auto& c : cols) csv << "," << sph::io::csv_text(c + " ratio");
  csv << ",material_area,material_length,params,journal_n\n";
  auto row = [&](const std::string& label, const EvaluationRecord& rec) {
    const auto sc = ev.score_of(rec);
    csv << sph::io::csv_text(label) << "," << rec.kind << "," << to_string(rec.fidelity) << "," << rec.family << ","
        << to_string(rec.status) << ",";
    if (sc) csv << fmt::format("{:.6g}", sc->value);
    for (const auto& c : cols) {
      csv << ",";
      if (sc && sc->ratios.count(c)) csv << fmt::format("{:.6g}", sc->ratios.at(c));
    }
    csv << "," << fmt::format("{:.6g}", rec.material.area) << "," << fmt::format("{:.6g}", rec.material.length) << ","
        << sph::io::csv_text(params_text(rec)) << "," << rec.n << "\n";
  };
  const SearchOutcome& so = sg.search;
  row("bare", *sg.reference);
  if (so.best) row("best", *so.best);
  for (std::size_t i = 1; i < so.ranked.size() && i < 10; ++i) row(fmt::format("rank {}", i + 1), *so.ranked[i]);
  for (std::size_t k = 0; k < st.compare.size(); ++k) row(st.compare[k].name, *sg.compare[k]);
  if (!sg.fine.summary.is_null()) {
    for (const auto& e : journal.entries())
      if (e.kind == "reference" && e.fidelity == Fidelity::fine) {
        row("bare", e);
        break;
      }
    for (std::size_t i = 0; i < sg.fine.reruns.size(); ++i) row(fmt::format("rank {}", i + 1), *sg.fine.reruns[i].second);
    for (std::size_t k = 0; k < st.compare.size(); ++k)
      if (sg.fine.compare[k]) row(st.compare[k].name, *sg.fine.compare[k]);
  }
  return csv.str();
}

// How many runs each design's numbers rest on (docs/ensembles.md).
std::string replicas_text(const ScenePlan& plan) {
  const int n = plan.scene({}, Fidelity::search, 0).ensemble.replicas;
  return n > 1 ? fmt::format("the mean of {} replicas per design", n) : std::string("one run per design");
}

// The answer in an engineer's words: the design, and what it does to each
// load against the bare tank (the objective's parts are each a ratio to the
// bare tank's, so 1 - ratio is the reduction).
void log_recommendation(const OptimizationStudy& st, const Evaluations& ev, const Tracker& tr, const EvaluationRecord& best) {
  const Score sc = *ev.score_of(best);
  const double objective = sc.value;
  const auto ci = ev.objective_interval(best);
  const std::string pm = ci && std::isfinite(*ci) ? fmt::format(" ± {:.3f} (95 %)", *ci) : std::string();
  tr.log(fmt::format("recommended: {} {} ({:.5f} m^2/m of plate): objective {:.3f}{} (the bare tank 1), a {:.0f} % load "
                     "{} at the search dx {} ({})",
                     best.family, params_text(best), best.material.area,
                     objective, pm, 100.0 * std::abs(1.0 - objective), objective <= 1.0 ? "reduction" : "increase",
                     st.plan.dx(Fidelity::search), replicas_text(st.plan)));
  std::string parts;
  for (const auto& [name, ratio] : sc.ratios) parts += fmt::format("{}{} {:.2f}", parts.empty() ? "" : ", ", name, ratio);
  if (!parts.empty()) tr.log("  each load against the bare tank's: " + parts);
}

void log_end(const OptimizationStudy& st, const Evaluations& ev, const Tracker& tr, const json& summary, const Spent& sp,
             const Stages& sg) {
  const SearchOutcome& so = sg.search;
  if (!so.best) {
    tr.log("no feasible design completed");
    return;
  }
  tr.log(fmt::format("best: {} {}: objective {:.4f} (journal entry {}), {} solver runs, {} solver time in all",
                     so.best->family, params_text(*so.best), ev.objective_of(*so.best), so.best->n, sp.runs,
                     hms(sp.solver_seconds)));
  log_recommendation(st, ev, tr, *so.best);
  if (st.spaces.size() > 1)
    for (const auto& [fam, r] : best_of_each_family(so))
      tr.log(fmt::format("  best {}: {} objective {:.4f}", fam, params_text(*r), ev.objective_of(*r)));
  for (const auto& v : summary["best"]["against_paper_same_family"])
    tr.log(fmt::format("  against {}: {:.4f} ({:+.4f})", v["case"].get<std::string>(), v["case_objective"].get<double>(),
                       v["best_minus_case"].get<double>()));
  const json& fine = sg.fine.summary;
  if (!fine.is_null() && !fine["order_holds"].is_null())
    tr.log(fmt::format("  fine dx {}: the order of the best {} {}", st.plan.fine_dx, sg.fine.reruns.size(),
                       fine["order_holds"].get<bool>() ? "holds" : "does not hold"));
}

// The time-left estimate's plan: runs after the search, in search-run units.
double planned_after_search(const OptimizationStudy& st, double fine_cost) {
  const int nfine_compare = static_cast<int>(std::count_if(st.compare.begin(), st.compare.end(), [](const CompareCase& c) { return c.fine; }));
  const double fine_runs = st.rerun_best > 0 ? 1 + st.rerun_best + nfine_compare : 0;
  return static_cast<double>(st.compare.size()) + fine_runs * fine_cost;
}

}  // namespace detail

using namespace detail;

json run_study(const OptimizationStudy& st, const StudyRunOptions& opt) {
  StudySession session(st, opt);
  const std::string& resumed_other = session.resumed_other;
  Evaluator* evaluator = session.evaluator;
  Journal& journal = session.journal;
  Evaluations& ev = session.ev;
  Tracker tr;
  tr.st = &st;
  tr.opt = &opt;
  tr.ev = &ev;
  tr.budget = st.optimizer.max_evals;
  tr.fine_cost = evaluator->relative_cost(Fidelity::fine);
  tr.after_planned = planned_after_search(st, tr.fine_cost);
  ev.on_result = [&](const Evaluations::Result& r) { tr.record(r); };
  log_start(st, journal, !resumed_other.empty(), tr);

  Stages sg;
  // 1. The bare tank: every objective part is divided by its value.
  sg.reference = &ev.reference(Fidelity::search);
  // 2. The search.
  sg.search = search(st.spaces, st.context, st.constraints, ev, st.optimizer,
                     [&](const SearchProgress& p) { log_progress(tr, ev, p); });
  for (const auto& s : sg.search.stops) tr.log("search: " + s);
  tr.best = sg.search.best;  // the progress's pointer may name another entry after the search's reorder
  tr.budget = tr.runs;  // a search that converged early leaves no runs to wait for
  // 3. The paper's designs; 4. the fine re-runs.
  sg.compare = compare_at_search(st, ev);
  sg.fine = rerun_fine(st, sg.search, ev);

  // 5. Outputs.
  const Spent sp = spent_of(journal);
  json summary = summary_json(st, journal, ev, tr, sg, sp);
  if (sg.search.best) {
    write_design_yaml(st, ev, *sg.search.best,
                      sg.fine.reruns.empty() ? nullptr : sg.fine.reruns[0].second, "Best design", opt.out / "best.yaml");
    summary["best_scene"] = (opt.out / "best.yaml").string();
  }
  sph::io::write_text_atomic(opt.out / "summary.json", summary.dump(2) + "\n");
  sph::io::write_text_atomic(opt.out / "summary.csv", summary_csv(st, journal, ev, sg));
  log_end(st, ev, tr, summary, sp, sg);
  return summary;
}

}  // namespace optimize
