// The page of a study run over its service envelope (envelope.json, written
// by slosh study; studies/envelope.hpp): the designs ranked by the combined
// score, each design's load ratios over filling x excitation as a heat map,
// the best design of each condition, and where a design loads the tank more
// than the bare tank.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <fmt/format.h>
#include "commands.hpp"
#include "report_pages.hpp"
#include "studies/study_file.hpp"

namespace slosh::pages {

namespace {

// The heat map's colour of a ratio (design over bare tank): greens below 1
// (darker the lower), white at 1, reds above; a missing cell grey.
std::string shade(const json& v) {
  if (!v.is_number()) return "#ddd";
  const double r = v.get<double>();
  if (r <= 1.0) {
    const double t = std::clamp((1.0 - r) / 0.8, 0.0, 1.0);  // 0.2 and below: the darkest
    return fmt::format("#{:02x}{:02x}{:02x}", static_cast<int>(255 - 155 * t), static_cast<int>(255 - 55 * t),
                       static_cast<int>(255 - 155 * t));
  }
  const double t = std::clamp((r - 1.0) / 0.5, 0.0, 1.0);  // 1.5 and above: the darkest
  return fmt::format("#{:02x}{:02x}{:02x}", 255, static_cast<int>(255 - 150 * t), static_cast<int>(255 - 150 * t));
}

// The axes of the heat maps: fillings (rows) and excitations (columns, by
// ratio to omega_1 where the motion is regular, else by the condition's name).
struct Grid {
  std::vector<double> fillings;
  std::vector<std::string> columns;
  std::map<std::pair<double, std::string>, std::size_t> at;  // -> condition index
};

std::string column_of(const json& c) {
  if (c["omega_ratio"].is_number()) return fmt::format("{:.3g} ω₁", c["omega_ratio"].get<double>());
  return c["name"].get<std::string>();
}

Grid grid_of(const json& conditions) {
  Grid g;
  std::set<double> fill;
  // Two conditions of one filling at the same ratio (another amplitude, say)
  // would share a cell: then every column is a condition's name.
  std::set<std::pair<double, std::string>> seen;
  bool by_name = false;
  for (const auto& c : conditions)
    if (!seen.insert({std::round(c["filling"].get<double>() * 1e6) / 1e6, column_of(c)}).second) by_name = true;
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    const double f = std::round(conditions[i]["filling"].get<double>() * 1e6) / 1e6;
    fill.insert(f);
    const std::string col = by_name ? conditions[i]["name"].get<std::string>() : column_of(conditions[i]);
    if (std::find(g.columns.begin(), g.columns.end(), col) == g.columns.end()) g.columns.push_back(col);
    g.at[{f, col}] = i;
  }
  g.fillings.assign(fill.begin(), fill.end());
  return g;
}

std::string heat_map(const json& design, const json& conditions, const Grid& g, const std::string& id) {
  std::string t = fmt::format("<div class=\"scroll\"><table id=\"{}\"><tr><th>filling (depth)</th>", html::escape(id));
  for (const auto& c : g.columns) t += "<th>" + html::escape(c) + "</th>";
  t += "</tr>\n";
  for (double f : g.fillings) {
    std::string depth;
    for (const auto& [k, i] : g.at)
      if (k.first == f) depth = num(conditions[i]["depth"]);
    t += fmt::format("<tr><th>{:.0f} % ({} m)</th>", f * 100, html::escape(depth));
    for (const auto& c : g.columns) {
      const auto it = g.at.find({f, c});
      if (it == g.at.end()) {
        t += "<td></td>";
        continue;
      }
      const json& cell = design["cells"][it->second];
      const json& s = cell["score"];
      std::string title = conditions[it->second]["name"].get<std::string>();
      for (const auto& [q, r] : cell["ratios"].items()) title += fmt::format(" {} {}", q, num(r));
      if (cell.contains("missing")) title += " — " + cell["missing"].get<std::string>();
      t += fmt::format("<td class=\"num\" style=\"background:{}\" title=\"{}\" data-condition=\"{}\">{}</td>", shade(s),
                       html::escape(title), html::escape(conditions[it->second]["name"].get<std::string>()),
                       s.is_number() ? num(s) : std::string("–"));
    }
    t += "</tr>\n";
  }
  return t + "</table></div>\n";
}

}  // namespace

bool is_envelope_folder(const fs::path& dir) { return fs::exists(dir / "envelope.json"); }

void envelope_page(Report& r) {
  const json e = read_json(r.dir / "envelope.json");
  r.page = html::Page(fmt::format("Service envelope: {}", r.dir.filename().string()));
  const json& conds = e["conditions"];
  const Grid g = grid_of(conds);
  std::vector<std::string> terms;
  for (const auto& [q, w] : e["terms"].items()) terms.push_back(fmt::format("{} (weight {})", q, num(w)));
  r.page.para(fmt::format(
      "Each design is run under every condition (a filling and a motion) and each of its mean impact peaks ({}, {}) "
      "is divided by the bare tank's ({}) under the same condition; a condition's score is the weighted mean of "
      "those ratios, so the bare tank scores 1 everywhere and lower is better. The combined score is the "
      "conditions' {} mean by their weights (the ranking uses {}). {} conditions, {} fillings.",
      fmt::join(terms, ", "), e.value("peaks", "filtered"), e.value("bare", ""), "weighted", e.value("combine", "weighted"),
      conds.size(), g.fillings.size()));

  // The ranking.
  json designs = e["designs"];
  std::vector<std::size_t> order(designs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto key = [&](std::size_t i) { return designs[i]["score"].is_number() ? designs[i]["score"].get<double>() : INFINITY; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  r.page.h2("Designs over the envelope", "designs");
  std::vector<html::Row> rows;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const json& d = designs[order[k]];
    html::Row row;
    row.key = d["name"].get<std::string>();
    row.cells = {{fmt::format("{}", k + 1), "num"},
                 {d["name"].get<std::string>(), ""},
                 ncell(d["weighted"]),
                 ncell(d["worst"]),
                 {d["worst_condition"].is_string() ? d["worst_condition"].get<std::string>() : "–", ""},
                 ncell(d.value("design_value", json(nullptr))),
                 {d.value("design_value_at", json(nullptr)).is_string() ? d["design_value_at"].get<std::string>() : "–", ""},
                 {d["above_bare"].get<bool>() ? "yes" : "no", ""}};
    row.highlight = k == 0 && d["score"].is_number();
    rows.push_back(row);
  }
  r.page.table(std::vector<html::Column>{{"rank", ""},
                                         {"design", "design"},
                                         {"weighted mean score", "weighted"},
                                         {"worst condition's score", "worst"},
                                         {"where it helps least", "worst_condition"},
                                         {"design value: the largest single load ratio", "design_value"},
                                         {"of", "design_value_at"},
                                         {"above the bare tank anywhere", "above_bare"}},
               rows, "ranking");
  r.page.glossary({{"design value",
                    "the largest ratio of any one load, design over bare tank, over every condition; for an irregular "
                    "condition the loads are the extreme-value design loads (GPD most probable maxima, docs/extremes.md)"},
                   {"above the bare tank anywhere",
                    "some condition's score, or one of its load ratios, is above 1: the design loads that wall or "
                    "probe more than no baffle at all"},
                   {"–", "not scored: a run is missing or went unstable (hover a heat-map cell for why)"}});

  // The best design of each condition, on the same grid.
  r.page.h2("The best design at each filling and excitation", "best");
  std::string t = "<div class=\"scroll\"><table id=\"best\"><tr><th>filling</th>";
  for (const auto& c : g.columns) t += "<th>" + html::escape(c) + "</th>";
  t += "</tr>\n";
  for (double f : g.fillings) {
    t += fmt::format("<tr><th>{:.0f} %</th>", f * 100);
    for (const auto& c : g.columns) {
      const auto it = g.at.find({f, c});
      std::string best = it == g.at.end() || !conds[it->second]["best"].is_string() ? "–" : conds[it->second]["best"].get<std::string>();
      std::string score;
      if (it != g.at.end())
        for (const auto& d : designs)
          if (d["name"] == best) score = num(d["cells"][it->second]["score"]);
      t += fmt::format("<td>{} {}</td>", html::escape(best), html::escape(score));
    }
    t += "</tr>\n";
  }
  r.page.raw(t + "</table></div>\n");

  // One heat map per design.
  // The study file the folder was run from, where it can still be read: the
  // designs' layouts with their fillings.
  std::optional<studies::Study> study;
  if (fs::exists(r.dir / "summary.json")) {
    const json sj = read_json(r.dir / "summary.json");
    if (sj.contains("file") && sj["file"].is_string() && fs::exists(sj["file"].get<std::string>())) try {
        study = studies::load_study(sj["file"].get<std::string>());
      } catch (const std::exception& e) {
        r.notes.push_back(fmt::format("no layouts: {}", e.what()));
      }
  }
  r.page.h2("Load ratio over filling x excitation, per design", "heat");
  r.page.para("Green: the design lowers the loads against the bare tank under that condition; white: no change; red: "
              "it raises them. Each cell is one condition's score; hover it for the ratio of each load.",
              "dim");
  for (std::size_t k : order) {
    const json& d = designs[k];
    r.page.h3(fmt::format("{}: weighted {}, worst {} ({})", d["name"].get<std::string>(), num(d["weighted"]),
                          num(d["worst"]), d["worst_condition"].is_string() ? d["worst_condition"].get<std::string>() : "–"));
    r.page.raw(heat_map(d, conds, g, "heat-" + d["name"].get<std::string>()));
    // The design as steel in the tank, every filling a line on it.
    if (study) {
      const std::string name = d["name"].get<std::string>();
      r.picture("layout_" + name + ".png", name + " with the fillings it is judged at", [&](const fs::path& out) {
        draw_layout_png(studies::load_study_case(*study, studies::cases_of(*study, name)[0]), out, 1000, false,
                        condition_fillings(*study, name));
      });
    }
  }
  r.page.h2("Every cell (envelope.csv)", "cells");
  csv_table(r, r.dir / "envelope.csv", "cells");
  fs::copy_file(r.dir / "envelope.csv", r.out / "envelope.csv", fs::copy_options::overwrite_existing);
  r.page.h2("Runs", "cases");
  csv_table(r, r.dir / "summary.csv", "cases");
  provenance(r, nullptr, {fmt::format("folder: {}", r.dir.string())});
}

}  // namespace slosh::pages
