#include "studies/report.hpp"

#include "studies/ensemble.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <map>
#include <cmath>
#include <fstream>
#include <functional>
#include <numeric>
#include <set>
#include <stdexcept>
#include <fmt/format.h>
#include "sph/io.hpp"
#include "studies/linear_roll.hpp"
#include "studies/peaks.hpp"
#include "studies/plot.hpp"
#include "studies/study_runner.hpp"

namespace studies {

namespace fs = std::filesystem;
using nlohmann::json;

const json* StudySummary::row(const std::string& case_name) const {
  for (const auto& r : rows)
    if (r.value("case", std::string()) == case_name) return &r;
  return nullptr;
}

StudySummary load_study_summary(const fs::path& dir, const std::string& what) {
  const fs::path p = dir / "summary.json";
  std::ifstream f(p);
  if (!f)
    throw std::runtime_error(
        fmt::format("report: {} {}: no summary.json (run slosh study STUDY.yaml --out {} first)", what, dir.string(),
                    dir.string()));
  json j;
  try {
    j = json::parse(f);
  } catch (const json::exception&) {
    throw std::runtime_error(fmt::format("report: {} {}: summary.json does not parse", what, p.string()));
  }
  if (!j.is_object() || !j.contains("cases") || !j["cases"].is_array())
    throw std::runtime_error(fmt::format("report: {} {}: summary.json has no 'cases' list (not a study summary)", what,
                                         p.string()));
  StudySummary s;
  s.dir = dir;
  s.study = j.value("study", std::string());
  for (const auto& r : j["cases"]) s.rows.push_back(r);
  // An ensemble's members give way to its row of replica means.
  const fs::path ep = dir / "ensemble.json";
  if (fs::exists(ep)) {
    std::ifstream ef(ep);
    json e;
    try {
      e = json::parse(ef);
    } catch (const json::exception&) {
      throw std::runtime_error(fmt::format("report: {} {}: ensemble.json does not parse", what, ep.string()));
    }
    std::vector<json> rows;
    std::set<std::string> placed;
    std::map<std::string, json> ens;
    for (const auto& r : e.value("ensembles", json::array())) ens[r.value("case", std::string())] = r;
    for (const auto& r : s.rows) {
      const std::string of = r.contains("ensemble") && r["ensemble"].is_string() ? r["ensemble"].get<std::string>() : "";
      if (of.empty() || !ens.count(of)) {
        rows.push_back(r);
        continue;
      }
      s.members[of].push_back(r);
      if (placed.insert(of).second) {
        json er = ens[of];
        er.erase("peaks_by_index");
        rows.push_back(er);
      }
    }
    s.rows = std::move(rows);
  }
  return s;
}

double Measure::uncertainty() const { return combined_uncertainty(error.value_or(0.0), ci95.value_or(0.0)); }
double DesignScore::score_uncertainty() const {
  return combined_uncertainty(score_error.value_or(0.0), score_ci95.value_or(0.0));
}

double resolution_error(double fine, double coarse, double r, double p) {
  if (!(r > 1.0)) throw std::invalid_argument(fmt::format("resolution_error: r = {} must be > 1", r));
  if (!(p > 0.0)) throw std::invalid_argument(fmt::format("resolution_error: order p = {} must be > 0", p));
  return std::abs(fine - coarse) / (std::pow(r, p) - 1.0);
}

bool tied(double a, double ea, double b, double eb) { return std::abs(a - b) < std::hypot(ea, eb) || a == b; }

std::vector<Ranked> rank_with_ties(const std::vector<double>& score, const std::vector<double>& error) {
  if (score.size() != error.size()) throw std::invalid_argument("rank_with_ties: scores and errors differ in length");
  std::vector<std::size_t> idx(score.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return score[a] < score[b]; });
  std::vector<Ranked> out;
  std::size_t start = 0;
  while (start < idx.size()) {
    // Grow the group until nothing beyond its end is tied with anything in it.
    std::size_t end = start;
    for (std::size_t k = start; k <= end; ++k)
      for (std::size_t j = end + 1; j < idx.size(); ++j)
        if (tied(score[idx[k]], error[idx[k]], score[idx[j]], error[idx[j]])) end = j;
    const int rank = static_cast<int>(start) + 1;
    const bool group = end > start;
    for (std::size_t k = start; k <= end; ++k)
      out.push_back({idx[k], rank, group ? fmt::format("{}=", rank) : fmt::format("{}", rank)});
    start = end + 1;
  }
  return out;
}

namespace {

std::optional<double> num(const json& row, const std::string& key) {
  if (!row.contains(key) || !row[key].is_number()) return std::nullopt;
  return row[key].get<double>();
}

bool finished(const json& row) {
  const std::string s = row.value("status", std::string());
  return s == "completed" || s == "unstable";
}

std::string peak_key(const std::string& series, bool filtered) {
  return series + (filtered ? "_filtered" : "") + "_mean_peak";
}

std::string no_decimals(double v) { return fmt::format("{:.0f}", v); }
std::string three_decimals(double v) { return fmt::format("{:.3f}", v); }
std::string signed_percent(double v) { return fmt::format("{:+.1f}%", v); }
// The shortest text that reads back to the same double.
std::string shortest(double v) { return fmt::format("{}", v); }

std::string case_number(const std::string& name) {
  std::string digits;
  for (char c : name)
    if (std::isdigit(static_cast<unsigned char>(c))) digits += c;
  if (digits.empty()) return name;
  return std::to_string(std::stoi(digits));
}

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

// The paper's Table 3 (spec section 5): mean P3 impact peak, 30% filling.
struct PaperT3 {
  const char* name;
  double theta, omega, p3;
};
constexpr PaperT3 kTable3[] = {{"case03", 4, 3.357, 1726}, {"case02", 4, 2, 630},  {"case04", 4, 5, 878},
                               {"case06", 8, 3.357, 3796}, {"case05", 8, 2, 906},  {"case07", 8, 5, 1410}};
// Its "increase" column, as printed (4 -> 8 deg at each omega).
struct PaperIncrease {
  double omega;
  const char *low, *high;
  double percent;
};
constexpr PaperIncrease kIncrease[] = {{3.357, "case03", "case06", 119}, {2, "case02", "case05", 43},
                                       {5, "case04", "case07", 61}};

std::string md_row(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const auto& c : cells) s += " " + c + " |";
  return s + "\n";
}
std::string md_rule(std::size_t n) {
  std::string s = "|";
  for (std::size_t k = 0; k < n; ++k) s += "---|";
  return s + "\n";
}

std::string csv_text(const std::vector<std::vector<std::string>>& rows) {
  std::string out;
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (k) out += ',';
      const std::string& c = r[k];
      if (c.find_first_of(",\"\n") == std::string::npos) {
        out += c;
      } else {
        out += '"';
        for (char ch : c) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        out += '"';
      }
    }
    out += '\n';
  }
  return out;
}

// Per-case spacing ratio of a coarse study to a fine one, checked.
double spacing_ratio(const json& fine, const json& coarse, const std::string& name, const std::string& what) {
  const auto df = num(fine, "dx"), dc = num(coarse, "dx");
  if (!df || !dc) throw std::runtime_error(fmt::format("report: {} case {}: no dx in summary.json", what, name));
  if (!(*dc > *df))
    throw std::runtime_error(fmt::format("report: {} case {}: dx = {} is not coarser than the fine study's dx = {}", what,
                                         name, *dc, *df));
  return *dc / *df;
}

struct Writer {
  const ReportOptions& opt;
  ReportResult& res;
  void text(const fs::path& name, const std::string& content) {
    sph::io::write_text_atomic(opt.out / name, content);
    res.files.push_back(opt.out / name);
  }
  void note(const std::string& s) { res.notes.push_back(s); }
};

// A history column of a case folder with its low-pass filtered copy, written
// as data/<tag>_<case>_<column>.csv (t, raw, filtered) for gnuplot.
std::optional<fs::path> history_csv(Writer& w, const StudySummary& s, const std::string& tag, const std::string& name,
                                    const std::string& file, const std::string& column) {
  const json* row = s.row(name);
  if (!row || !finished(*row)) return std::nullopt;
  // An ensemble is drawn by its first completed member: one history, named
  // in the figure's data file; its spread is in the tables.
  fs::path dir = s.dir / name;
  if (const auto m = s.members.find(name); m != s.members.end())
    for (const json& r : m->second)
      if (r.value("status", std::string()) == "completed") {
        dir = s.dir / r.value("case", name);
        break;
      }
  History h;
  try {
    h = read_history(dir / file);
  } catch (const std::exception& e) {
    w.note(fmt::format("figure data: {}", e.what()));
    return std::nullopt;
  }
  const auto* v = h.column(column);
  if (!v || h.t.size() < 3) {
    w.note(fmt::format("figure data: {} has no column {}", (dir / file).string(), column));
    return std::nullopt;
  }
  const double dt = (h.t.back() - h.t.front()) / static_cast<double>(h.t.size() - 1);
  const std::vector<double> f = lowpass(*v, dt, num(*row, "filter_hz").value_or(0.0));
  std::string out = "t,raw,filtered\n";
  for (std::size_t i = 0; i < h.t.size(); ++i) out += fmt::format("{},{},{}\n", h.t[i], (*v)[i], f[i]);
  fs::create_directories(w.opt.out / "data");
  const fs::path rel = fs::path("data") / fmt::format("{}_{}_{}.csv", tag, name, column);
  sph::io::write_text_atomic(w.opt.out / rel, out);
  return w.opt.out / rel;
}

// A figure of one history column for several cases; returns its file name
// relative to the report, or nothing when it could not be drawn.
std::optional<std::string> history_figure(Writer& w, const StudySummary& s, const std::string& tag,
                                          const std::vector<std::string>& cases, const std::string& file,
                                          const std::string& column, const std::string& title,
                                          const std::string& ylabel, const std::string& png,
                                          const std::function<std::string(const std::string&)>& label) {
  PlotSpec spec;
  spec.title = title;
  spec.xlabel = "t [s]";
  spec.ylabel = ylabel;
  spec.width = 1200;
  for (const auto& c : cases) {
    const auto csv = history_csv(w, s, tag, c, file, column);
    if (!csv) continue;
    spec.series.push_back({csv->string(), 1, w.opt.filtered ? 3 : 2, label(c), "lines lw 1.5"});
  }
  if (spec.series.empty()) return std::nullopt;
  try {
    plot_png(spec, w.opt.out / png);
  } catch (const std::exception& e) {
    w.note(fmt::format("figure {}: {}", png, e.what()));
    return std::nullopt;
  }
  w.res.files.push_back(w.opt.out / png);
  return png;
}

// ---------------------------------------------------------------- Table 3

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

// The qualitative picture of the paper's Figs. 6-8, for every case of the study.
std::string impact_structure_table(const StudySummary& s, bool filtered) {
  std::string md = "\n### Impact structure and wall loads of every case\n\n";
  md += "The paper: at resonance P3 shows a single first peak, then double peaks at each impact; off resonance one "
        "smooth peak per impact; at 50% and 70% filling the double peak disappears and the peaks grow with filling. "
        "An impact is double when a second maximum stands clear of the first (docs/peaks.md).\n\n";
  const std::string kind = filtered ? "filtered" : "raw";
  md += md_row({"case", "θ0 / °", "ω / (rad·s⁻¹)", "filling", "status", "P3 impacts", "of them double (" + kind + ")",
                "P3 mean peak / Pa", "right-wall force mean peak / (N/m)", "bottom force mean peak / (N/m)"}) +
        md_rule(10);
  const std::string pre = filtered ? "_filtered" : "";
  for (const auto& r : s.rows) {
    const std::string name = r.value("case", std::string());
    if (!finished(r)) {
      md += md_row({name, "-", "-", "-", r.value("status", std::string()), "-", "-", "-", "-", "-"});
      continue;
    }
    auto cell = [&](const std::string& key) {
      const auto v = num(r, key);
      return v ? no_decimals(*v) : std::string("-");
    };
    md += md_row({name, shortest(num(r, "amplitude_deg").value_or(NAN)), shortest(num(r, "omega").value_or(NAN)),
                  num(r, "filling") ? fmt::format("{:.0f}%", 100 * *num(r, "filling")) : "-",
                  r.value("status", std::string()), cell("P3" + pre + "_peaks"), cell("P3" + pre + "_double_peaks"),
                  cell("P3" + pre + "_mean_peak"), cell("right" + pre + "_mean_peak"),
                  cell("bottom" + pre + "_mean_peak")});
  }
  return md;
}

// P3 at each amplitude, and the right-bulkhead force by filling.
std::string table2_figures(Writer& w, const StudySummary& s, const std::string& kind) {
  std::string md = "\n### P3 histories (" + kind + ")\n\n";
  for (double th : {4.0, 8.0}) {
    std::vector<std::string> cases;
    for (const PaperT3& p : kTable3)
      if (p.theta == th) cases.push_back(p.name);
    const auto fig = history_figure(
        w, s, "table2", cases, "probes.csv", "P3",
        fmt::format("P3 pressure, 30% filling, theta0 = {:g} deg ({})", th, kind), "p [Pa]",
        fmt::format("table2_p3_{:g}deg.png", th), [&](const std::string& c) {
          const json* r = s.row(c);
          return fmt::format("case {}, omega = {:g} rad/s", case_number(c), r ? num(*r, "omega").value_or(NAN) : NAN);
        });
    if (fig) md += fmt::format("![P3, {:g} deg]({})\n\n", th, *fig);
  }
  const auto fig = history_figure(w, s, "table2", {"case06", "case08", "case09"}, "loads.csv", "right",
                                  "Right-bulkhead force at resonance, 30/50/70% filling (" + kind + ")", "F [N/m]",
                                  "table2_right_filling.png", [&](const std::string& c) {
                                    const json* r = s.row(c);
                                    const auto f = r ? num(*r, "filling") : std::nullopt;
                                    return fmt::format("case {}, {:.0f}% filling", case_number(c), f ? 100 * *f : NAN);
                                  });
  if (fig) md += fmt::format("![right-bulkhead force by filling]({})\n\n", *fig);
  return md;
}

std::string table3_section(Writer& w, const StudySummary& s, const StudySummary* coarse, bool plots) {
  Table3Data data;
  std::string md = table3_intro(s, coarse);
  md += table3_table(w, s, coarse, data);
  md += increase_table(data.ours);
  md += impact_structure_table(s, w.opt.filtered);
  if (plots) md += table2_figures(w, s, w.opt.filtered ? "filtered" : "raw");
  return md;
}

// ---------------------------------------------------------------- Table 4

const Measure& measure_of(const DesignScore& d, int m) { return m == 0 ? d.right : m == 1 ? d.p3 : d.bottom; }
double value_of(const DesignScore& d, int m) { return m < 3 ? measure_of(d, m).ratio : d.score; }
double error_of(const DesignScore& d, int m) { return m < 3 ? measure_of(d, m).uncertainty() : d.score_uncertainty(); }
const char* kMeasureNames[] = {"right-wall force", "P3 pressure", "bottom force", "combined score"};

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

// A statement about designs, checked against ours with the resolution error.
struct Finding {
  std::string text, measure, ours, verdict;
};

std::string verdict(bool any_against, bool any_tie) {
  return any_against ? std::string("disagrees") : any_tie ? std::string("tied within resolution error")
                                                         : std::string("agrees");
}

// The paper's findings are comparisons between named designs; a finding
// whose designs are not all scored is left out.
class FindingChecks {
 public:
  explicit FindingChecks(const std::vector<DesignScore>& d) {
    for (const auto& x : d) by_[x.name] = &x;
  }
  bool have(std::initializer_list<const char*> cases) const {
    for (const char* c : cases)
      if (!by_.count(c)) return false;
    return true;
  }
  const DesignScore& design(const char* c) const { return *by_.at(c); }
  // "case-number value" of a design's measure m.
  std::string value(const char* c, int m) const {
    return fmt::format("{} {}", case_number(c), three_decimals(value_of(design(c), m)));
  }
  // a < b beyond the error: +1; b < a beyond it: -1; tied: 0.
  int compare(const char* a, const char* b, int m) const {
    const DesignScore &x = design(a), &y = design(b);
    if (tied(value_of(x, m), error_of(x, m), value_of(y, m), error_of(y, m))) return 0;
    return value_of(x, m) < value_of(y, m) ? 1 : -1;
  }
  // Strictly increasing along the list.
  void increasing(const std::string& text, std::initializer_list<const char*> cases, int m) {
    ordered(text, cases, m, false);
  }
  // The first is below each of the others.
  void lowest(const std::string& text, std::initializer_list<const char*> cases, int m) {
    ordered(text, cases, m, true);
  }
  void add(Finding f) { found_.push_back(std::move(f)); }
  const std::vector<Finding>& found() const { return found_; }

 private:
  // Each design against the one before it (increasing) or against the first
  // (lowest): smaller is "for", a tie within the resolution error neither.
  void ordered(const std::string& text, std::initializer_list<const char*> cases, int m, bool against_first) {
    const std::vector<const char*> v(cases);
    for (const char* c : v)
      if (!by_.count(c)) return;
    bool against = false, tie = false;
    std::string ours;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k) ours += ", ";
      ours += value(v[k], m);
      if (k) {
        const int c = compare(against_first ? v[0] : v[k - 1], v[k], m);
        against = against || c < 0;
        tie = tie || c == 0;
      }
    }
    found_.push_back({text, kMeasureNames[m], ours, verdict(against, tie)});
  }

  std::map<std::string, const DesignScore*> by_;
  std::vector<Finding> found_;
};

// The right-wall forces at H_b = D against the paper's 0.3 and 0.28 kN.
void check_force_levels(FindingChecks& f) {
  if (!f.have({"case10", "case13"})) return;
  const auto kn = [&](const char* c) { return f.design(c).right.value / 1000.0; };
  const bool close = std::abs(kn("case10") / 0.3 - 1) <= 0.25 && std::abs(kn("case13") / 0.28 - 1) <= 0.25;
  f.add({"H_b = D: vertical and T alike, right-wall force peaks about 0.3 kN (T about 0.28 kN)",
         "right-wall force mean peak / kN", fmt::format("10 {:.3f}, 13 {:.3f} kN", kn("case10"), kn("case13")),
         close ? "agrees (within 25%)" : "differs by more than 25%"});
}

void check_horizontal_poorest(FindingChecks& f) {
  if (!f.have({"case16", "case10", "case13"})) return;
  bool against = false, tie = false;
  for (const char* o : {"case10", "case13"}) {
    const int c = f.compare(o, "case16", 3);
    against = against || c < 0;
    tie = tie || c == 0;
  }
  f.add({"Horizontal baffles at the liquid level (H_b = D) are the poorest of the three types", kMeasureNames[3],
         fmt::format("{}, {}, {}", f.value("case16", 3), f.value("case10", 3), f.value("case13", 3)),
         verdict(against, tie)});
}

void check_double_vertical(FindingChecks& f) {
  if (!f.have({"case20", "case21"})) return;
  const int c = f.compare("case21", "case20", 1);
  f.add({"Double vertical + horizontal is not clearly better than vertical + horizontal", kMeasureNames[1],
         fmt::format("{}, {}", f.value("case21", 1), f.value("case20", 1)),
         c > 0 ? "disagrees" : c == 0 ? "agrees (tied within resolution error)" : "agrees"});
}

void check_recommended(FindingChecks& f, const std::vector<DesignScore>& d, const std::vector<Ranked>& ranked) {
  if (!f.have({"case19"})) return;
  std::string label;
  for (const auto& r : ranked)
    if (d[r.index].name == "case19") label = r.label;
  f.add({"Recommended design: double T", kMeasureNames[3], fmt::format("case 19 ranks {} of {}", label, d.size()),
         label == "1" ? "agrees" : label == "1=" ? "tied first" : "not first"});
}

// The paper's findings (section 3.2), in its order, checked against ours.
std::vector<Finding> paper_findings(const std::vector<DesignScore>& d, const std::vector<Ranked>& ranked) {
  FindingChecks f(d);
  for (int m : {1, 0}) {
    f.increasing("For a given type, a lower baffle gives larger peaks: vertical D < 0.8D < 0.6D",
                 {"case10", "case11", "case12"}, m);
    f.increasing("... T D < 0.8D < 0.6D", {"case13", "case14", "case15"}, m);
    f.increasing("... horizontal D < 0.8D < 0.6D", {"case16", "case17", "case18"}, m);
  }
  check_force_levels(f);
  f.lowest("H_b = 0.8D: the vertical baffle suppresses best (of vertical, T, horizontal)",
           {"case11", "case14", "case17"}, 0);
  f.lowest("H_b = 0.6D: the T baffle is better than the vertical", {"case15", "case12"}, 0);
  check_horizontal_poorest(f);
  f.lowest("Combined baffles: triple vertical slightly lower at P3 than double T", {"case22", "case19"}, 1);
  check_double_vertical(f);
  f.lowest("Double T best reduces the bottom impact (of the combined baffles)",
           {"case19", "case20", "case21", "case22"}, 2);
  check_recommended(f, d, ranked);
  return f.found();
}

std::string findings_table(const std::vector<Finding>& findings, const std::string& reference) {
  std::string md = "\n### The paper's findings (section 3.2) against ours\n\n";
  md += "Each finding as the paper states it, the measure it is checked on (ratios to " + reference +
        "), our values, and whether ours agree; a difference smaller than the resolution error counts as a tie, "
        "neither for nor against.\n\n";
  md += md_row({"finding", "measure", "ours", "verdict"}) + md_rule(4);
  for (const auto& f : findings) md += md_row({f.text, f.measure, f.ours, f.verdict});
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

const char* kSeries[3] = {"right", "P3", "bottom"};
using Values = std::array<double, 3>;  // right, P3, bottom

// A case's three mean impact peaks, when it has a finished run with all
// three. No impact peak at all (a bottom force that barely moves): its
// largest value after T/4 stands in, the optimizer's rule, not a mean of 0.
bool row_values(const json* r, const StudySummary& s, const std::string& name, bool filtered,
                std::vector<std::string>& notes, Values& v) {
  if (!r || !finished(*r)) return false;
  for (int m = 0; m < 3; ++m) {
    const std::string key = peak_key(kSeries[m], filtered);
    auto x = num(*r, key);
    if (!x) return false;
    const std::string base = key.substr(0, key.size() - std::string("_mean_peak").size());
    if (num(*r, base + "_peaks").value_or(1.0) == 0.0) {
      const auto big = num(*r, base + "_largest");
      if (!big) return false;
      x = big;
      notes.push_back(fmt::format("Table 4: {} in {}: {} has no impact peak; its largest value after T/4 ({:.0f}) "
                                  "stands in for the mean peak",
                                  name, s.dir.string(), kSeries[m], *big));
    }
    v[static_cast<std::size_t>(m)] = *x;
  }
  return true;
}

bool design_values(const StudySummary& s, const std::string& name, bool filtered, std::vector<std::string>& notes,
                   Values& v) {
  return row_values(s.row(name), s, name, filtered, notes, v);
}

// The replica intervals of an ensemble design's ratios and score: each
// completed member's own ratios (to the reference's values) and score, and
// their spread. The reference's own spread scales every design's ratios
// alike, so it moves no design against another and is left out.
void add_replica_intervals(DesignScore& d, const StudySummary& s, const Values& ref, bool filtered) {
  const auto it = s.members.find(d.name);
  if (it == s.members.end()) return;
  std::array<std::vector<double>, 3> ratios;
  std::vector<double> scores;
  for (const json& m : it->second) {
    if (m.value("status", std::string()) != "completed") continue;
    Values v{};
    std::vector<std::string> scratch;
    if (!row_values(&m, s, d.name, filtered, scratch, v)) continue;
    double sc = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      ratios[k].push_back(v[k] / ref[k]);
      sc += v[k] / ref[k] / 3.0;
    }
    scores.push_back(sc);
  }
  d.replicas = static_cast<int>(scores.size());
  if (scores.size() < 2) return;
  Measure* ms[3] = {&d.right, &d.p3, &d.bottom};
  for (std::size_t k = 0; k < 3; ++k) ms[k]->ci95 = spread(ratios[k]).ci95;
  d.score_ci95 = spread(scores).ci95;
}

// The reference's values, which every ratio divides by; throws when it has
// none or a zero one.
Values reference_values(const StudySummary& fine, const ReportOptions& opt, std::vector<std::string>& notes) {
  Values ref{};
  if (!design_values(fine, opt.reference, opt.filtered, notes, ref))
    throw std::runtime_error(fmt::format("report: --table4 {}: the reference case {} has no finished run with right, "
                                         "P3 and bottom peaks",
                                         fine.dir.string(), opt.reference));
  for (int m = 0; m < 3; ++m)
    if (!(ref[static_cast<std::size_t>(m)] > 0))
      throw std::runtime_error(fmt::format("report: --table4 {}: reference {} has mean {} peak {}: cannot divide by it",
                                           fine.dir.string(), opt.reference, kSeries[m],
                                           ref[static_cast<std::size_t>(m)]));
  return ref;
}

DesignScore design_score(const json& row, const std::string& name, const Values& v, const Values& ref) {
  DesignScore d;
  d.name = name;
  d.status = row.value("status", std::string());
  d.dx = num(row, "dx").value_or(0.0);
  d.guarded = num(row, "guarded");
  Measure* ms[3] = {&d.right, &d.p3, &d.bottom};
  for (std::size_t m = 0; m < 3; ++m) {
    ms[m]->value = v[m];
    ms[m]->ratio = v[m] / ref[m];
  }
  d.score = (d.right.ratio + d.p3.ratio + d.bottom.ratio) / 3.0;
  return d;
}

// The resolution errors of d's ratios and score from its coarse run's values.
void add_resolution_errors(DesignScore& d, const json& fine_row, const json& coarse_row, const Values& coarse_values,
                           const Values& coarse_ref, double order) {
  const double r = spacing_ratio(fine_row, coarse_row, d.name, "--table4-coarse");
  d.dx_coarse = num(coarse_row, "dx").value_or(0.0);
  Measure* ms[3] = {&d.right, &d.p3, &d.bottom};
  double coarse_score = 0.0;
  for (std::size_t m = 0; m < 3; ++m) {
    const double ratio_c = coarse_values[m] / coarse_ref[m];
    ms[m]->error = resolution_error(ms[m]->ratio, ratio_c, r, order);
    coarse_score += ratio_c / 3.0;
  }
  d.score_error = resolution_error(d.score, coarse_score, r, order);
}

}  // namespace

std::vector<DesignScore> table4_scores(const StudySummary& fine, const StudySummary* coarse, const ReportOptions& opt,
                                       std::vector<std::string>& notes) {
  const Values ref = reference_values(fine, opt, notes);
  Values ref_c{};
  const bool coarse_ref = coarse && design_values(*coarse, opt.reference, opt.filtered, notes, ref_c) &&
                          ref_c[0] > 0 && ref_c[1] > 0 && ref_c[2] > 0;
  if (coarse && !coarse_ref)
    notes.push_back(fmt::format("Table 4: the coarse study {} has no finished {} with peaks: no resolution errors",
                                coarse->dir.string(), opt.reference));
  std::vector<DesignScore> out;
  for (const auto& r : fine.rows) {
    const std::string name = r.value("case", std::string());
    // An unstable run's peaks are those of the part it ran (a design that
    // leaked within the first impacts scores near 0): it is reported, never ranked.
    if (r.value("status", std::string()) == "unstable") {
      notes.push_back(fmt::format("Table 4: {} went unstable in {} ({}): not ranked", name, fine.dir.string(),
                                  r.value("diagnosis", std::string("no diagnosis"))));
      continue;
    }
    Values v{};
    if (!design_values(fine, name, opt.filtered, notes, v)) {
      notes.push_back(fmt::format("Table 4: {} has no finished run in {} (status {}): left out", name,
                                  fine.dir.string(), r.value("status", std::string("?"))));
      continue;
    }
    DesignScore d = design_score(r, name, v, ref);
    add_replica_intervals(d, fine, ref, opt.filtered);
    Values vc{};
    if (coarse_ref && design_values(*coarse, name, opt.filtered, notes, vc))
      add_resolution_errors(d, r, *coarse->row(name), vc, ref_c, opt.order);
    else if (coarse_ref)
      notes.push_back(fmt::format("Table 4: {} has no finished coarse run in {}: its ranks take no resolution error",
                                  name, coarse->dir.string()));
    out.push_back(d);
  }
  return out;
}

ReportResult write_report(const ReportOptions& opt) {
  if (opt.table2.empty() && opt.table4.empty())
    throw std::runtime_error("report: give --table2 DIR and/or --table4 DIR (finished slosh study folders)");
  if (!opt.table2_coarse.empty() && opt.table2.empty())
    throw std::runtime_error("report: --table2-coarse needs --table2");
  if (!opt.table4_coarse.empty() && opt.table4.empty())
    throw std::runtime_error("report: --table4-coarse needs --table4");
  if (!(opt.order > 0)) throw std::runtime_error(fmt::format("report: --order = {}: must be > 0", opt.order));
  if (opt.out.empty()) throw std::runtime_error("report: no output folder");
  // Read everything before writing anything.
  std::optional<StudySummary> t2, t2c, t4, t4c;
  if (!opt.table2.empty()) t2 = load_study_summary(opt.table2, "--table2");
  if (!opt.table2_coarse.empty()) t2c = load_study_summary(opt.table2_coarse, "--table2-coarse");
  if (!opt.table4.empty()) t4 = load_study_summary(opt.table4, "--table4");
  if (!opt.table4_coarse.empty()) t4c = load_study_summary(opt.table4_coarse, "--table4-coarse");
  if (t4) {
    std::vector<std::string> scratch;
    (void)table4_scores(*t4, t4c ? &*t4c : nullptr, opt, scratch);  // throws on a bad reference or spacing
  }
  prepare_output_dir(opt.out);

  ReportResult res;
  Writer w{opt, res};
  bool plots = opt.plots;
  if (plots && !gnuplot_available()) {
    plots = false;
    w.note("figures skipped: gnuplot not found (install the Debian package gnuplot-nox)");
  }
  std::string md = "# Slosh: the paper's studies reproduced\n\n";
  md += "Zhang et al. 2024, *Journal of Ship Mechanics* 28(5), sections 3.1-3.2. Made by `slosh report` from finished "
        "`slosh study` folders; definitions in `docs/peaks.md` and `docs/studies.md`.\n\n";
  std::string body;
  if (t2) body += table3_section(w, *t2, t2c ? &*t2c : nullptr, plots);
  if (t4) body += (body.empty() ? "" : "\n") + table4_section(w, *t4, t4c ? &*t4c : nullptr, plots);
  md += body;
  if (!res.notes.empty()) {
    md += "\n## Notes\n\n";
    for (const auto& n : res.notes) md += "- " + n + "\n";
  }
  res.markdown = opt.out / "report.md";
  sph::io::write_text_atomic(res.markdown, md);
  return res;
}

}  // namespace studies
