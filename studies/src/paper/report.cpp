// The paper report assembled (write_report): its study folders read, each
// table's section written (table3.cpp, table4.cpp), the notes gathered into
// report.md; and the Markdown, CSV and cell text all the sections share.
#include "studies/report.hpp"

#include <cctype>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <fmt/format.h>
#include "report_parts.hpp"
#include "sph/io.hpp"
#include "studies/gnuplot.hpp"
#include "studies/run.hpp"

namespace studies {

namespace fs = std::filesystem;
using nlohmann::json;

const json* StudySummary::row(const std::string& case_name) const {
  for (const auto& r : rows)
    if (r.value("case", std::string()) == case_name) return &r;
  return nullptr;
}

namespace {

// DIR/summary.json's rows, checked to be a study summary.
StudySummary read_summary(const fs::path& dir, const std::string& what) {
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
  return s;
}

// An ensemble's members give way to its row of replica means.
void fold_ensembles(StudySummary& s, const fs::path& ep, const std::string& what) {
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

}  // namespace

StudySummary load_study_summary(const fs::path& dir, const std::string& what) {
  StudySummary s = read_summary(dir, what);
  const fs::path ep = dir / "ensemble.json";
  if (fs::exists(ep)) fold_ensembles(s, ep, what);
  return s;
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
  paper::Writer w{opt, res};
  bool plots = opt.plots;
  if (plots && !gnuplot_available()) {
    plots = false;
    w.note("figures skipped: gnuplot not found (install the Debian package gnuplot-nox)");
  }
  std::string md = "# Slosh: the paper's studies reproduced\n\n";
  md += "Zhang et al. 2024, *Journal of Ship Mechanics* 28(5), sections 3.1-3.2. Made by `slosh report` from finished "
        "`slosh study` folders; definitions in `docs/peaks.md` and `docs/studies.md`.\n\n";
  std::string body;
  if (t2) body += paper::table3_section(w, *t2, t2c ? &*t2c : nullptr, plots);
  if (t4) {
    // Two appends, not "\n" + section: GCC 12 warns falsely (-Wrestrict) on that.
    if (!body.empty()) body += "\n";
    body += paper::table4_section(w, *t4, t4c ? &*t4c : nullptr, plots);
  }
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

namespace studies::paper {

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
std::string shortest(double v) { return fmt::format("{}", v); }

std::string case_number(const std::string& name) {
  std::string digits;
  for (char c : name)
    if (std::isdigit(static_cast<unsigned char>(c))) digits += c;
  if (digits.empty()) return name;
  return std::to_string(std::stoi(digits));
}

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

}  // namespace studies::paper
