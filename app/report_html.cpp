// slosh report DIR --html: the page a reviewing engineer opens
// (docs/report.md). It reads what the commands wrote (front.json for a
// trade-off, summary.json and journal.jsonl for an optimization, summary.csv
// for a study, summary.json and the histories for a run) and writes
// DIR/report/index.html with its pictures beside it and the CSV tables a
// spreadsheet takes.
#include "report_html.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include "commands.hpp"
#include "html.hpp"
#include "optimize/journal.hpp"
#include "sph/csv.hpp"
#include "sph/io.hpp"
#include "studies/build_info.hpp"
#include "studies/gnuplot.hpp"
#include "studies/report.hpp"

namespace slosh {

namespace fs = std::filesystem;
using nlohmann::json;
using html::Cell;
using html::Row;

namespace {

// Numbers on the page: four significant digits (the CSV files keep six).
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-"); }
std::string num(const json& v) { return v.is_number() ? num(v.get<double>()) : std::string("-"); }
Cell ncell(const json& v) { return {num(v), "num"}; }
Cell ncell(double v) { return {num(v), "num"}; }

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("report: cannot read {}", file.string()));
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(fmt::format("report: {}: not JSON ({})", file.string(), e.what()));
  }
}

std::string params_text(const json& params) {
  std::string s;
  if (params.is_object())
    for (const auto& [k, v] : params.items()) s += fmt::format("{}{}={}", s.empty() ? "" : " ", k, num(v));
  return s;
}

// A gnuplot datablock.
std::string datablock(const std::string& name, const std::vector<std::vector<std::string>>& rows) {
  std::string s = "$" + name + " << EOD\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) s += (i ? " " : "") + r[i];
    s += "\n";
  }
  if (rows.empty()) s += "NaN NaN\n";
  return s + "EOD\n";
}
std::string quoted(const std::string& s) { return studies::gnuplot_string(s); }
std::string gnum(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : "NaN"; }

std::string png_head(const fs::path& out, int w, int h) {
  return fmt::format("set terminal pngcairo size {},{} noenhanced font ',11'\nset output {}\n", w, h,
                     quoted(studies::gnuplot_part_path(out).string()));
}

// A run's history file, when it has one.
std::optional<sph::io::CsvTable> read_history(const fs::path& csv) {
  if (!fs::exists(csv)) return std::nullopt;
  return sph::io::CsvTable::read(csv);
}

// One history column, thinned to at most n points (every k-th sample); empty
// when the file or the column is missing.
std::vector<std::pair<double, double>> history(const std::optional<sph::io::CsvTable>& t, const std::string& column,
                                               std::size_t n = 3000) {
  std::vector<std::pair<double, double>> out;
  const auto c = t ? t->find(column) : std::nullopt;
  if (!c) return out;
  const std::size_t tc = t->column("t");
  const std::size_t k = std::max<std::size_t>(1, t->rows() / n);
  for (std::size_t r = 0; r < t->rows(); r += k) out.emplace_back(t->number(r, tc), t->number(r, *c));
  return out;
}

struct Report {
  fs::path dir, out;             // the folder reported on; its report/ folder
  bool plots = true;
  html::Page page{"report"};
  std::vector<fs::path> images;
  std::vector<std::string> notes;

  // Draws a picture by f(out) and puts it on the page; a failure is a note,
  // not the end of the report.
  template <class F>
  void picture(const std::string& file, const std::string& caption, F&& draw) {
    if (!plots) return;
    try {
      draw(out / file);
      images.push_back(out / file);
      page.figure(file, caption);
    } catch (const std::exception& e) {
      notes.push_back(fmt::format("{}: not drawn: {}", file, e.what()));
      page.para(fmt::format("({} could not be drawn: {})", file, e.what()), "dim");
    }
  }
};

// Histories of a design's run against the bare tank's: P1, P3, the right
// wall and the bottom (whichever the runs recorded).
void draw_histories(const fs::path& run, const fs::path& bare, const std::string& title, const fs::path& out) {
  struct Panel {
    const char* file;
    const char* column;
    const char* unit;
  };
  const Panel panels[] = {{"probes.csv", "P1", "p [Pa]"}, {"probes.csv", "P3", "p [Pa]"},
                          {"loads.csv", "right", "load [N/m]"}, {"loads.csv", "bottom", "load [N/m]"}};
  // Each file read once, for all its panels.
  std::map<std::string, std::optional<sph::io::CsvTable>> design, bare_tank;
  for (const char* f : {"probes.csv", "loads.csv"}) {
    design[f] = read_history(run / f);
    bare_tank[f] = bare.empty() ? std::nullopt : read_history(bare / f);
  }
  std::string data, plots;
  int n = 0;
  for (const Panel& p : panels) {
    const auto d = history(design.at(p.file), p.column), b = history(bare_tank.at(p.file), p.column);
    if (d.empty()) continue;
    auto rows = [](const std::vector<std::pair<double, double>>& v) {
      std::vector<std::vector<std::string>> r;
      for (const auto& [t, y] : v) r.push_back({gnum(t), gnum(y)});
      return r;
    };
    data += datablock(fmt::format("d{}", n), rows(d)) + datablock(fmt::format("b{}", n), rows(b));
    plots += fmt::format("set title {1}\nset ylabel {2}\nset xlabel 't [s]'\n"
                         "plot $b{0} u 1:2 w l lc rgb '#999999' t 'bare tank', $d{0} u 1:2 w l lw 1.5 lc rgb '#1f5fa8' t 'design'\n",
                         n, quoted(fmt::format("{} ({})", p.column, title)), quoted(p.unit));
    ++n;
  }
  if (n == 0) throw std::runtime_error(fmt::format("no histories in {}", run.string()));
  const int rows_n = (n + 1) / 2;
  studies::run_gnuplot(data + png_head(out, 1300, 380 * rows_n) + "set grid\nset key top right\n" +
                           fmt::format("set multiplot layout {},2\n", rows_n) + plots + "unset multiplot\nunset output\n",
                       out);
}

// The run folder of a record's first scene at the fine dx, when it was kept.
fs::path fine_run(const fs::path& dir, const json& rec) {
  if (!rec.is_object() || !rec.contains("scene_hashes") || rec["scene_hashes"].empty()) return {};
  const fs::path p = dir / "runs" / ("fine_" + rec["scene_hashes"][0].get<std::string>());
  return fs::is_directory(p) ? p : fs::path();
}

fs::path phase_snapshot(const fs::path& run) {
  if (run.empty() || !fs::is_directory(run / "snapshots")) return {};
  std::vector<fs::path> at;
  for (const auto& e : fs::directory_iterator(run / "snapshots"))
    if (e.path().filename().string().rfind("at_", 0) == 0 && e.path().extension() == ".vtp") at.push_back(e.path());
  std::sort(at.begin(), at.end());
  return at.empty() ? fs::path() : at.back();
}

void provenance(Report& r, const json& prov, const std::vector<std::string>& extra) {
  r.page.h2("Provenance", "provenance");
  std::vector<std::string> items;
  if (prov.is_object()) {
    items.push_back("command: " + prov.value("command", std::string("-")));
    items.push_back("build (git): " + prov.value("build", std::string("-")));
    items.push_back("finished: " + prov.value("finished", std::string("-")));
    items.push_back(fmt::format("threads: {}", prov.value("threads", 0)));
  }
  for (const auto& e : extra) items.push_back(e);
  items.push_back(std::string("report made by build ") + studies::build_id());
  r.page.list(items);
}

// ---- trade-off ---------------------------------------------------------------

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

// The design table: every searched design and the paper's, ranked by the
// search score with ties where the uncertainties overlap.
void design_table(Report& r, const std::vector<std::string>& ratios, const std::string& id,
                  const std::vector<const json*>& points) {
  std::vector<double> score, err;
  for (const json* p : points) {
    score.push_back(p->value("objective", INFINITY));
    err.push_back((*p)["uncertainty"].is_number() ? (*p)["uncertainty"].get<double>() : 0.0);
  }
  const auto ranked = studies::rank_with_ties(score, err);
  std::vector<std::string> header = {"rank", "journal_n", "source", "family", "params", "material_area [m^2/m]",
                                     "objective"};
  for (const auto& c : ratios) header.push_back(c + " ratio");
  for (const char* h : {"fine_objective", "uncertainty", "uncertainty_source", "seconds", "status", "guarded",
                        "on_front", "recommended_for"})
    header.push_back(h);
  std::vector<Row> rows;
  for (const auto& k : ranked) {
    const json& p = *points[k.index];
    Row row;
    row.highlight = p.value("on_front", false);
    row.cells = {{k.label, "num"},
                 {std::to_string(p["journal_n"].get<int>()), "num"},
                 {p["source"] == "paper" ? p.value("label", "paper") : "search", ""},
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
    rows.push_back(std::move(row));
  }
  r.page.table(header, rows, id);
}

// The answer paragraph: each budget's recommended design against the bare
// tank, and the paper's recommended double T (case 19) against the front.
std::string tradeoff_answer(const json& front) {
  std::map<int, const json*> by_n;
  for (const auto& p : front["designs"]) by_n[p["journal_n"].get<int>()] = &p;
  std::string s;
  for (const auto& b : front["budgets"]) {
    const std::string head = fmt::format("Under {} ({} m^2/m of plate)", b["label"].get<std::string>(), num(b["material_area"]));
    if (b["recommended"].is_null()) {
      s += head + " no feasible design completed. ";
      continue;
    }
    const json& p = *by_n.at(b["recommended"].get<int>());
    const double v = p["objective"].get<double>();
    s += fmt::format("{} the best design found is the {} {} ({} m^2/m): score {}{} at the search dx, a {:.0f} % load "
                     "reduction against the bare tank{}. ",
                     head, p["family"].get<std::string>(), params_text(p["params"]), num(p["material"]["area"]), num(v),
                     p["uncertainty"].is_number() ? fmt::format(" +- {} ({})", num(p["uncertainty"]), p["uncertainty_source"].get<std::string>()) : "",
                     100.0 * (1.0 - v),
                     p["fine_objective"].is_number() ? fmt::format(" ({} at the fine dx {})", num(p["fine_objective"]), num(front["fine_dx"])) : "");
  }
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
  s += "Every score is one run (one sample) per design, started from rest: the start-up transient and the first impacts, "
       "not a periodic state; ";
  s += front.value("fine_dx", 0.0) > 0
           ? "the uncertainty is the resolution error (fine against search dx), and the run-to-run spread of impact peaks "
             "is not in it."
           : "no design was re-run at a finer dx, so no uncertainty is measured: differences of a few per cent may be "
             "resolution error or chance.";
  return s;
}

void tradeoff_page(Report& r) {
  const json front = read_json(r.dir / "front.json");
  const json summary = fs::exists(r.dir / "summary.json") ? read_json(r.dir / "summary.json") : json::object();
  r.page = html::Page(fmt::format("Trade-off {}: plate material against load", front["study"].get<std::string>()));
  r.page.para(front.value("description", ""), "dim");
  r.page.h2("The answer", "answer");
  r.page.para(tradeoff_answer(front), "answer");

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

  const auto ratios = ratio_columns(front);
  r.page.h2("The front", "front-table");
  std::vector<const json*> fp;
  for (const auto& p : front["front"]) fp.push_back(&p);
  design_table(r, ratios, "front", fp);
  r.page.h2("Every design", "designs-table");
  r.page.para("Ranked by the search score; designs whose scores differ by less than their combined uncertainty "
              "(sqrt(u_a^2 + u_b^2)) share a rank (\"3=\"). Shaded rows are on the front. Run time is solver seconds, "
              "search and fine runs together; guarded counts the particles the solid guard moved (docs/solver.md).");
  std::vector<const json*> all;
  for (const auto& p : front["designs"]) all.push_back(&p);
  for (const auto& p : front["paper"]) all.push_back(&p);
  design_table(r, ratios, "designs", all);

  r.page.h2("The recommended designs", "recommended");
  std::set<int> shown;
  const fs::path bare_run = fine_run(r.dir, front.value("bare_fine", json(nullptr)));
  for (const auto& b : front["budgets"]) {
    if (b["recommended"].is_null() || !shown.insert(b["recommended"].get<int>()).second) continue;
    const json* p = nullptr;
    for (const auto& d : front["designs"])
      if (d["journal_n"] == b["recommended"]) p = &d;
    const std::string label = b["label"].get<std::string>();
    r.page.h3(fmt::format("Budget {}: {} {}", label, (*p)["family"].get<std::string>(), params_text((*p)["params"])));
    // Pictures are named after the budget's scene file, whose name the trade-off already made safe.
    const fs::path scene = r.dir / b.value("scene", "");
    const std::string safe = scene.stem().string();
    r.picture("layout_" + safe + ".png", "The layout to scale as run at the fine dx (probes marked).", [&](const fs::path& out) {
      draw_layout_png(load_scene_or_case(scene.string(), "", {}), out, 1200);
    });
    const fs::path run = p->contains("fine") ? fine_run(r.dir, (*p)["fine"]) : fs::path();
    if (run.empty()) {
      r.page.para("No kept run at the fine dx (output.keep_runs: fine keeps them): no histories or snapshot.", "dim");
      continue;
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

// ---- optimization ------------------------------------------------------------

void optimization_page(Report& r) {
  const json s = read_json(r.dir / "summary.json");
  r.page = html::Page(fmt::format("Optimization {}", s.value("study", "")));
  r.page.para(s.value("description", ""), "dim");
  r.page.h2("The answer", "answer");
  if (s["best"].is_null()) {
    r.page.para("No feasible design completed.", "answer");
  } else {
    const json& b = s["best"];
    std::string a = fmt::format("The best design found is the {} {} ({} m^2/m): score {} at the search dx {}, a {:.0f} % "
                                "load reduction against the bare tank",
                                b.value("family", ""), params_text(b["params"]), num(b["material"]["area"]), num(b["objective"]),
                                num(s["search"]["dx"]), 100.0 * (1.0 - b["objective"].get<double>()));
    if (!s["fine"].is_null() && !s["fine"]["reruns"].empty())
      a += fmt::format(" ({} at the fine dx {})", num(s["fine"]["reruns"][0]["fine"].value("objective", json(nullptr))),
                       num(s["fine"]["dx"]));
    a += ". ";
    if (b.contains("ratios") && b["ratios"].is_object() && !b["ratios"].empty()) {
      std::string parts;
      for (const auto& [k, v] : b["ratios"].items()) parts += fmt::format("{}{} {}", parts.empty() ? "" : ", ", k, num(v));
      a += "Each load against the bare tank's: " + parts + ". ";
    }
    for (const auto& c : s["compare"])
      a += fmt::format("The paper's {} scores {}. ", c["case"].get<std::string>(), num(c["search"].value("objective", json(nullptr))));
    a += "One run per design, from rest (start-up transient).";
    r.page.para(a, "answer");
  }
  r.page.h2("Designs", "designs-table");
  std::vector<Row> rows;
  auto add = [&](const std::string& label, const json& rec) {
    Row row;
    row.cells = {{label, ""},
                 {std::to_string(rec.value("n", 0)), "num"},
                 {rec.value("family", ""), ""},
                 {params_text(rec.value("params", json::object())), ""},
                 ncell(rec["material"]["area"]),
                 ncell(rec.value("objective", json(nullptr))),
                 {rec.value("fidelity", ""), ""},
                 ncell(rec.value("seconds", 0.0)),
                 {rec.value("status", ""), ""},
                 {rec.contains("guarded") ? std::to_string(rec["guarded"].get<long>()) : "-", "num"}};
    rows.push_back(row);
  };
  int k = 0;
  for (const auto& rec : s["ranked"]) add(fmt::format("rank {}", ++k), rec);
  for (const auto& c : s["compare"]) {
    add(c["case"].get<std::string>(), c["search"]);
    if (c.contains("fine")) add(c["case"].get<std::string>(), c["fine"]);
  }
  if (!s["fine"].is_null())
    for (const auto& rr : s["fine"]["reruns"]) add(fmt::format("search rank {}", rr["search_rank"].get<int>()), rr["fine"]);
  r.page.table({"design", "journal_n", "family", "params", "material_area [m^2/m]", "objective", "fidelity", "seconds",
                "status", "guarded"},
               rows, "designs");
  if (fs::exists(r.dir / "best.yaml")) {
    r.page.h2("The best design", "best");
    r.picture("layout_best.png", "The best design's layout to scale.", [&](const fs::path& out) {
      draw_layout_png(load_scene_or_case((r.dir / "best.yaml").string(), "", {}), out, 1200);
    });
    if (!s["fine"].is_null() && !s["fine"]["reruns"].empty()) {
      const fs::path run = fine_run(r.dir, s["fine"]["reruns"][0]["fine"]), bare = fine_run(r.dir, s["fine"]["reference"]);
      if (!run.empty()) {
        r.picture("histories_best.png", "P1, P3, the right wall and the bottom against the bare tank's, at the fine dx.",
                  [&](const fs::path& out) { draw_histories(run, bare, "best", out); });
        if (const fs::path snap = phase_snapshot(run); !snap.empty())
          r.picture("snapshot_best.png", "Particles coloured by pressure at 3T/4 of the last whole period.",
                    [&](const fs::path& out) { draw_snapshot_png(snap, out, 1200, "", "best"); });
      }
    }
  }
  r.page.h2("The search", "history");
  if (fs::exists(r.dir / "journal.jsonl")) {
    const optimize::Journal journal(r.dir / "journal.jsonl", false);
    std::vector<std::vector<std::string>> rows2;
    double best = INFINITY;
    for (const auto& e : journal.entries())
      if (e.kind == "design" && e.objective) {
        best = std::min(best, *e.objective);
        rows2.push_back({std::to_string(e.n), gnum(*e.objective), gnum(best)});
      }
    r.picture("history.png", "Score of each completed design against its journal entry, and the best so far.",
              [&](const fs::path& out) {
                studies::run_gnuplot(datablock("h", rows2) + png_head(out, 1100, 500) +
                                         "set grid\nset xlabel 'journal entry'\nset ylabel 'score (bare tank = 1)'\n"
                                         "plot $h u 1:2 w p pt 7 lc 1 t 'design', $h u 1:3 w l lw 2 lc 2 t 'best so far'\nunset output\n",
                                     out);
              });
  }
  provenance(r, s.value("provenance", json(nullptr)), {fmt::format("study file: {}", s.value("file", ""))});
  for (const char* f : {"summary.csv"})
    if (fs::exists(r.dir / f)) fs::copy_file(r.dir / f, r.out / f, fs::copy_options::overwrite_existing);
}

// ---- a study, a run -------------------------------------------------------------

void csv_table(Report& r, const fs::path& csv, const std::string& id) {
  const auto t = sph::io::CsvTable::read(csv);
  std::vector<Row> rows;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    Row row;
    for (std::size_t c = 0; c < t.width(); ++c) {
      const std::string& x = t.cell(i, c);
      char* end = nullptr;
      const double v = std::strtod(x.c_str(), &end);
      const bool is_num = !x.empty() && end && *end == '\0';
      row.cells.push_back(is_num ? Cell{num(v), "num"} : Cell{x, ""});
    }
    rows.push_back(row);
  }
  r.page.table(t.header(), rows, id);
}

void study_page(Report& r) {
  r.page = html::Page(fmt::format("Study {}", r.dir.filename().string()));
  r.page.h2("Cases", "cases");
  csv_table(r, r.dir / "summary.csv", "cases");
  fs::copy_file(r.dir / "summary.csv", r.out / "summary.csv", fs::copy_options::overwrite_existing);
  r.page.para("Each case's run folder (histories, summary.json) is beside summary.csv; slosh report CASE_DIR --html "
              "draws one.", "dim");
  provenance(r, nullptr, {fmt::format("folder: {}", r.dir.string())});
}

void run_page(Report& r) {
  const json s = read_json(r.dir / "summary.json");
  r.page = html::Page(fmt::format("Run {}", s.value("scene", "")));
  r.page.h2("The run", "answer");
  r.page.para(fmt::format("Status {}; {} particles ({} fluid), {} steps to t = {} s in {} s ({} particle-steps/s at {} "
                          "threads); motion {}.",
                          s.value("status", ""), s.value("particles", 0), s.value("fluid_particles", 0), s.value("steps", 0),
                          num(s.value("t_end", 0.0)), num(s.value("wall_seconds", 0.0)),
                          num(s.value("particle_steps_per_second", 0.0)), s.value("threads", 0), s.value("motion", "")),
              "answer");
  std::vector<Row> rows;
  for (const char* group : {"probes", "loads"})
    if (s.contains(group))
      for (const auto& [name, pk] : s[group].items()) {
        if (!pk.is_object() || !pk.contains("filtered")) continue;
        const json& f = pk["filtered"];
        Row row;
        row.cells = {{name, ""}, {std::to_string(f["peaks"].size()), "num"}, ncell(f.value("mean_peak", json(nullptr))),
                     ncell(f.value("max_peak", json(nullptr))), ncell(f.value("largest", json(nullptr)))};
        rows.push_back(row);
      }
  r.page.h2("Impact peaks (filtered, docs/peaks.md)", "peaks");
  r.page.table({"history", "peaks", "mean_peak", "max_peak", "largest"}, rows, "peaks");
  r.picture("histories.png", "P1, P3, the right wall and the bottom (grey: none to compare with).",
            [&](const fs::path& out) { draw_histories(r.dir, fs::path(), s.value("scene", "run"), out); });
  if (const fs::path snap = phase_snapshot(r.dir); !snap.empty())
    r.picture("snapshot.png", "Particles coloured by pressure.", [&](const fs::path& out) { draw_snapshot_png(snap, out, 1200); });
  provenance(r, nullptr, {fmt::format("scene hash {}", s.value("scene_hash", ""))});
}

}  // namespace

fs::path write_tables_html(const fs::path& out) {
  Report r;
  r.dir = r.out = out;
  r.page = html::Page("The paper's Tables 3 and 4, reproduced");
  std::vector<fs::path> csvs, pngs;
  for (const auto& e : fs::directory_iterator(out)) {
    if (e.path().extension() == ".csv") csvs.push_back(e.path());
    if (e.path().extension() == ".png") pngs.push_back(e.path());
  }
  std::sort(csvs.begin(), csvs.end());
  std::sort(pngs.begin(), pngs.end());
  for (const auto& c : csvs) {
    r.page.h2(c.filename().string(), c.stem().string());
    csv_table(r, c, c.stem().string());
  }
  if (!pngs.empty()) r.page.h2("Figures", "figures");
  for (const auto& p : pngs) r.page.figure(p.filename().string(), p.stem().string());
  if (fs::exists(out / "report.md")) {
    std::ifstream in(out / "report.md");
    std::stringstream md;
    md << in.rdbuf();
    r.page.h2("The report's text (report.md)", "text");
    r.page.pre(md.str());
  }
  provenance(r, nullptr, {fmt::format("folder: {}", out.string())});
  r.page.write(out / "index.html");
  return out / "index.html";
}

HtmlReport write_html_report(const fs::path& dir, bool plots) {
  if (!fs::is_directory(dir)) throw std::runtime_error(fmt::format("report: {}: not a folder", dir.string()));
  Report r;
  r.dir = dir;
  r.out = dir / "report";
  r.plots = plots;
  // What the folder is, before anything is written into it.
  std::string kind;
  if (fs::exists(dir / "front.json")) kind = "trade-off";
  else if (fs::exists(dir / "journal.jsonl") && fs::exists(dir / "summary.json")) kind = "optimization";
  else if (fs::exists(dir / "summary.json") && fs::exists(dir / "probes.csv")) kind = "run";
  else if (fs::exists(dir / "summary.csv")) kind = "study";
  else
    throw std::runtime_error(fmt::format("report: {}: neither a run, a study, an optimization nor a trade-off folder "
                                         "(no front.json, journal.jsonl, summary.json or summary.csv)",
                                         dir.string()));
  fs::create_directories(r.out);
  if (kind == "trade-off") tradeoff_page(r);
  else if (kind == "optimization") optimization_page(r);
  else if (kind == "run") run_page(r);
  else study_page(r);
  r.page.write(r.out / "index.html");
  return {r.out / "index.html", kind, r.images, r.notes};
}

}  // namespace slosh
