// The trade-off page (slosh tradeoff's folder, docs/tradeoff.md): plate
// material against load, the front, every design, the recommended design of
// each budget and the searches behind them. Each section is its own function.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <fmt/format.h>
#include "commands.hpp"
#include "report_pages.hpp"
#include "studies/gnuplot.hpp"
#include "studies/report.hpp"
#include "tradeoff_words.hpp"

namespace slosh::pages {

using html::Row;

namespace {

// The score of a point in one excitation (its combined score when there is one).
double score_in(const json& p, const std::string& excitation) {
  if (!excitation.empty() && p.contains("per_excitation") && p["per_excitation"].contains(excitation))
    return p["per_excitation"][excitation].get<double>();
  return p.value("objective", NAN);
}

void draw_tradeoff(const json& front, const std::vector<std::string>& panels, const fs::path& out) {
  std::string data, plots;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const std::string& ex = panels[k];
    std::vector<std::vector<std::string>> d, f, fine, paper;
    for (const auto& p : front["designs"]) d.push_back({gnum(p["material"]["area"].get<double>()), gnum(score_in(p, ex))});
    for (const auto& p : front["front"]) {
      f.push_back({gnum(p["material"]["area"].get<double>()), gnum(score_in(p, ex))});
      if (p.contains("fine") && p["fine"].contains("objective"))
        fine.push_back({gnum(p["material"]["area"].get<double>()), gnum(score_in(p["fine"], ex))});
    }
    for (const auto& p : front["paper"])
      // A datablock's string column is double-quoted (single quotes would be drawn).
      paper.push_back({gnum(p["material"]["area"].get<double>()), gnum(score_in(p, ex)), fmt::format("\"{}\"", p.value("label", ""))});
    data += datablock(fmt::format("d{}", k), d) + datablock(fmt::format("f{}", k), f) +
            datablock(fmt::format("x{}", k), fine) + datablock(fmt::format("p{}", k), paper);
    plots += fmt::format(
        "set title {1}\n"
        "plot $d{0} u 1:2 w p pt 7 ps 0.9 lc rgb '#b0b0b0' t 'designs searched (dominated)', "
        "$f{0} u 1:2 w lp pt 7 ps 1.4 lw 2 lc rgb '#1f5fa8' t 'front, search dx', "
        "$x{0} u 1:2 w p pt 6 ps 2.2 lw 2 lc rgb '#c0392b' t 'front re-run at the fine dx', "
        "$p{0} u 1:2 w p pt 5 ps 1.1 lc rgb '#2e8b57' t 'the paper''s designs (search dx)', "
        "$p{0} u 1:2:3 w labels offset 1.2,0.6 font ',9' tc rgb '#2e8b57' notitle\n",
        k, quoted(ex.empty() ? "combined score" : "excitation " + ex));
  }
  studies::run_gnuplot(data + png_head(out, 1300, static_cast<int>(620 * panels.size())) +
                           "set grid\nset key outside right top\nset xlabel 'plate material [m^2/m]'\n"
                           "set ylabel 'score (bare tank = 1, lower is better)'\n" +
                           fmt::format("set multiplot layout {},1\n", panels.size()) + plots + "unset multiplot\nunset output\n",
                       out);
}

// Score against evaluation number, one line per budget (its best so far).
void draw_search_history(const json& front, const fs::path& out) {
  std::map<int, double> score;
  for (const auto& p : front["designs"]) score[p["journal_n"].get<int>()] = p.value("objective", NAN);
  std::string data, plot = "plot ";
  int k = 0;
  for (const auto& b : front["budgets"]) {
    std::vector<std::vector<std::string>> rows;
    double best = INFINITY;
    int i = 0;
    for (const auto& n : b["history"]) {
      const double v = score.count(n.get<int>()) ? score[n.get<int>()] : NAN;
      if (std::isfinite(v)) best = std::min(best, v);
      rows.push_back({std::to_string(++i), gnum(v), gnum(best)});
    }
    data += datablock(fmt::format("h{}", k), rows);
    plot += fmt::format("{}$h{} u 1:2 w p pt 7 ps 0.8 lc {} notitle, $h{} u 1:3 w l lw 2 lc {} t {}", k ? ", " : "", k, k + 1, k,
                        k + 1, quoted(fmt::format("best so far, budget {}", b["label"].get<std::string>())));
    ++k;
  }
  studies::run_gnuplot(data + png_head(out, 1100, 500) +
                           "set grid\nset key outside right top\nset xlabel 'evaluation of the budget''s search'\n"
                           "set ylabel 'score (bare tank = 1)'\n" + plot + "\nunset output\n",
                       out);
}

std::vector<std::string> ratio_columns(const json& front) {
  std::set<std::string> cols;
  for (const auto* list : {&front["designs"], &front["paper"]})
    for (const auto& p : *list)
      if (p.contains("ratios"))
        for (const auto& [k, v] : p["ratios"].items()) cols.insert(k);
  return {cols.begin(), cols.end()};
}

// Every design of front.json, the searched and the compared, by journal entry.
std::map<int, const json*> points_by_entry(const json& front) {
  std::map<int, const json*> by_n;
  for (const char* list : {"designs", "paper"})
    for (const auto& p : front[list]) by_n[p["journal_n"].get<int>()] = &p;
  return by_n;
}

Row design_row(const json& p, const std::string& rank, const std::vector<std::string>& ratios) {
  Row row;
  row.highlight = p.value("on_front", false);
  row.key = std::to_string(p["journal_n"].get<int>());
  row.cells = {{rank, "num"},
               {row.key, "num"},
               {source_words(p), ""},
               {p.value("family", ""), ""},
               {params_text(p["params"]), ""},
               ncell(p["material"]["area"]),
               ncell(p.value("objective", json(nullptr)))};
  for (const auto& c : ratios) row.cells.push_back(ncell(p.contains("ratios") && p["ratios"].contains(c) ? p["ratios"][c] : json(nullptr)));
  const double secs = p.value("seconds", 0.0) + (p.contains("fine") ? p["fine"].value("seconds", 0.0) : 0.0);
  row.cells.push_back(ncell(p.value("fine_objective", json(nullptr))));
  row.cells.push_back(ncell(p["uncertainty"]));
  row.cells.push_back({p.value("uncertainty_source", ""), "dim"});
  row.cells.push_back(ncell(secs));
  row.cells.push_back({p.value("status", ""), ""});
  row.cells.push_back({p.contains("guarded") ? std::to_string(p["guarded"].get<long>()) : "-", "num"});
  row.cells.push_back({p.value("on_front", false) ? "yes" : "no", ""});
  row.cells.push_back({fmt::format("{}", fmt::join(p.value("recommended_for", std::vector<std::string>{}), ";")), ""});
  return row;
}

// The design table: every searched design and the paper's, ranked by the
// search score with ties where the uncertainties overlap.
void design_table(Report& r, const json& front, const std::vector<std::string>& ratios, const std::string& id,
                  const std::vector<const json*>& points) {
  std::vector<double> score, err;
  for (const json* p : points) {
    score.push_back(p->value("objective", INFINITY));
    err.push_back((*p)["uncertainty"].is_number() ? (*p)["uncertainty"].get<double>() : 0.0);
  }
  std::vector<Row> rows;
  for (const auto& k : studies::rank_with_ties(score, err)) rows.push_back(design_row(*points[k.index], k.label, ratios));
  r.page.table(design_columns(ratios, front["excitations"].size()), rows, id);
}

// A budget's scene (recommended/budget_<label>.yaml), when it can be read.
std::optional<geometry::Scene> budget_scene(const Report& r, const json& b) {
  if (!b.contains("scene")) return std::nullopt;
  try {
    return load_scene_or_case((r.dir / b["scene"].get<std::string>()).string(), "", {});
  } catch (const std::exception&) {
    return std::nullopt;  // the page names the design by its parameters instead
  }
}

// Whether a budget's scene is of design p: its first line names the journal
// entry it was written for (a folder of an older version of the study may
// hold another design's).
bool scene_is_of(const Report& r, const json& b, const json& p) {
  std::ifstream in(r.dir / b.value("scene", ""));
  std::string head;
  std::getline(in, head);
  const std::string entry = fmt::format("journal entry {}", p["journal_n"].get<int>());
  return head.size() >= entry.size() && head.compare(head.size() - entry.size(), entry.size(), entry) == 0;
}

// A recommended design in words: its scene's baffles, or what front.json
// says of it when the scene cannot be read or is another design's.
std::string design_words(const Report& r, const json& b, const json& p) {
  const auto scene = scene_is_of(r, b, p) ? budget_scene(r, b) : std::nullopt;
  if (scene) return layout_words(*scene);
  if (p.value("source", "") == "paper") return fmt::format("the paper's {} ({})", p.value("label", ""), p.value("family", ""));
  return fmt::format("{} {}", p.value("family", ""), params_text(p["params"]));
}

std::string score_with_uncertainty(const json& p) {
  return num(p["objective"]) + (p["uncertainty"].is_number() ? " ± " + num(p["uncertainty"]) : std::string());
}

// One budget's row of the answer: its recommended design against the bare tank.
Row answer_row(const Report& r, const json& front, const json& b, const json* p) {
  Row row;
  row.cells = {{b["label"].get<std::string>(), ""}, ncell(b["material_area"])};
  if (!p) {
    row.cells.push_back({"none: no feasible design completed", "dim"});
    row.cells.resize(answer_columns(front).size(), {"-", "dim"});
    return row;
  }
  row.key = std::to_string((*p)["journal_n"].get<int>());
  const double v = (*p)["objective"].get<double>();
  for (html::Cell c : {html::Cell{design_words(r, b, *p), ""}, {found_by(front, *p), ""}, ncell((*p)["material"]["area"]),
                       {score_with_uncertainty(*p), "num"}, ncell(100.0 * (1.0 - v)),
                       ncell(p->value("fine_objective", json(nullptr)))})
    row.cells.push_back(c);
  return row;
}

// The answer table: each budget's recommended design, however it was found.
void answer_table(Report& r, const json& front) {
  const auto by_n = points_by_entry(front);
  std::vector<Row> rows;
  for (const auto& b : front["budgets"]) {
    const auto it = b["recommended"].is_number() ? by_n.find(b["recommended"].get<int>()) : by_n.end();
    rows.push_back(answer_row(r, front, b, it == by_n.end() ? nullptr : it->second));
  }
  r.page.table(answer_columns(front), rows, "recommendations");
  r.page.glossary(answer_glossary(front));
}

// The paper's recommended double T (case 19) against the front.
std::string paper_design_answer(const json& front) {
  std::string s;
  for (const auto& c : front["paper"]) {
    if (c.value("label", "") != "case19") continue;
    const double a = c["material"]["area"].get<double>(), v = c["objective"].get<double>();
    const json* best = nullptr;
    for (const auto& p : front["front"])
      if (p["material"]["area"].get<double>() <= a * (1 + 1e-9)) best = &p;
    s += fmt::format("The paper's recommended double T (case 19, {} m^2/m) scores {} at the search dx{}; ", num(a), num(v),
                     c["fine_objective"].is_number() ? fmt::format(" and {} at the fine dx", num(c["fine_objective"])) : "");
    if (!best) {
      s += "no searched design uses as little material. ";
    } else {
      const double bv = (*best)["objective"].get<double>();
      const double u = std::hypot((*best)["uncertainty"].is_number() ? (*best)["uncertainty"].get<double>() : 0.0,
                                  c["uncertainty"].is_number() ? c["uncertainty"].get<double>() : 0.0);
      s += fmt::format("the front's best design with no more material ({} {}, {} m^2/m) scores {}: {}. ",
                       (*best)["family"].get<std::string>(), params_text((*best)["params"]), num((*best)["material"]["area"]),
                       num(bv),
                       std::abs(bv - v) < u ? "a tie within the uncertainty"
                       : bv < v             ? fmt::format("{:.0f} % less load than case 19", 100.0 * (v - bv) / v)
                                            : fmt::format("{:.0f} % more load than case 19", 100.0 * (bv - v) / v));
    }
  }
  return s;
}

// What a score is (one run from rest) and what its uncertainty leaves out.
std::string sample_caveat(const json& front) {
  std::string s;
  s += "Every score is one run (one sample) per design, started from rest: the start-up transient and the first impacts, "
       "not a periodic state; ";
  s += front.value("fine_dx", 0.0) > 0
           ? "the uncertainty is the resolution error (fine against search dx), and the run-to-run spread of impact peaks "
             "is not in it."
           : "no design was re-run at a finer dx, so no uncertainty is measured: differences of a few per cent may be "
             "resolution error or chance.";
  return s;
}

// The answer: each budget's recommended design against the bare tank, and the
// paper's recommended double T (case 19) against the front.
void answer_section(Report& r, const json& front) {
  r.page.h2("The answer", "answer");
  answer_table(r, front);
  const std::string paper = paper_design_answer(front);
  if (!paper.empty()) r.page.para(paper, "answer");
  r.page.para(sample_caveat(front), "dim");
}

// The front against every design searched and the paper's, one panel per
// excitation beside the combined score.
void material_section(Report& r, const json& front) {
  r.page.h2("Material against score", "tradeoff");
  std::vector<std::string> panels = {""};
  if (front["excitations"].size() > 1)
    for (const auto& e : front["excitations"]) panels.push_back(e["name"].get<std::string>());
  r.picture("tradeoff.png",
            fmt::format("Score (the bare tank scores 1) against plate material. Grey: designs the searches ran; blue: "
                        "the front (no design has less material and a lower score); {}green: the paper's designs in the "
                        "same scene at the search dx {}.",
                        front.value("fine_dx", 0.0) > 0 ? fmt::format("red rings: the front's re-runs at dx {}; ", num(front["fine_dx"]))
                                                        : std::string(),
                        num(front["search_dx"])),
            [&](const fs::path& out) { draw_tradeoff(front, panels, out); });
  const json& held = front["fine"];
  if (!held["holds"].is_null())
    r.page.para(fmt::format("At the fine dx the front {}: {} re-run designs, {} dominated there by another re-run design.",
                            held["holds"].get<bool>() ? "held" : "did not hold", held["rerun"].get<int>(),
                            held["dropped"].size()));
}

void front_section(Report& r, const json& front, const std::vector<std::string>& ratios) {
  r.page.h2("The front", "front-table");
  std::vector<const json*> fp;
  for (const auto& p : front["front"]) fp.push_back(&p);
  design_table(r, front, ratios, "front", fp);
  r.page.glossary(design_glossary(front));
}

void designs_section(Report& r, const json& front, const std::vector<std::string>& ratios) {
  r.page.h2("Every design", "designs-table");
  r.page.para("The searched designs and the paper's compared ones, ranked by the score at the search dx; shaded rows "
              "are on the front.");
  std::vector<const json*> all;
  for (const auto& p : front["designs"]) all.push_back(&p);
  for (const auto& p : front["paper"]) all.push_back(&p);
  design_table(r, front, ratios, "designs", all);
  r.page.glossary(design_glossary(front));
}

// One budget's recommended design p: its layout, and its histories and
// snapshot when its fine run was kept.
void recommended_design(Report& r, const json& front, const json& b, const json* p, const fs::path& bare_run) {
  const std::string label = b["label"].get<std::string>();
  r.page.h3(fmt::format("Budget {}: {}", label, design_words(r, b, *p)));
  const std::string params = params_text((*p)["params"]);
  r.page.para(fmt::format("{}; journal entry {}, {}{}.", found_by(front, *p), (*p)["journal_n"].get<int>(),
                          p->value("family", ""), params.empty() ? "" : " " + params),
              "dim");
  // Over several conditions: its score under each, and where it helps least.
  if (front["excitations"].size() > 1 && p->contains("per_excitation") && (*p)["per_excitation"].is_object()) {
    std::vector<std::string> parts;
    std::string worst;
    double worst_v = -INFINITY;
    for (const auto& e : front["excitations"]) {
      const std::string name = e["name"].get<std::string>();
      if (!(*p)["per_excitation"].contains(name)) continue;
      const double v = (*p)["per_excitation"][name].get<double>();
      parts.push_back(fmt::format("{} {}", name, num(v)));
      if (v > worst_v) {
        worst_v = v;
        worst = name;
      }
    }
    if (!worst.empty())
      r.page.para(fmt::format("Its score under each condition (against the bare tank under the same): {}. It helps least "
                              "under {} ({}{}).",
                              fmt::join(parts, ", "), worst, num(worst_v),
                              worst_v > 1 ? ", where it loads the tank more than no baffle" : ""));
  }
  // Pictures are named after the budget's scene file, whose name the trade-off already made safe.
  const fs::path scene = r.dir / b.value("scene", "");
  const std::string safe = scene.stem().string();
  if (scene_is_of(r, b, *p))
    r.picture("layout_" + safe + ".png", "The layout to scale as run at the fine dx (probes marked).", [&](const fs::path& out) {
      draw_layout_png(load_scene_or_case(scene.string(), "", {}), out, 1200);
    });
  else
    r.page.para(fmt::format("No layout: {} is not of this design.", b.value("scene", "(no scene)")), "dim");
  const fs::path run = p->contains("fine") ? fine_run(r.dir, (*p)["fine"]) : fs::path();
  if (run.empty()) {
    r.page.para("No kept run at the fine dx (output.keep_runs: fine keeps them): no histories or snapshot.", "dim");
    return;
  }
  r.picture("histories_" + safe + ".png", "P1, P3, the right wall and the bottom against the bare tank's, at the fine dx.",
            [&](const fs::path& out) { draw_histories(run, bare_run, label, out); });
  const fs::path snap = phase_snapshot(run);
  if (!snap.empty())
    r.picture("snapshot_" + safe + ".png",
              "Particles coloured by pressure at 3T/4 of the last whole period of the run (the paper's phase, 3T + 3T/4, "
              "needs a longer run), baffles black.",
              [&](const fs::path& out) { draw_snapshot_png(snap, out, 1200, "", label); });
}

void recommended_section(Report& r, const json& front) {
  r.page.h2("The recommended designs", "recommended");
  std::set<int> shown;
  const fs::path bare_run = fine_run(r.dir, front.value("bare_fine", json(nullptr)));
  const auto by_n = points_by_entry(front);
  for (const auto& b : front["budgets"]) {
    if (!b["recommended"].is_number() || !shown.insert(b["recommended"].get<int>()).second) continue;
    const auto it = by_n.find(b["recommended"].get<int>());
    if (it != by_n.end()) recommended_design(r, front, b, it->second, bare_run);
  }
}

void searches_section(Report& r, const json& front) {
  r.page.h2("The searches", "history");
  r.picture("history.png", "Score of each completed design against its evaluation number in its budget's search, and the best so far.",
            [&](const fs::path& out) { draw_search_history(front, out); });
  std::vector<std::string> stops;
  for (const auto& b : front["budgets"]) {
    for (const auto& s : b["stops"]) stops.push_back(fmt::format("{}: {}", b["label"].get<std::string>(), s.get<std::string>()));
    if (!b["families_without_feasible"].empty())
      stops.push_back(fmt::format("{}: no feasible {} under this budget", b["label"].get<std::string>(),
                                  fmt::join(b["families_without_feasible"].get<std::vector<std::string>>(), ", ")));
  }
  r.page.list(stops);
  r.page.para("No convergence study is part of a trade-off; the fine re-runs give each recommended design's resolution error.", "dim");
}

void sources_section(Report& r, const json& front, const json& summary) {
  const json& ev = front["evaluations"];
  provenance(r, summary.value("provenance", json(nullptr)),
             {fmt::format("study file: {}", front["file"].get<std::string>()),
              fmt::format("search dx {}, fine dx {}", num(front["search_dx"]), num(front["fine_dx"])),
              fmt::format("solver runs {}, journal entries {}, solver time {:.0f} s", ev.value("solver_runs", 0),
                          ev.value("journal_entries", 0), front.value("solver_seconds", 0.0)),
              fmt::format("bare tank scene hash {}",
                          front["bare"].contains("scene_hashes") ? front["bare"]["scene_hashes"].dump() : "-")});
  for (const char* f : {"front.csv", "designs.csv"})
    if (fs::exists(r.dir / f)) fs::copy_file(r.dir / f, r.out / f, fs::copy_options::overwrite_existing);
  r.page.para("Tables for a spreadsheet: front.csv and designs.csv beside this page.");
}

// Over several conditions: each recommended design's score under each, beside
// the compared designs' (list a single-condition optimum under compare.cases
// to see it here beside the envelope's), with the condition where each helps
// least.
void conditions_section(Report& r, const json& front) {
  if (front["excitations"].size() < 2) return;
  r.page.h2("Per condition: the recommended designs beside the compared ones", "conditions");
  std::vector<html::Column> cols = {{"design", "label"}, {"source", "source"}};
  for (const auto& e : front["excitations"])
    cols.push_back({fmt::format("{} (weight {})", e["name"].get<std::string>(), num(e["weight"])),
                    "objective " + e["name"].get<std::string>()});
  cols.push_back({"combined", "objective"});
  cols.push_back({"helps least under", ""});
  std::vector<html::Row> rows;
  const auto by_n = points_by_entry(front);
  auto row_of = [&](const json& p, const std::string& source) {
    html::Row row;
    row.key = fmt::format("{}", p.value("journal_n", 0));
    row.cells = {{p.value("source", "") == "paper" ? p.value("label", "") : fmt::format("{} {}", p.value("family", ""), params_text(p["params"])), ""},
                 {source, ""}};
    std::string worst;
    double wv = -INFINITY;
    for (const auto& e : front["excitations"]) {
      const std::string n = e["name"].get<std::string>();
      const json v = p.contains("per_excitation") && p["per_excitation"].contains(n) ? p["per_excitation"][n] : json(nullptr);
      row.cells.push_back(ncell(v));
      if (v.is_number() && v.get<double>() > wv) {
        wv = v.get<double>();
        worst = n;
      }
    }
    row.cells.push_back(ncell(p.value("objective", json(nullptr))));
    row.cells.push_back({worst.empty() ? "-" : worst, ""});
    return row;
  };
  std::set<int> shown;
  for (const auto& b : front["budgets"]) {
    if (!b["recommended"].is_number() || !shown.insert(b["recommended"].get<int>()).second) continue;
    const auto it = by_n.find(b["recommended"].get<int>());
    if (it == by_n.end()) continue;
    html::Row row = row_of(*it->second, "recommended for " + b["label"].get<std::string>());
    row.highlight = true;
    rows.push_back(row);
  }
  for (const auto& p : front["paper"])
    if (!p.contains("journal_n") || !shown.count(p["journal_n"].get<int>())) rows.push_back(row_of(p, "compared"));
  r.page.table(cols, rows, "conditions");
}

// What was studied: the tank, its filling and its motion, read from the first
// budget's scene (every budget's designs are put into the same base scene);
// the study's name when no budget has one.
std::string study_title(const Report& r, const json& front) {
  for (const auto& b : front["budgets"])
    if (const auto scene = budget_scene(r, b)) {
      // A scene holds its excitation's motion; with several, the page names them in its plots.
      const std::size_t n = front["excitations"].size();
      return fmt::format("Baffle trade-off: {}, {}", tank_words(*scene),
                         n > 1 ? fmt::format("{} excitations", n) : motion_words(scene->motion));
    }
  return fmt::format("Baffle trade-off: study {}", front["study"].get<std::string>());
}

}  // namespace

void tradeoff_page(Report& r) {
  const json front = read_json(r.dir / "front.json");
  const json summary = fs::exists(r.dir / "summary.json") ? read_json(r.dir / "summary.json") : json::object();
  r.page = html::Page(study_title(r, front));
  r.page.para(fmt::format("Study {} ({}): {}", front["study"].get<std::string>(), front["file"].get<std::string>(),
                          front.value("description", "")),
              "dim");
  answer_section(r, front);
  material_section(r, front);
  const auto ratios = ratio_columns(front);
  front_section(r, front, ratios);
  designs_section(r, front, ratios);
  conditions_section(r, front);
  recommended_section(r, front);
  searches_section(r, front);
  sources_section(r, front, summary);
}

}  // namespace slosh::pages
