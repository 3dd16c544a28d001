// Table 4's section: the designs ranked by their scores (table4_scores.cpp)
// with ties, their rank by each measure, the paper's findings checked
// (findings.cpp), and the ranking and history figures.
#include <algorithm>
#include <map>
#include <set>
#include <fmt/format.h>
#include "report_parts.hpp"
#include "studies/plot.hpp"

namespace studies::paper {

namespace {

// The paper's Table 4 (spec section 6): design type and H_b per case.
struct PaperDesign {
  const char* type;
  const char* hb;
};
const std::map<std::string, PaperDesign>& paper_designs() {
  static const std::map<std::string, PaperDesign> m = {
      {"case06", {"none (reference)", "-"}},
      {"case10", {"vertical", "D"}},
      {"case11", {"vertical", "0.8D"}},
      {"case12", {"vertical", "0.6D"}},
      {"case13", {"T", "D"}},
      {"case14", {"T", "0.8D"}},
      {"case15", {"T", "0.6D"}},
      {"case16", {"horizontal", "D"}},
      {"case17", {"horizontal", "0.8D"}},
      {"case18", {"horizontal", "0.6D"}},
      {"case19", {"double T", "0.8D"}},
      {"case20", {"vertical + horizontal", "0.8D"}},
      {"case21", {"double vertical + horizontal", "0.8D"}},
      {"case22", {"triple vertical", "0.8D"}},
  };
  return m;
}

std::string design_type(const std::string& name, const json* row) {
  const auto it = paper_designs().find(name);
  if (it != paper_designs().end()) return it->second.type;
  return row ? row->value("baffles", std::string("?")) : "?";
}
std::string design_hb(const std::string& name) {
  const auto it = paper_designs().find(name);
  return it != paper_designs().end() ? it->second.hb : "-";
}

const Measure& measure_of(const DesignScore& d, int m) { return m == 0 ? d.right : m == 1 ? d.p3 : d.bottom; }

}  // namespace

double value_of(const DesignScore& d, int m) { return m < 3 ? measure_of(d, m).ratio : d.score; }
double error_of(const DesignScore& d, int m) { return m < 3 ? measure_of(d, m).uncertainty() : d.score_uncertainty(); }

namespace {

bool any_score_error(const std::vector<DesignScore>& d) {
  bool have = false;
  for (const auto& x : d) have = have || x.score_error.has_value();
  return have;
}

// What is measured, and how the resolution error decides ties.
std::string table4_intro(const StudySummary& s, const StudySummary* coarse, const std::vector<DesignScore>& d,
                         const ReportOptions& opt) {
  const json* ref = s.row(opt.reference);
  const double filter_hz = ref ? num(*ref, "filter_hz").value_or(0.0) : 0.0;
  const std::string kind_long = opt.filtered ? fmt::format("low-pass filtered at {:g} Hz", filter_hz) : "raw";
  std::string md = "## Baffles (Table 4): ranking of the designs\n\n";
  md += fmt::format(
      "Study folder `{}`. All cases at 30% filling, θ0 = 8°, ω = 3.357 rad/s. Each design is measured by the mean "
      "impact peak ({}, docs/peaks.md) of the right-bulkhead force (`right`, N per m of tank), the pressure at P3 and "
      "the bottom force (`bottom`), each divided by the same measure of {} (no baffle); the combined score is the "
      "mean of the three ratios. Lower is better.\n\n",
      s.dir.string(), kind_long, opt.reference);
  int replicas = 0;
  for (const auto& x : d)
    if (x.score_ci95) replicas = std::max(replicas, x.replicas);
  const std::string replica_text =
      replicas > 0
          ? fmt::format("Designs run as ensembles (up to {} replicas each, docs/ensembles.md) are their replica means, "
                        "with a 95 % interval ci of the mean from the spread of the members' own ratios and scores "
                        "(Student t). Every ± below is the combined uncertainty u = sqrt(e² + ci²) of the resolution "
                        "error e and the replica interval ci, and ties are judged by it: two designs are **tied** when "
                        "their values differ by less than sqrt(u_a² + u_b²).\n\n",
                        replicas)
          : std::string("Each design is one run (no ensemble): the run-to-run spread of chaotic impacts is not in "
                        "the ± below (`slosh study --replicas N`, docs/ensembles.md).\n\n");
  if (!coarse)
    return md + replica_text +
           (replicas > 0 ? std::string("No coarser study given (`--table4-coarse`): no resolution error; ties come "
                                       "from the replica intervals alone.\n\n")
                         : std::string("No coarser study given (`--table4-coarse`): no resolution error, so only equal "
                                       "scores tie; the ranks below may order designs that the resolution cannot "
                                       "tell apart.\n\n"));
  std::set<std::string> spacings;
  for (const auto& x : d)
    if (x.dx_coarse > 0)
      spacings.insert(fmt::format("{:g} (dx {:g} → {:g})", x.dx_coarse / x.dx, x.dx_coarse, x.dx));
  md += fmt::format(
      "Resolution error of each ratio and score, from the coarser study `{}`: e = |S_fine - S_coarse| / (r^p - 1) "
      "with r = dx_coarse / dx_fine = {} and p = {:g}. Two designs are **tied** when their scores differ by less "
      "than sqrt(e_a² + e_b²); tied designs share a rank (\"3=\"), and a group of ties extends until nothing "
      "outside it is tied with anything inside it.\n\n",
      coarse->dir.string(), fmt::join(spacings, ", "), opt.order);
  return md + replica_text;
}

// The designs ranked by the combined score, and each one's rank label by
// every measure (the combined score last).
struct Ranking {
  std::vector<Ranked> overall;
  std::vector<std::vector<std::string>> labels;  // [measure][design]
};

Ranking rank_designs(const std::vector<DesignScore>& d) {
  Ranking r;
  std::vector<double> score, error;
  for (const auto& x : d) {
    score.push_back(x.score);
    error.push_back(x.score_uncertainty());
  }
  r.overall = rank_with_ties(score, error);
  r.labels.assign(4, std::vector<std::string>(d.size()));
  for (int m = 0; m < 4; ++m) {
    std::vector<double> v, e;
    for (const auto& x : d) {
      v.push_back(value_of(x, m));
      e.push_back(error_of(x, m));
    }
    for (const auto& k : rank_with_ties(v, e)) r.labels[static_cast<std::size_t>(m)][k.index] = k.label;
  }
  return r;
}

std::string ratio_cell(const Measure& m) {
  return m.error || m.ci95 ? fmt::format("{} ± {}", three_decimals(m.ratio), three_decimals(m.uncertainty()))
                           : three_decimals(m.ratio);
}

std::string shortest_or_empty(const std::optional<double>& v) { return v ? fmt::format("{}", *v) : std::string(); }

const std::vector<std::string> kTable4CsvHead = {
    "rank",          "rank_label",   "case",           "baffle",           "H_b",          "baffle_area",
    "status",        "dx",           "dx_coarse",      "right_mean_peak",  "right_ratio",  "right_ratio_error",
    "right_rank",    "P3_mean_peak", "P3_ratio",       "P3_ratio_error",   "P3_rank",      "bottom_mean_peak",
    "bottom_ratio",  "bottom_ratio_error", "bottom_rank", "score",         "score_error",  "guarded",
    "replicas",      "right_ratio_ci95", "P3_ratio_ci95", "bottom_ratio_ci95", "score_ci95", "score_uncertainty"};

std::vector<std::string> table4_csv_row(const Ranked& r, const DesignScore& x, const json* row, double area,
                                        const Ranking& ranking) {
  const auto& labels = ranking.labels;
  return {std::to_string(r.rank), r.label, x.name, design_type(x.name, row), design_hb(x.name), shortest(area),
          x.status, shortest(x.dx), x.dx_coarse > 0 ? shortest(x.dx_coarse) : "", shortest(x.right.value),
          shortest(x.right.ratio), shortest_or_empty(x.right.error), labels[0][r.index], shortest(x.p3.value),
          shortest(x.p3.ratio), shortest_or_empty(x.p3.error), labels[1][r.index], shortest(x.bottom.value),
          shortest(x.bottom.ratio), shortest_or_empty(x.bottom.error), labels[2][r.index], shortest(x.score),
          shortest_or_empty(x.score_error), shortest_or_empty(x.guarded), std::to_string(x.replicas),
          shortest_or_empty(x.right.ci95), shortest_or_empty(x.p3.ci95), shortest_or_empty(x.bottom.ci95),
          shortest_or_empty(x.score_ci95), shortest(x.score_uncertainty())};
}

// The ranking table, in rank order; writes table4.csv and the ranking bars'
// data (place, case number, score, error) into bars.
std::string ranking_table(Writer& w, const StudySummary& s, const std::vector<DesignScore>& d,
                          const Ranking& ranking, std::string& bars) {
  std::string md = fmt::format("### Table 4 ranking. Tanks with baffles, mean impact peaks ({}) as ratios to {}\n\n",
                               w.opt.filtered ? "filtered" : "raw", w.opt.reference);
  md += md_row({"rank", "case", "baffle", "H_b", "plate area / (m²/m)", "F_right / (N/m)", "ratio", "P3 / Pa", "ratio",
                "F_bottom / (N/m)", "ratio", "score", "guard moves"}) +
        md_rule(13);
  std::vector<std::vector<std::string>> csv = {kTable4CsvHead};
  bars = "place,case,score,error\n";
  int place = 0;
  bool any_unstable = false;
  for (const auto& r : ranking.overall) {
    const DesignScore& x = d[r.index];
    const json* row = s.row(x.name);
    const double area = row ? num(*row, "baffle_area").value_or(0.0) : 0.0;
    const bool unstable = x.status != "completed";
    any_unstable = any_unstable || unstable;
    md += md_row({r.label, x.name + (unstable ? " †" : ""), design_type(x.name, row), design_hb(x.name),
                  fmt::format("{:.5f}", area), no_decimals(x.right.value), ratio_cell(x.right),
                  no_decimals(x.p3.value), ratio_cell(x.p3), no_decimals(x.bottom.value), ratio_cell(x.bottom),
                  x.score_error || x.score_ci95
                      ? fmt::format("**{}** ± {}", three_decimals(x.score), three_decimals(x.score_uncertainty()))
                      : fmt::format("**{}**", three_decimals(x.score)),
                  x.guarded ? fmt::format("{:.0f}", *x.guarded) : std::string("-")});
    csv.push_back(table4_csv_row(r, x, row, area, ranking));
    bars += fmt::format("{},{},{},{}\n", place++, case_number(x.name), x.score, x.score_uncertainty());
  }
  if (any_unstable) md += "\n† the run went unstable before its end: its peaks are those of the part it ran.\n";
  md += "\nGuard moves: fluid particles the solid guard put back out of a plate over the run (docs/solver.md); 0 "
        "for a run that completed before the guard existed, which by construction would not have moved any.\n";
  w.text("table4.csv", csv_text(csv));
  return md;
}

std::string measure_ranks_table(const StudySummary& s, const std::vector<DesignScore>& d, const Ranking& ranking) {
  std::string md = "\n### Rank by each measure\n\n";
  md += md_row({"case", "baffle", "H_b", "right-wall force", "P3 pressure", "bottom force", "combined"}) + md_rule(7);
  const auto& labels = ranking.labels;
  for (const auto& r : ranking.overall) {
    const DesignScore& x = d[r.index];
    md += md_row({x.name, design_type(x.name, s.row(x.name)), design_hb(x.name), labels[0][r.index],
                  labels[1][r.index], labels[2][r.index], labels[3][r.index]});
  }
  return md;
}

// The combined scores as bars, in rank order, from the bars data.
std::string ranking_figure(Writer& w, const std::string& bars, std::size_t designs, bool have_errors,
                           const std::string& kind) {
  const ReportOptions& opt = w.opt;
  fs::create_directories(opt.out / "data");
  sph::io::write_text_atomic(opt.out / "data" / "table4_ranking.csv", bars);
  PlotSpec spec;
  spec.title = fmt::format("Baffle designs ranked: combined score (ratio to {}, {} peaks){}", opt.reference, kind,
                           have_errors ? ", bars: resolution error" : "");
  spec.xlabel = "case";
  spec.ylabel = "score (mean of the three ratios)";
  spec.width = 1100;
  spec.extra = {"set style fill solid 0.5 border -1", "set boxwidth 0.6", "set yrange [0:*]",
                "set xrange [-0.6:" + fmt::format("{}", static_cast<double>(designs) - 0.4) + "]", "set key off"};
  Series bar{(opt.out / "data" / "table4_ranking.csv").string(), 1, 3, "",
             have_errors ? "boxerrorbars lc rgb '#1f5fbf'" : "boxes lc rgb '#1f5fbf'"};
  bar.using_spec = have_errors ? "1:3:4:xtic(2)" : "1:3:xtic(2)";
  spec.series.push_back(bar);
  try {
    plot_png(spec, opt.out / "table4_ranking.png");
    w.res.files.push_back(opt.out / "table4_ranking.png");
    return "![ranking](table4_ranking.png)\n\n";
  } catch (const std::exception& e) {
    w.note(fmt::format("figure table4_ranking.png: {}", e.what()));
    return "";
  }
}

// Histories of each baffle type against the reference, and of the combined
// baffles (the paper's Figs. 15 and 16).
std::string design_history_figures(Writer& w, const StudySummary& s, const std::string& kind) {
  auto label = [&](const std::string& c) {
    const std::string hb = design_hb(c);
    return fmt::format("case {}: {}{}", case_number(c), design_type(c, s.row(c)), hb == "-" ? "" : " " + hb);
  };
  struct Fig {
    std::vector<std::string> cases;
    const char *file, *column, *title, *ylabel, *png;
  };
  const std::string& ref_case = w.opt.reference;
  const std::vector<Fig> figs = {
      {{ref_case, "case10", "case11", "case12"}, "loads.csv", "right", "Right-bulkhead force, vertical baffles",
       "F [N/m]", "table4_right_vertical.png"},
      {{ref_case, "case13", "case14", "case15"}, "loads.csv", "right", "Right-bulkhead force, T baffles", "F [N/m]",
       "table4_right_T.png"},
      {{ref_case, "case16", "case17", "case18"}, "loads.csv", "right", "Right-bulkhead force, horizontal baffles",
       "F [N/m]", "table4_right_horizontal.png"},
      {{"case19", "case20", "case21", "case22"}, "probes.csv", "P3", "P3 pressure, combined baffles (paper Fig. 15)",
       "p [Pa]", "table4_p3_combined.png"},
      {{ref_case, "case19", "case20", "case21", "case22"}, "loads.csv", "bottom",
       "Bottom force, combined baffles and no baffle (paper Fig. 16)", "F [N/m]", "table4_bottom_combined.png"},
  };
  std::string md;
  for (const auto& f : figs) {
    const auto fig = history_figure(w, s, "table4", f.cases, f.file, f.column, std::string(f.title) + " (" + kind + ")",
                                    f.ylabel, f.png, label);
    if (fig) md += fmt::format("![{}]({})\n\n", f.title, *fig);
  }
  return md;
}

}  // namespace

std::string table4_section(Writer& w, const StudySummary& s, const StudySummary* coarse, bool plots) {
  std::vector<std::string> notes;
  const std::vector<DesignScore> d = table4_scores(s, coarse, w.opt, notes);
  for (const auto& n : notes) w.note(n);
  const Ranking ranking = rank_designs(d);
  std::string bars;
  std::string md = table4_intro(s, coarse, d, w.opt);
  md += ranking_table(w, s, d, ranking, bars);
  md += measure_ranks_table(s, d, ranking);
  md += findings_table(paper_findings(d, ranking.overall), w.opt.reference);
  if (plots) {
    const std::string kind = w.opt.filtered ? "filtered" : "raw";
    md += "\n### Figures\n\n";
    md += ranking_figure(w, bars, d.size(), any_score_error(d), kind);
    md += design_history_figures(w, s, kind);
  }
  return md;
}

}  // namespace studies::paper
