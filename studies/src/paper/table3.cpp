// Table 3: the mean P3 impact peaks of cases 2-7 against the paper's and
// against linear theory, with their resolution error, and the paper's
// increase from 4 to 8 degrees.
#include <cmath>
#include <map>
#include <utility>
#include <fmt/format.h>
#include "report_parts.hpp"
#include "studies/linear_roll.hpp"

namespace studies::paper {

namespace {

// The "increase" column of the paper's Table 3, as printed (4 -> 8 deg at each omega).
struct PaperIncrease {
  double omega;
  const char *low, *high;
  double percent;
};
constexpr PaperIncrease kIncrease[] = {{3.357, "case03", "case06", 119}, {2, "case02", "case05", 43},
                                       {5, "case04", "case07", 61}};

std::string table3_intro(const StudySummary& s, const StudySummary* coarse) {
  std::string md = "## Cases without baffles (Table 2) and the paper's Table 3\n\n";
  md += fmt::format("Study folder `{}`{}. Mean P3 impact peak: the mean of the impact peaks of the run at P3 "
                    "(the paper's \"mean pressure peak\", docs/peaks.md), of the history low-pass filtered as in "
                    "`docs/peaks.md` (\"filtered\") and of the raw history. Difference: (ours - paper) / paper.\n\n",
                    s.dir.string(), coarse ? fmt::format(", resolution error from `{}`", coarse->dir.string()) : "");
  return md;
}

// Linear potential flow (studies/linear_roll.hpp) for the paper's tank at 30%
// filling over the run's length: the mean of its per-period P3 maxima, and
// ours (filtered) against it. At resonance the undamped theory grows without
// bound and is no yardstick.
std::pair<std::string, std::string> linear_theory_cells(double theta, double omega, double t_end,
                                                        double ours_filtered) {
  LinearRollInput in;  // the paper's tank and 30% filling
  in.theta0_deg = theta;
  in.omega = omega;
  in.t_end = t_end;
  if (!(std::abs(omega / natural_frequency(in) - 1.0) > 0.15)) return {"(resonance)", "-"};
  const auto lr = linear_roll(in, {{"P3", 1.2, 0.15, {}, {}, 0.0, {}, 0.0}});
  const auto& maxima = lr.probes[0].period_max;
  if (maxima.empty()) return {"-", "-"};
  double mean = 0;
  for (double v : maxima) mean += v;
  mean /= static_cast<double>(maxima.size());
  return {no_decimals(mean), signed_percent(100 * (ours_filtered - mean) / mean)};
}

// The resolution error of a case's filtered mean P3 peak from the coarse
// study, or nothing (with a note) when the coarse study has no finished run
// of it.
std::optional<double> table3_resolution_error(Writer& w, const json& fine_row, const StudySummary& coarse,
                                              const std::string& name, double filtered) {
  const json* rc = coarse.row(name);
  const auto cf = rc && finished(*rc) ? num(*rc, "P3_filtered_mean_peak") : std::nullopt;
  if (!cf) {
    w.note(fmt::format("Table 3: {} has no finished coarse run in {}", name, coarse.dir.string()));
    return std::nullopt;
  }
  return resolution_error(filtered, *cf, spacing_ratio(fine_row, *rc, name, "--table2-coarse"), w.opt.order);
}

// What the Table 3 rows gather beside their markdown.
struct Table3Data {
  std::vector<std::vector<std::string>> csv;
  std::map<std::string, std::pair<double, double>> ours;  // case -> (filtered, raw) mean P3 peak
};

// The markdown row of one of the paper's cases, its CSV row and its means
// into data. A case with no finished run gets a row of "-", one without P3
// statistics no row; both a note.
std::string table3_row(Writer& w, const StudySummary& s, const StudySummary* coarse, const PaperT3& p,
                       std::size_t columns, Table3Data& data) {
  const json* r = s.row(p.name);
  if (!r || !finished(*r)) {
    w.note(fmt::format("Table 3: {} has no finished run in {}", p.name, s.dir.string()));
    std::vector<std::string> empty = {shortest(p.theta), shortest(p.omega), p.name, no_decimals(p.p3)};
    empty.resize(columns, "-");
    return md_row(empty);
  }
  const double th = num(*r, "amplitude_deg").value_or(NAN), om = num(*r, "omega").value_or(NAN);
  if (std::abs(th - p.theta) > 1e-9 || std::abs(om - p.omega) > 1e-9)
    w.note(fmt::format("Table 3: {} in {} has θ0 = {} deg, ω = {} rad/s, not the paper's {} deg, {} rad/s", p.name,
                       s.dir.string(), th, om, p.theta, p.omega));
  const auto pf = num(*r, "P3_filtered_mean_peak"), pr = num(*r, "P3_mean_peak");
  if (!pf || !pr) {
    w.note(fmt::format("Table 3: {} in {} has no P3 peak statistics", p.name, s.dir.string()));
    return "";
  }
  data.ours[p.name] = {*pf, *pr};
  const double filtered_diff = 100 * (*pf - p.p3) / p.p3, raw_diff = 100 * (*pr - p.p3) / p.p3;
  std::vector<std::string> cells = {shortest(th),     shortest(om),   p.name,
                                    no_decimals(p.p3), no_decimals(*pf), signed_percent(filtered_diff),
                                    no_decimals(*pr), signed_percent(raw_diff)};
  const auto [theory, vs_theory] = linear_theory_cells(th, om, num(*r, "t_end").value_or(10.0), *pf);
  cells.push_back(theory);
  cells.push_back(vs_theory);
  std::string err;
  if (coarse) {
    const auto e = table3_resolution_error(w, *r, *coarse, p.name, *pf);
    if (e) err = no_decimals(*e);
    cells.push_back(e ? err : "-");
  }
  const double impacts = num(*r, "P3_filtered_peaks").value_or(0);
  const double doubles = num(*r, "P3_filtered_double_peaks").value_or(0);
  cells.push_back(fmt::format("{:.0f} ({:.0f})", impacts, doubles));
  data.csv.push_back({p.name, shortest(th), shortest(om), shortest(p.p3), shortest(*pf), shortest(filtered_diff),
                      shortest(*pr), shortest(raw_diff), theory, vs_theory, err, shortest(impacts),
                      shortest(doubles)});
  return md_row(cells);
}

// Table 3 itself, one row per case of the paper's; writes table3.csv.
std::string table3_table(Writer& w, const StudySummary& s, const StudySummary* coarse, Table3Data& data) {
  double filter_hz = 0.0;
  for (const auto& r : s.rows)
    if (finished(r)) filter_hz = num(r, "filter_hz").value_or(0.0);
  std::string md = fmt::format(
      "### Table 3. Comparison of mean pressure peaks at 30% filling rate (P3, filtered at {:g} Hz)\n\n", filter_hz);
  std::vector<std::string> head = {"θ0 / °", "ω / (rad·s⁻¹)", "case", "paper / Pa", "ours, filtered / Pa",
                                   "difference", "ours, raw / Pa", "difference", "linear theory / Pa",
                                   "ours (filtered) vs theory"};
  if (coarse) head.push_back("± resolution error (filtered) / Pa");
  head.push_back("impacts (double, filtered)");
  md += md_row(head) + md_rule(head.size());
  data.csv = {{"case", "theta0_deg", "omega", "paper_P3_mean_peak", "P3_filtered_mean_peak",
               "filtered_difference_percent", "P3_mean_peak", "raw_difference_percent", "linear_theory",
               "filtered_vs_theory_percent", "filtered_resolution_error", "impacts", "double_impacts_filtered"}};
  for (const PaperT3& p : kTable3) md += table3_row(w, s, coarse, p, head.size(), data);
  w.text("table3.csv", csv_text(data.csv));
  return md;
}

// The paper's "increase" column: 4 -> 8 deg at each omega.
std::string increase_table(const std::map<std::string, std::pair<double, double>>& ours) {
  std::string md = "\n### Increase of the mean pressure peak from θ0 = 4° to 8° (the paper's \"增幅\" column)\n\n";
  md += md_row({"ω / (rad·s⁻¹)", "cases", "paper", "ours, filtered", "ours, raw"}) + md_rule(5);
  for (const PaperIncrease& inc : kIncrease) {
    std::string filtered = "-", raw = "-";
    if (ours.count(inc.low) && ours.count(inc.high)) {
      filtered = signed_percent(100 * (ours.at(inc.high).first / ours.at(inc.low).first - 1));
      raw = signed_percent(100 * (ours.at(inc.high).second / ours.at(inc.low).second - 1));
    }
    md += md_row({shortest(inc.omega), fmt::format("{} → {}", case_number(inc.low), case_number(inc.high)),
                  fmt::format("{:.0f}%", inc.percent), filtered, raw});
  }
  if (ours.count("case06") && ours.count("case05"))
    md += fmt::format("\nAt 8° the resonant mean peak over the ω = 2 rad/s one: paper 4.2 (3796 / 906), ours {:.2f} "
                      "filtered, {:.2f} raw.\n",
                      ours.at("case06").first / ours.at("case05").first,
                      ours.at("case06").second / ours.at("case05").second);
  return md;
}

}  // namespace

std::string table3_section(Writer& w, const StudySummary& s, const StudySummary* coarse, bool plots) {
  Table3Data data;
  std::string md = table3_intro(s, coarse);
  md += table3_table(w, s, coarse, data);
  md += increase_table(data.ours);
  md += impact_structure_table(s, w.opt.filtered);
  if (plots) md += table2_figures(w, s, w.opt.filtered ? "filtered" : "raw");
  return md;
}

}  // namespace studies::paper
