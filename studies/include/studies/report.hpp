#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

// The paper's comparisons from finished study folders (docs/studies.md):
// Table 3 (mean P3 impact peaks of cases 2-7 against the paper's) and the
// Table 4 ranking of the baffle designs against the bare tank, with designs
// whose scores differ by less than their resolution error reported as tied.
namespace studies {

// DIR/summary.json of a study folder (written by run_cases).
struct StudySummary {
  std::filesystem::path dir;
  std::string study;
  std::vector<nlohmann::json> rows;  // one per case, in study order
  // A case run as an ensemble (docs/ensembles.md) has one row in `rows`,
  // its ensemble row (replica means) from DIR/ensemble.json, and its
  // members' rows here.
  std::map<std::string, std::vector<nlohmann::json>> members;
  const nlohmann::json* row(const std::string& case_name) const;
};
// Throws std::runtime_error (one line, naming what and the folder) when the
// folder has no readable summary.json.
StudySummary load_study_summary(const std::filesystem::path& dir, const std::string& what = "study");

// Richardson-style error of a result at the finer spacing, from the same
// result at a spacing r = dx_coarse / dx_fine > 1 times coarser, for a
// result converging at order p: |fine - coarse| / (r^p - 1).
double resolution_error(double fine, double coarse, double r, double p);

// Two results are tied when they differ by less than their combined
// resolution error, sqrt(ea^2 + eb^2) (the two errors are independent).
bool tied(double a, double ea, double b, double eb);

// Rank scores, lower first. Ties group: a group is the shortest run of
// consecutive designs in score order such that no design inside it is tied
// with one outside it, so every tied pair shares a group and a design's
// place relative to anything outside its group is resolved. A group starting
// at place k (1-based) has rank k; the label of a group of more than one is
// "k=" (competition ranking: 1, 2=, 2=, 4). Without errors (all zero) only
// equal scores tie.
struct Ranked {
  std::size_t index = 0;  // into the input
  int rank = 0;
  std::string label;      // "3" or "3="
};
std::vector<Ranked> rank_with_ties(const std::vector<double>& score, const std::vector<double>& error);

// One design's Table 4 measures, as ratios to the reference case.
struct Measure {
  double value = 0.0;        // mean impact peak (Pa or N/m)
  double ratio = 0.0;        // value / the reference's value
  std::optional<double> error;  // resolution error of ratio, when a coarse study is given
  std::optional<double> ci95;   // 95 % interval of ratio over the replicas, when an ensemble
  // What ties are judged by: the resolution error and the replica interval
  // in quadrature (combined_uncertainty), 0 when neither is known.
  double uncertainty() const;
};
struct DesignScore {
  std::string name;
  std::string status;        // completed | unstable
  Measure right, p3, bottom;
  double score = 0.0;        // mean of the three ratios
  std::optional<double> score_error;
  std::optional<double> score_ci95;   // over the replicas: the spread of each member's own score
  int replicas = 1;
  double score_uncertainty() const;
  double dx = 0.0, dx_coarse = 0.0;
  std::optional<double> guarded;  // particles the solid guard moved (docs/solver.md), when known
};

struct ReportOptions {
  std::filesystem::path table2, table2_coarse, table4, table4_coarse;  // study folders (empty: none)
  std::filesystem::path out;   // report folder: report.md, CSVs, figures
  double order = 1.0;          // p of resolution_error
  bool filtered = true;        // rank by the low-pass filtered peaks (false: raw)
  std::string reference = "case06";  // the Table 4 reference design (no baffle)
  bool plots = true;           // figures through gnuplot (skipped with a note when it is missing)
};

// The Table 4 scores of every finished case of fine (the reference
// included), with errors from coarse when given. Cases that are not finished
// are left out and named in notes. Throws when the reference is missing or
// has a zero measure.
std::vector<DesignScore> table4_scores(const StudySummary& fine, const StudySummary* coarse, const ReportOptions& opt,
                                       std::vector<std::string>& notes);

struct ReportResult {
  std::filesystem::path markdown;
  std::vector<std::filesystem::path> files;  // CSVs and figures written
  std::vector<std::string> notes;            // what could not be done, one line each
};
// Write OUT/report.md with the sections the given folders allow (at least
// one of table2, table4), OUT/table3.csv, OUT/table4.csv, and figures.
ReportResult write_report(const ReportOptions& opt);

}  // namespace studies
