// slosh report: Table 3 against the paper, the Table 4 ranking and its ties
// (studies/report.hpp), on synthetic study summaries.
#include <catch2/catch.hpp>

#include "support.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>

#include "studies/ensemble.hpp"
#include "studies/report.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

struct Dir : test_support::TempDir {
  Dir() : test_support::TempDir("slosh_report_") {}
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> labels(const std::vector<studies::Ranked>& r, std::size_t n) {
  std::vector<std::string> out(n);
  for (const auto& x : r) out[x.index] = x.label;
  return out;
}

// A study summary as run_cases writes it, with only the columns the report reads.
json row(const std::string& name, double dx, double right, double p3, double bottom) {
  return {{"case", name},
          {"status", "completed"},
          {"dx", dx},
          {"amplitude_deg", 8},
          {"omega", 3.357},
          {"filling", 0.3},
          {"filter_hz", 10.0},
          {"baffle_area", 0.004},
          {"right_filtered_mean_peak", right},
          {"P3_filtered_mean_peak", p3},
          {"bottom_filtered_mean_peak", bottom},
          {"right_mean_peak", 1.5 * right},
          {"P3_mean_peak", 1.5 * p3},
          {"bottom_mean_peak", 1.5 * bottom}};
}

fs::path write_summary(const fs::path& dir, const std::string& study, const std::vector<json>& rows) {
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json") << json{{"study", study}, {"cases", rows}}.dump(2);
  return dir;
}

}  // namespace

TEST_CASE("report: ranks with ties group designs the resolution cannot tell apart", "[study][report]") {
  using studies::rank_with_ties;
  // b and c differ by 0.02 < sqrt(0.02^2 + 0.02^2): tied; d is clear of both.
  const std::vector<double> s = {1.0, 0.5, 0.52, 0.55, 0.9}, e = {0.01, 0.02, 0.02, 0.01, 0.01};
  CHECK(labels(rank_with_ties(s, e), 5) == std::vector<std::string>{"5", "1=", "1=", "3", "4"});
  const auto r = rank_with_ties(s, e);
  CHECK(r[0].index == 1);
  CHECK(r[2].rank == 3);
  // A tie between the first and the third takes in the second between them,
  // though the second is clear of each: its place relative to them is unknown.
  CHECK(labels(rank_with_ties({0.0, 0.1, 0.2}, {0.1, 0.0, 0.2}), 3) == std::vector<std::string>{"1=", "1=", "1="});
  // Without errors only equal scores tie.
  CHECK(labels(rank_with_ties({0.3, 0.1, 0.2, 0.1}, {0, 0, 0, 0}), 4) ==
        std::vector<std::string>{"4", "1=", "3", "1="});
  CHECK(studies::tied(1.0, 0.03, 1.04, 0.04));
  CHECK_FALSE(studies::tied(1.0, 0.03, 1.06, 0.04));
}

TEST_CASE("report: resolution error |fine - coarse| / (r^p - 1)", "[study][report]") {
  CHECK(studies::resolution_error(1.2, 1.0, 1.1, 1.0) == Approx(2.0));
  CHECK(studies::resolution_error(1.0, 1.2, 1.1, 2.0) == Approx(0.2 / 0.21));
  CHECK_THROWS_WITH(studies::resolution_error(1, 1, 1.0, 1), Contains("r = 1"));
}

TEST_CASE("report: Table 4 ranking with ties from a coarser study", "[study][report]") {
  Dir d;
  // Reference case 6: right 1000, P3 4000, bottom 2000. Scores: case10 0.5,
  // case11 0.52, case12 0.9. The coarse study (dx 0.0088, r = 1.1) moves
  // case11's ratios by 0.003: error 0.03 > 0.02, so cases 10 and 11 tie.
  const auto fine = write_summary(d / "fine", "table4",
                                  {row("case06", 0.008, 1000, 4000, 2000), row("case10", 0.008, 500, 2000, 1000),
                                   row("case11", 0.008, 520, 2080, 1040), row("case12", 0.008, 900, 3600, 1800)});
  const auto coarse = write_summary(d / "coarse", "table4",
                                    {row("case06", 0.0088, 1000, 4000, 2000), row("case10", 0.0088, 500, 2000, 1000),
                                     row("case11", 0.0088, 523, 2092, 1046), row("case12", 0.0088, 900, 3600, 1800)});
  studies::ReportOptions o;
  o.table4 = fine;
  o.table4_coarse = coarse;
  o.out = d / "report";
  o.plots = false;
  std::vector<std::string> notes;
  const studies::StudySummary f = studies::load_study_summary(fine), c = studies::load_study_summary(coarse);
  const auto scores = studies::table4_scores(f, &c, o, notes);
  REQUIRE(scores.size() == 4);
  CHECK(scores[0].score == Approx(1.0));
  CHECK(scores[2].score == Approx(0.52));
  CHECK(scores[2].right.ratio == Approx(0.52));
  REQUIRE(scores[2].score_error);
  CHECK(*scores[2].score_error == Approx(0.03));
  CHECK(*scores[1].score_error == Approx(0.0));
  CHECK(notes.empty());

  const auto res = studies::write_report(o);
  const std::string md = slurp(res.markdown);
  CHECK_THAT(md, Contains("| 1= | case10 | vertical | D |"));
  CHECK_THAT(md, Contains("| 1= | case11 | vertical | 0.8D |"));
  CHECK_THAT(md, Contains("| 3 | case12 | vertical | 0.6D |"));
  CHECK_THAT(md, Contains("| 4 | case06 | none (reference) |"));
  CHECK_THAT(md, Contains("**0.520** ± 0.030"));
  CHECK_THAT(md, Contains("r = dx_coarse / dx_fine = 1.1"));
  // the paper's finding for vertical baffles, checked with the ties
  CHECK_THAT(md, Contains("vertical D < 0.8D < 0.6D | P3 pressure | 10 0.500, 11 0.520, 12 0.900 | tied within "
                          "resolution error"));
  const std::string csv = slurp(d / "report" / "table4.csv");
  CHECK_THAT(csv, Contains("\n1,1=,case10,vertical,D,"));
  CHECK_THAT(csv, Contains("\n3,3,case12,"));

  // Without the coarse study nothing ties.
  o.table4_coarse.clear();
  CHECK_THAT(slurp(studies::write_report(o).markdown), Contains("| 1 | case10 |") && Contains("| 2 | case11 |"));

  // A "coarse" study that is not coarser, a missing folder, a missing reference.
  o.table4_coarse = fine;
  CHECK_THROWS_WITH(studies::write_report(o), Contains("dx = 0.008 is not coarser"));
  o.table4_coarse = d / "nowhere";
  CHECK_THROWS_WITH(studies::write_report(o), Contains("--table4-coarse") && Contains("no summary.json"));
  o.table4_coarse.clear();
  o.reference = "case99";
  CHECK_THROWS_WITH(studies::write_report(o), Contains("reference case case99"));
}

TEST_CASE("report: Table 3 against the paper's mean P3 peaks and their increase with amplitude",
          "[study][report]") {
  Dir d;
  // Ours filtered 10% above the paper, raw 20% above.
  struct C {
    const char* name;
    double theta, omega, paper;
  };
  const C cases[] = {{"case02", 4, 2, 630},  {"case03", 4, 3.357, 1726}, {"case04", 4, 5, 878},
                     {"case05", 8, 2, 906},  {"case06", 8, 3.357, 3796}, {"case07", 8, 5, 1410}};
  std::vector<json> rows;
  for (const auto& c : cases) {
    json r = row(c.name, 0.006, 1, 1, 1);
    r["amplitude_deg"] = c.theta;
    r["omega"] = c.omega;
    r["P3_filtered_mean_peak"] = 1.1 * c.paper;
    r["P3_mean_peak"] = 1.2 * c.paper;
    r["P3_filtered_peaks"] = 5;
    r["P3_filtered_double_peaks"] = c.omega == 3.357 ? 4 : 0;
    rows.push_back(r);
  }
  rows.push_back({{"case", "case08"}, {"status", "pending"}});
  studies::ReportOptions o;
  o.table2 = write_summary(d / "t2", "table2", rows);
  o.out = d / "report";
  o.plots = false;
  const auto res = studies::write_report(o);
  const std::string md = slurp(res.markdown);
  CHECK_THAT(md, Contains("Table 3. Comparison of mean pressure peaks at 30% filling rate"));
  CHECK_THAT(md, Contains("| 8 | 3.357 | case06 | 3796 | 4176 | +10.0% | 4555 | +20.0% | (resonance) | - | 5 (4) |"));
  // linear theory for 4 deg at 2 rad/s over 10 s: 880 Pa (slosh theory)
  CHECK_THAT(md, Contains("| 4 | 2 | case02 | 630 | 693 | +10.0% | 756 | +20.0% | 880 | -21.2% | 5 (0) |"));
  CHECK_THAT(md, Contains("| 3.357 | 3 → 6 | 119% | +119.9% | +119.9% |"));
  CHECK_THAT(md, Contains("| 2 | 2 → 5 | 43% | +43.8% | +43.8% |"));
  CHECK_THAT(md, Contains("| case08 | - | - | - | pending |"));
  const std::string csv = slurp(d / "report" / "table3.csv");
  CHECK_THAT(csv, Contains("\ncase06,8,3.357,3796,"));
}

TEST_CASE("report: the command refuses bad input with one line and writes nothing", "[study][report][cli]") {
  Dir d;
  const fs::path out = d / "report";
  const std::string cmd = std::string(SLOSH_BINARY) + " report --out " + out.string() + " 2>" + (d / "err").string();
  int rc = std::system(cmd.c_str());
  CHECK(WEXITSTATUS(rc) != 0);
  CHECK_THAT(slurp(d / "err"), Contains("give --table2 DIR and/or --table4 DIR"));
  rc = std::system((std::string(SLOSH_BINARY) + " report --table4 " + (d / "none").string() + " --out " + out.string() +
                    " 2>" + (d / "err").string())
                       .c_str());
  CHECK(WEXITSTATUS(rc) != 0);
  const std::string err = slurp(d / "err");
  CHECK_THAT(err, Contains("--table4") && Contains("no summary.json"));
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("report: a design whose run went unstable is reported, not ranked", "[study][report]") {
  Dir d;
  // case22 leaked at 0.57 s: its peaks are those of a quiet start, near 0; ranked, it would come first.
  json bad = row("case22", 0.008, 1, 1, 1);
  bad["status"] = "unstable";
  bad["diagnosis"] = "fluid particle inside solid 'b0' (particle 2343, t = 0.574 s)";
  const auto fine = write_summary(d / "fine", "table4",
                                  {row("case06", 0.008, 1000, 4000, 2000), row("case10", 0.008, 500, 2000, 1000), bad});
  studies::ReportOptions o;
  o.table4 = fine;
  o.out = d / "report";
  o.plots = false;
  std::vector<std::string> notes;
  const auto scores = studies::table4_scores(studies::load_study_summary(fine), nullptr, o, notes);
  REQUIRE(scores.size() == 2);
  for (const auto& s : scores) CHECK(s.name != "case22");
  REQUIRE(notes.size() == 1);
  CHECK_THAT(notes[0], Contains("case22 went unstable") && Contains("not ranked") && Contains("inside solid"));
}

TEST_CASE("report: a history with no impact peak ranks on its largest value, not on 0", "[study][report]") {
  Dir d;
  // case14's bottom force barely moves: no impact peak, mean peak 0. Scored as
  // 0 it would rank first; its largest value after T/4 stands in.
  json quiet = row("case14", 0.008, 500, 2000, 0.0);
  quiet["bottom_filtered_peaks"] = 0;
  quiet["bottom_filtered_largest"] = 2100.0;
  const auto fine = write_summary(d / "fine", "table4",
                                  {row("case06", 0.008, 1000, 4000, 2000), row("case10", 0.008, 500, 2000, 1000), quiet});
  studies::ReportOptions o;
  o.table4 = fine;
  o.out = d / "report";
  o.plots = false;
  std::vector<std::string> notes;
  const auto scores = studies::table4_scores(studies::load_study_summary(fine), nullptr, o, notes);
  REQUIRE(scores.size() == 3);
  for (const auto& s : scores)
    if (s.name == "case14") CHECK(s.bottom.value == 2100.0);
  REQUIRE(!notes.empty());
  CHECK_THAT(notes[0], Contains("case14") && Contains("no impact peak") && Contains("2100"));
  // without the stand-in value the design cannot be scored: left out, not ranked at 0
  quiet.erase("bottom_filtered_largest");
  const auto fine2 = write_summary(d / "fine2", "table4", {row("case06", 0.008, 1000, 4000, 2000), quiet});
  o.table4 = fine2;
  notes.clear();
  const auto scores2 = studies::table4_scores(studies::load_study_summary(fine2), nullptr, o, notes);
  for (const auto& s : scores2) CHECK(s.name != "case14");
}

namespace {

// Members of an ensemble as run_cases writes them: each a row with its
// ensemble's name, the three measures scaled by its factor.
std::vector<json> members(const std::string& name, double right, double p3, double bottom,
                          const std::vector<double>& factors) {
  std::vector<json> out;
  for (std::size_t k = 0; k < factors.size(); ++k) {
    json r = row(name + ".r0" + std::to_string(k), 0.008, right * factors[k], p3 * factors[k], bottom * factors[k]);
    r["ensemble"] = name;
    r["replica"] = k;
    out.push_back(r);
  }
  return out;
}

// A study folder with an ensemble.json made by the study runner's own
// ensemble_rows from the member rows.
fs::path write_ensemble_study(const fs::path& dir, const std::vector<json>& rows) {
  write_summary(dir, "table4", rows);
  std::vector<nlohmann::ordered_json> ordered;
  for (const auto& r : rows) ordered.push_back(nlohmann::ordered_json::parse(r.dump()));
  nlohmann::ordered_json e;
  e["ensembles"] = studies::ensemble_rows(ordered);
  std::ofstream(dir / "ensemble.json") << e.dump(2);
  return dir;
}

}  // namespace

TEST_CASE("report: Table 4 of ensembles ranks replica means, and the replica interval decides ties",
          "[study][report][ensemble]") {
  Dir d;
  // case10's members score 0.50 x (0.96, 1.00, 1.04), case11's 0.52 x (0.96,
  // 1.00, 1.04): intervals of 0.02 x 4.30 / sqrt(3) = 0.050 and 0.052, more
  // than the 0.02 between them: tied. case12's (0.9) is clear of both.
  std::vector<json> rows = {row("case06", 0.008, 1000, 4000, 2000)};
  for (const auto& m : members("case10", 500, 2000, 1000, {0.96, 1.0, 1.04})) rows.push_back(m);
  for (const auto& m : members("case11", 520, 2080, 1040, {0.96, 1.0, 1.04})) rows.push_back(m);
  for (const auto& m : members("case12", 900, 3600, 1800, {0.99, 1.0, 1.01})) rows.push_back(m);
  const auto fine = write_ensemble_study(d / "wide", rows);
  studies::ReportOptions o;
  o.table4 = fine;
  o.out = d / "report";
  o.plots = false;
  std::vector<std::string> notes;
  const studies::StudySummary f = studies::load_study_summary(fine);
  CHECK(f.rows.size() == 4);        // the members give way to their ensembles
  CHECK(f.members.at("case11").size() == 3);
  const auto scores = studies::table4_scores(f, nullptr, o, notes);
  REQUIRE(scores.size() == 4);
  CHECK(scores[1].name == "case10");
  CHECK(scores[1].score == Approx(0.5));
  CHECK(scores[1].replicas == 3);
  REQUIRE(scores[1].score_ci95);
  CHECK(*scores[1].score_ci95 == Approx(4.302653 * 0.02 / std::sqrt(3.0)).epsilon(1e-6));
  CHECK(scores[1].score_uncertainty() == Approx(*scores[1].score_ci95));
  CHECK_FALSE(scores[0].score_ci95);
  const std::string md = slurp(studies::write_report(o).markdown);
  CHECK_THAT(md, Contains("| 1= | case10 |") && Contains("| 1= | case11 |") && Contains("| 3 | case12 |"));
  CHECK_THAT(md, Contains("combined uncertainty u = sqrt(e² + ci²)"));
  CHECK_THAT(md, Contains("**0.500** ± 0.050"));
  const std::string csv = slurp(d / "report" / "table4.csv");
  CHECK_THAT(csv, Contains(",replicas,right_ratio_ci95,"));

  // The same means with a tight spread: the two separate.
  std::vector<json> tight = {row("case06", 0.008, 1000, 4000, 2000)};
  for (const auto& m : members("case10", 500, 2000, 1000, {0.999, 1.0, 1.001})) tight.push_back(m);
  for (const auto& m : members("case11", 520, 2080, 1040, {0.999, 1.0, 1.001})) tight.push_back(m);
  o.table4 = write_ensemble_study(d / "tight", tight);
  const std::string md2 = slurp(studies::write_report(o).markdown);
  CHECK_THAT(md2, Contains("| 1 | case10 |") && Contains("| 2 | case11 |"));

  // One-run designs say that the spread is not in their ±.
  o.table4 = write_summary(d / "single", "table4", {row("case06", 0.008, 1000, 4000, 2000), row("case10", 0.008, 500, 2000, 1000)});
  CHECK_THAT(slurp(studies::write_report(o).markdown), Contains("Each design is one run (no ensemble)"));
}
