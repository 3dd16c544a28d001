// The study driver: reference, search, comparison with the paper's designs,
// fine re-runs, and the outputs (docs/optimize.md). Every evaluation goes
// through the journal, so a killed study started again replays to the point
// where it stopped and carries on.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>
#include <fstream>
#include <sstream>
#include <fmt/format.h>
#include "optimize/sph_evaluator.hpp"
#include "optimize/study.hpp"
#include "sph/io.hpp"
#include "studies/run.hpp"

namespace optimize {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using studies::hms;

std::string params_text(const json& rec) {
  std::string s;
  const json& p = rec.contains("params") && !rec["params"].empty() ? rec["params"] : json::object();
  for (const auto& [k, v] : p.items()) s += fmt::format("{}{}={:.4g}", s.empty() ? "" : " ", k, v.get<double>());
  return s;
}

// What the outputs say about one record.
json brief(const Evaluations& ev, const json& rec) {
  json j = {{"n", rec["n"]},           {"kind", rec["kind"]},         {"fidelity", rec["fidelity"]},
            {"family", rec["family"]}, {"params", rec["params"]},     {"dims", rec["dims"]},
            {"status", rec["status"]}, {"material", rec["material"]}, {"seconds", rec.value("seconds", 0.0)}};
  for (const char* k : {"label", "reason", "scene_hashes", "baffles", "parts", "notes", "constraints"})
    if (rec.contains(k)) j[k] = rec[k];
  const json sc = ev.score_json(rec);
  if (!sc.is_null())
    for (const auto& [k, v] : sc.items()) j[k] = v;
  return j;
}

struct Tracker {
  const OptimizationStudy* st = nullptr;
  const StudyRunOptions* opt = nullptr;
  Evaluations* ev = nullptr;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  int search_fresh = 0;
  double search_fresh_s = 0.0;
  int runs = 0, budget = 0;
  double after_planned = 0.0;   // runs planned after the search (comparisons, re-runs), in search-run units
  double after_done = 0.0;
  double fine_cost = 1.0;
  const json* best = nullptr;

  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }

  void log(const std::string& line) const {
    if (opt->log) opt->log(line);
  }

  void status() const {
    if (!opt->status) return;
    const double per = search_fresh > 0 ? search_fresh_s / search_fresh : NAN;
    const double left = per * (std::max(0, budget - runs) + std::max(0.0, after_planned - after_done));
    const std::string b = best ? fmt::format("{:.4f}", ev->objective_of(*best)) : "-";
    opt->status(fmt::format("evaluation {} of {}, best {}, {} elapsed, ~{} left at most", runs, budget, b,
                            hms(elapsed()), hms(left)));
  }

  void record(const Evaluations::Result& r) {
    const json& rec = *r.record;
    if (r.fresh && r.ran && rec["fidelity"] == "search") {
      ++search_fresh;
      search_fresh_s += rec.value("seconds", 0.0);
    }
    const std::string kind = rec["kind"];
    if (kind != "design" && !(kind == "reference" && rec["fidelity"] == "search"))
      after_done += rec["fidelity"] == "fine" ? fine_cost : 1.0;
    std::string what;
    if (rec["status"] == "ok") {
      const json sc = ev->score_json(rec);
      what = sc.is_null() ? "completed" : fmt::format("objective {:.4f}", sc["objective"].get<double>());
    } else {
      what = fmt::format("{}: {}", rec["status"].get<std::string>(), rec.value("reason", ""));
    }
    const std::string how = !r.ran                       ? ""
                            : rec.contains("same_run_as") ? fmt::format(" (the run of journal entry {})", rec["same_run_as"].get<int>())
                            : r.fresh                     ? fmt::format(" ({})", hms(rec.value("seconds", 0.0)))
                                                          : " (journal)";
    if (kind == "design") return;  // the search progress prints these with its counter
    const std::string who = kind == "reference" ? "bare tank" : kind == "fine" ? "re-run" : "compare";
    std::string label = rec.value("label", std::string());
    const std::string ptext = params_text(rec);
    if (!ptext.empty()) label += (label.empty() ? "" : " ") + ptext;
    log(fmt::format("{} at the {} dx{}{}: {}{}", who, rec["fidelity"].get<std::string>(), label.empty() ? "" : ": ", label,
                    what, how));
    status();
  }
};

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

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

json run_study(const OptimizationStudy& st, const StudyRunOptions& opt) {
  studies::prepare_output_dir(opt.out);
  std::string resumed_other;
  {
    YAML::Emitter e;
    e << st.document;
    const std::string text = fmt::format("# {} as run (overrides applied)\n{}\n", st.file.string(), e.c_str());
    std::ifstream old(opt.out / "study.yaml");
    std::stringstream was;
    was << old.rdbuf();
    if (old && was.str() != text) resumed_other = was.str();
    sph::io::write_text_atomic(opt.out / "study.yaml", text);
  }
  std::unique_ptr<SphEvaluator> sph;
  Evaluator* evaluator = opt.evaluator;
  if (!evaluator) {
    sph = std::make_unique<SphEvaluator>(st.plan, st.peaks == "filtered", opt.out / "runs", st.keep_runs);
    evaluator = sph.get();
  }
  Journal journal(opt.out / "journal.jsonl", opt.sync);
  Evaluations ev(*evaluator, journal, st.objective, st.penalty, st.constraints.tolerance);
  Tracker tr;
  tr.st = &st;
  tr.opt = &opt;
  tr.ev = &ev;
  tr.budget = st.optimizer.max_evals;
  tr.fine_cost = evaluator->relative_cost(Fidelity::fine);
  const int nfine_compare = static_cast<int>(std::count_if(st.compare.begin(), st.compare.end(), [](const CompareCase& c) { return c.fine; }));
  const double fine_runs = st.rerun_best > 0 ? 1 + st.rerun_best + nfine_compare : 0;
  tr.after_planned = static_cast<double>(st.compare.size()) + fine_runs * tr.fine_cost;
  ev.on_result = [&](const Evaluations::Result& r) { tr.record(r); };
  if (journal.loaded() > 0 && !resumed_other.empty())
    tr.log("note: this folder's journal is of another version of the study (study.yaml differed); its runs are "
           "reused where a scene is the same, the rest is run");
  if (journal.loaded() > 0)
    tr.log(fmt::format("resuming from {}: {} evaluations journalled{}", journal.file().string(), journal.loaded(),
                       journal.dropped_partial_line() ? " (a partial last line, from a kill mid-write, was dropped)" : ""));
  tr.log(fmt::format("study {}: {} ({} families), algorithm {}, budget {} runs, search dx {}{}", st.name,
                     st.description.empty() ? "-" : st.description, st.spaces.size(), st.optimizer.algorithm,
                     st.optimizer.max_evals, st.plan.search_dx,
                     st.rerun_best > 0 ? fmt::format(", best {} re-run at dx {}", st.rerun_best, st.plan.fine_dx) : ""));
  for (std::size_t i = 0; i < st.spaces.size(); ++i) {
    const auto cs = constraints(layout(st.spaces[i], start_point(st.spaces[i], 0, st.optimizer.seed, st.context, st.constraints),
                                       st.context),
                                st.constraints, st.context);
    if (const ConstraintValue* w = worst_violation(cs, st.constraints.tolerance))
      tr.log(fmt::format("note: the start point of {} is infeasible ({} = {:.3g}: {})", st.spaces[i].family, w->name,
                         w->value, w->detail));
  }

  // 1. The bare tank: every objective part is divided by its value.
  const json& ref = ev.reference(Fidelity::search);

  // 2. The search.
  auto progress = [&](const SearchProgress& p) {
    tr.runs = p.runs;
    tr.best = p.best;
    const json& rec = *p.result->record;
    std::string what;
    if (rec["status"] == "ok")
      what = fmt::format("{:.4f}", ev.objective_of(rec));
    else
      what = fmt::format("{} ({})", rec["status"].get<std::string>(), rec.value("reason", ""));
    const std::string how = !p.result->ran ? "" : p.result->fresh ? fmt::format(", {}", hms(rec.value("seconds", 0.0))) : ", journal";
    const std::string b = p.best ? fmt::format("{:.4f}", ev.objective_of(*p.best)) : "-";
    tr.log(fmt::format("[{}/{}] {} {}: {}{}   best {}", p.runs, p.budget, p.family, params_text(rec), what, how, b));
    tr.status();
  };
  const SearchOutcome so = search(st.spaces, st.context, st.constraints, ev, st.optimizer, progress);
  for (const auto& s : so.stops) tr.log("search: " + s);
  tr.budget = tr.runs;  // a search that converged early leaves no runs to wait for

  // 3. The paper's designs at the search dx (not held to the study's
  // constraints: they are what the optimum is measured against).
  std::vector<const json*> cmp_search(st.compare.size(), nullptr), cmp_fine(st.compare.size(), nullptr);
  for (std::size_t k = 0; k < st.compare.size(); ++k) {
    const CompareCase& cc = st.compare[k];
    json cons = json::object();
    for (const auto& c : constraints(cc.layout, st.constraints, st.context)) cons[c.name] = c.value;
    const auto r = ev.evaluate(cc.layout, {}, Fidelity::search, "compare", {{"label", cc.name}, {"constraints", cons}});
    cmp_search[k] = r.record;
  }

  // 4. Multi-fidelity: the best few again at the fine dx, with their own reference.
  json fine = nullptr;
  std::vector<std::pair<const json*, const json*>> reruns;  // search record, fine record
  if (st.rerun_best > 0 && !so.ranked.empty()) {
    const json& fref = ev.reference(Fidelity::fine);
    const std::size_t K = std::min<std::size_t>(static_cast<std::size_t>(st.rerun_best), so.ranked.size());
    for (std::size_t i = 0; i < K; ++i) {
      const json& sr = *so.ranked[i];
      Layout l;
      l.family = sr["family"];
      for (const auto& [k2, v] : sr["params"].items()) l.params.emplace_back(k2, v.get<double>());
      for (const auto& [k2, v] : sr["dims"].items()) l.dims.emplace_back(k2, v.get<double>());
      l.baffles = YAML::Load(sr["baffles"].get<std::string>());
      // Material and clearances do not change with dx; plates come back from the scene.
      const auto r = ev.evaluate(l, {}, Fidelity::fine, "fine",
                                 {{"label", fmt::format("search rank {}", i + 1)}, {"search_n", sr["n"]}, {"material", sr["material"]}});
      reruns.emplace_back(&sr, r.record);
    }
    for (std::size_t k = 0; k < st.compare.size(); ++k)
      if (st.compare[k].fine)
        cmp_fine[k] = ev.evaluate(st.compare[k].layout, {}, Fidelity::fine, "compare", {{"label", st.compare[k].name}}).record;
    json rows = json::array();
    std::vector<std::pair<double, std::size_t>> by_fine;
    for (std::size_t i = 0; i < reruns.size(); ++i) {
      json row = {{"search_rank", i + 1},
                  {"search", brief(ev, *reruns[i].first)},
                  {"fine", brief(ev, *reruns[i].second)}};
      rows.push_back(row);
      if ((*reruns[i].second)["status"] == "ok") by_fine.emplace_back(ev.objective_of(*reruns[i].second), i);
    }
    std::stable_sort(by_fine.begin(), by_fine.end());
    json order = json::array();
    bool holds = by_fine.size() == reruns.size();
    for (std::size_t j = 0; j < by_fine.size(); ++j) {
      order.push_back(by_fine[j].second + 1);
      if (by_fine[j].second != j) holds = false;
    }
    fine = {{"dx", st.plan.fine_dx},
            {"reference", brief(ev, fref)},
            {"reruns", rows},
            {"fine_order_of_search_ranks", order},
            {"order_holds", by_fine.size() >= 2 ? json(holds) : json(nullptr)}};
  }

  // 5. Outputs.
  json summary;
  summary["study"] = st.name;
  summary["description"] = st.description;
  summary["file"] = st.file.string();
  summary["algorithm"] = st.optimizer.algorithm;
  summary["families"] = json::array();
  for (const auto& s : st.spaces) summary["families"].push_back(s.family);
  summary["search"] = {{"dx", st.plan.search_dx},
                       {"runs", so.runs},
                       {"budget", st.optimizer.max_evals},
                       {"objective_calls", so.calls},
                       {"stops", so.stops}};
  json spent = {{"journal_entries", journal.entries().size()}, {"resumed_with", journal.loaded()},
                {"solver_runs_this_session", ev.fresh_runs}, {"cache_hits_this_session", ev.cache_hits}};
  int runs_total = 0, invalid_total = 0, failed_total = 0;
  double solver_total = 0.0;
  for (const auto& e : journal.entries()) {
    const std::string s = e.value("status", "");
    if (s == "invalid") {
      ++invalid_total;
    } else if (!e.contains("same_run_as")) {  // a second description of a scene ran nothing
      ++runs_total;
      solver_total += e.value("seconds", 0.0);
      if (s != "ok") ++failed_total;
    }
  }
  spent["solver_runs"] = runs_total;
  spent["invalid_points"] = invalid_total;
  spent["failed_or_unstable"] = failed_total;
  summary["evaluations"] = spent;
  summary["time"] = {{"solver_seconds", solver_total},
                     {"solver_seconds_this_session", ev.fresh_seconds},
                     {"wall_seconds_this_session", tr.elapsed()}};
  summary["bare"] = brief(ev, ref);
  summary["budget"] = {{"material_area", st.constraints.material_area},
                       {"material_length", st.constraints.material_length}};
  json cmp = json::array();
  for (std::size_t k = 0; k < st.compare.size(); ++k) {
    json c = {{"case", st.compare[k].name}, {"family", st.compare[k].family}, {"search", brief(ev, *cmp_search[k])}};
    if (cmp_fine[k]) c["fine"] = brief(ev, *cmp_fine[k]);
    cmp.push_back(c);
  }
  summary["compare"] = cmp;
  summary["ranked"] = json::array();
  for (std::size_t i = 0; i < so.ranked.size() && i < 10; ++i) summary["ranked"].push_back(brief(ev, *so.ranked[i]));
  summary["fine"] = fine;
  // Which family wins, and by how much: the best of each.
  json per_family = json::object();
  for (const json* r : so.ranked) {
    const std::string fam = (*r)["family"];
    if (!per_family.contains(fam)) per_family[fam] = brief(ev, *r);
  }
  summary["best_per_family"] = per_family;
  if (so.best) {
    json b = brief(ev, *so.best);
    const double bv = ev.objective_of(*so.best);
    json vs = json::array();
    for (std::size_t k = 0; k < st.compare.size(); ++k) {
      if (st.compare[k].family != (*so.best)["family"] || (*cmp_search[k])["status"] != "ok") continue;
      const double cv = ev.objective_of(*cmp_search[k]);
      json row = {{"case", st.compare[k].name}, {"case_objective", cv}, {"best_minus_case", bv - cv}};
      if (cmp_fine[k] && (*cmp_fine[k])["status"] == "ok" && !reruns.empty() && (*reruns[0].second)["status"] == "ok") {
        const double cf = ev.objective_of(*cmp_fine[k]), bf = ev.objective_of(*reruns[0].second);
        row["fine"] = {{"case_objective", cf}, {"best_objective", bf}, {"best_minus_case", bf - cf}};
      }
      vs.push_back(row);
    }
    b["against_paper_same_family"] = vs;
    summary["best"] = b;
    // best.yaml: the best design as a scene, at the fine dx when it was re-run there.
    const bool at_fine = !reruns.empty() && (*reruns[0].second)["status"] == "ok";
    YAML::Node doc = st.plan.document(YAML::Load((*so.best)["baffles"].get<std::string>()),
                                      at_fine ? Fidelity::fine : Fidelity::search, 0);
    if (st.run_output) doc["output"] = YAML::Clone(st.run_output);
    else doc.remove("output");
    doc["name"] = st.name + "-best";
    absolutise(doc, st.plan.base_dir);
    YAML::Emitter e;
    e << doc;
    std::string head = fmt::format("# Best design of optimization study {} ({}), journal entry {}\n", st.name,
                                   st.file.string(), (*so.best)["n"].get<int>());
    head += fmt::format("# family {}: {}\n", (*so.best)["family"].get<std::string>(), params_text(*so.best));
    head += fmt::format("# objective {:.4f} at the search dx {} (the bare tank scores 1)", bv, st.plan.search_dx);
    if (at_fine) head += fmt::format("; {:.4f} at the fine dx {}", ev.objective_of(*reruns[0].second), st.plan.fine_dx);
    head += fmt::format("\n# material {:.5g} m^2/m, {:.4g} m of plate\n", (*so.best)["material"]["area"].get<double>(),
                        (*so.best)["material"]["length"].get<double>());
    head += "# slosh run best.yaml --out DIR\n";
    sph::io::write_text_atomic(opt.out / "best.yaml", head + e.c_str() + "\n");
    summary["best_scene"] = (opt.out / "best.yaml").string();
  } else {
    summary["best"] = nullptr;
  }
  sph::io::write_text_atomic(opt.out / "summary.json", summary.dump(2) + "\n");

  // summary.csv: one row per scored design, ratios against the bare tank.
  const std::vector<std::string> cols = design_parts(st.objective);
  std::ostringstream csv;
  csv << "label,kind,fidelity,family,status,objective";
  for (const auto& c : cols) csv << "," << csv_cell(c + " ratio");
  csv << ",material_area,material_length,params,journal_n\n";
  auto row = [&](const std::string& label, const json& rec) {
    const json sc = ev.score_json(rec);
    csv << csv_cell(label) << "," << rec["kind"].get<std::string>() << "," << rec["fidelity"].get<std::string>() << ","
        << rec["family"].get<std::string>() << "," << rec["status"].get<std::string>() << ",";
    if (!sc.is_null()) csv << fmt::format("{:.6g}", sc["objective"].get<double>());
    for (const auto& c : cols) {
      csv << ",";
      if (!sc.is_null() && sc["ratios"].contains(c)) csv << fmt::format("{:.6g}", sc["ratios"][c].get<double>());
    }
    csv << "," << fmt::format("{:.6g}", rec["material"]["area"].get<double>()) << ","
        << fmt::format("{:.6g}", rec["material"]["length"].get<double>()) << "," << csv_cell(params_text(rec)) << ","
        << rec["n"].get<int>() << "\n";
  };
  row("bare", ref);
  if (so.best) row("best", *so.best);
  for (std::size_t i = 1; i < so.ranked.size() && i < 10; ++i) row(fmt::format("rank {}", i + 1), *so.ranked[i]);
  for (std::size_t k = 0; k < st.compare.size(); ++k) row(st.compare[k].name, *cmp_search[k]);
  if (!fine.is_null()) {
    for (const auto& e : journal.entries())
      if (e["kind"] == "reference" && e["fidelity"] == "fine") {
        row("bare", e);
        break;
      }
    for (std::size_t i = 0; i < reruns.size(); ++i) row(fmt::format("rank {}", i + 1), *reruns[i].second);
    for (std::size_t k = 0; k < st.compare.size(); ++k)
      if (cmp_fine[k]) row(st.compare[k].name, *cmp_fine[k]);
  }
  sph::io::write_text_atomic(opt.out / "summary.csv", csv.str());

  if (so.best) {
    tr.log(fmt::format("best: {} {}: objective {:.4f} (journal entry {}), {} solver runs, {} solver time in all",
                       (*so.best)["family"].get<std::string>(), params_text(*so.best), ev.objective_of(*so.best),
                       (*so.best)["n"].get<int>(), runs_total, hms(solver_total)));
    if (st.spaces.size() > 1)
      for (const auto& [fam, r] : per_family.items())
        tr.log(fmt::format("  best {}: {} objective {:.4f}", fam, params_text(r), r["objective"].get<double>()));
    for (const auto& v : summary["best"]["against_paper_same_family"])
      tr.log(fmt::format("  against {}: {:.4f} ({:+.4f})", v["case"].get<std::string>(), v["case_objective"].get<double>(),
                         v["best_minus_case"].get<double>()));
    if (!fine.is_null() && !fine["order_holds"].is_null())
      tr.log(fmt::format("  fine dx {}: the order of the best {} {}", st.plan.fine_dx, reruns.size(),
                         fine["order_holds"].get<bool>() ? "holds" : "does not hold"));
  } else {
    tr.log("no feasible design completed");
  }
  return summary;
}

}  // namespace optimize
