// The Table 4 scores: each design's mean impact peaks as ratios to the
// reference's, with the replica intervals of an ensemble and the resolution
// errors from a coarser study, and the ranking with ties they decide.
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <fmt/format.h>
#include "report_parts.hpp"
#include "studies/ensemble.hpp"

namespace studies {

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

}  // namespace studies

namespace studies::paper {

double spacing_ratio(const json& fine, const json& coarse, const std::string& name, const std::string& what) {
  const auto df = num(fine, "dx"), dc = num(coarse, "dx");
  if (!df || !dc) throw std::runtime_error(fmt::format("report: {} case {}: no dx in summary.json", what, name));
  if (!(*dc > *df))
    throw std::runtime_error(fmt::format("report: {} case {}: dx = {} is not coarser than the fine study's dx = {}", what,
                                         name, *dc, *df));
  return *dc / *df;
}

namespace {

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

}  // namespace studies::paper

namespace studies {

std::vector<DesignScore> table4_scores(const StudySummary& fine, const StudySummary* coarse, const ReportOptions& opt,
                                       std::vector<std::string>& notes) {
  using namespace paper;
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

}  // namespace studies
