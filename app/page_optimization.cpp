// The optimization page (slosh optimize's folder, docs/optimize.md): the best
// design found, every scored design, the best one's pictures and the search.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include "commands.hpp"
#include "optimize/journal.hpp"
#include "report_pages.hpp"
#include "studies/gnuplot.hpp"

namespace slosh::pages {

using html::Row;

namespace {

void answer_section(Report& r, const json& s) {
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
}

// Every scored design: the ranked ones, the paper's compared, the fine re-runs.
void designs_section(Report& r, const json& s) {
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
}

void best_design_section(Report& r, const json& s) {
  if (!fs::exists(r.dir / "best.yaml")) return;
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

void search_section(Report& r) {
  r.page.h2("The search", "history");
  if (!fs::exists(r.dir / "journal.jsonl")) return;
  const optimize::Journal journal(r.dir / "journal.jsonl", false);
  std::vector<std::vector<std::string>> rows;
  double best = INFINITY;
  bool modelled = false;  // the surrogate search's records carry what its model said
  for (const auto& e : journal.entries())
    if (e.kind == "design" && e.objective) {
      best = std::min(best, *e.objective);
      std::string mean = "NaN", sd = "NaN";
      if (e.model && e.model->count("predicted_min") && e.model->count("predicted_sd")) {
        mean = gnum(e.model->at("predicted_min"));
        sd = gnum(e.model->at("predicted_sd"));
        modelled = true;
      }
      rows.push_back({std::to_string(e.n), gnum(*e.objective), gnum(best), mean, sd});
    }
  const std::string caption =
      modelled ? "Score of each completed design against its journal entry, the best so far, and the surrogate "
                 "model's predicted minimum with +-2 sd when it proposed the design."
               : "Score of each completed design against its journal entry, and the best so far.";
  const std::string model_series =
      modelled ? ", $h u 1:4:(2*$5) w yerrorbars pt 6 lc 3 t 'model minimum +-2 sd'" : "";
  r.picture("history.png", caption, [&](const fs::path& out) {
    studies::run_gnuplot(datablock("h", rows) + png_head(out, 1100, 500) +
                             "set grid\nset xlabel 'journal entry'\nset ylabel 'score (bare tank = 1)'\n"
                             "plot $h u 1:2 w p pt 7 lc 1 t 'design', $h u 1:3 w l lw 2 lc 2 t 'best so far'" +
                             model_series + "\nunset output\n",
                         out);
  });
}

}  // namespace

void optimization_page(Report& r) {
  const json s = read_json(r.dir / "summary.json");
  r.page = html::Page(fmt::format("Optimization {}", s.value("study", "")));
  r.page.para(s.value("description", ""), "dim");
  answer_section(r, s);
  designs_section(r, s);
  best_design_section(r, s);
  search_section(r);
  provenance(r, s.value("provenance", json(nullptr)), {fmt::format("study file: {}", s.value("file", ""))});
  for (const char* f : {"summary.csv"})
    if (fs::exists(r.dir / f)) fs::copy_file(r.dir / f, r.out / f, fs::copy_options::overwrite_existing);
}

}  // namespace slosh::pages
