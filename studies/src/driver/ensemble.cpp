#include "studies/ensemble.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <map>
#include <fmt/format.h>
#include "sph/io.hpp"
#include "studies/run.hpp"
#include "studies/study_runner.hpp"

namespace studies {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

std::string member_name(const std::string& case_name, int k, int replicas) {
  return fmt::format("{}.r{:0{}d}", case_name, k, replicas > 100 ? 3 : 2);
}

ExpandedStudy expand_replicas(const Study& study, const std::vector<std::string>& cases,
                              const std::vector<std::string>& overrides) {
  ExpandedStudy ex;
  ex.study = study;
  ex.study.case_names.clear();
  ex.study.cases.clear();
  std::map<std::string, std::vector<std::string>> members;  // expanded case -> its members
  for (std::size_t i = 0; i < study.case_names.size(); ++i) {
    const std::string& name = study.case_names[i];
    int replicas = 1;
    try {
      const geometry::Scene sc = load_study_case(study, name, overrides);
      if (!sc.ensemble.perturbed()) replicas = sc.ensemble.replicas;
    } catch (const std::exception&) {
      // kept as it is: the study runner reports why it does not resolve
    }
    if (replicas <= 1) {
      ex.study.case_names.push_back(name);
      ex.study.cases.push_back(study.cases[i]);
      continue;
    }
    ex.has_ensembles = true;
    for (int k = 0; k < replicas; ++k) {
      YAML::Node tag(YAML::NodeType::Map);
      tag["ensemble"]["replica"] = k;
      const std::string m = member_name(name, k, replicas);
      ex.study.case_names.push_back(m);
      ex.study.cases.push_back(merge_documents(study.cases[i], tag));
      members[name].push_back(m);
    }
  }
  for (const auto& name : cases)
    for (const auto& c : cases_of(study, name)) {
      const auto it = members.find(c);
      if (it == members.end()) ex.selection.push_back(c);
      else ex.selection.insert(ex.selection.end(), it->second.begin(), it->second.end());
    }
  return ex;
}

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool is_spread_column(const std::string& col) {
  return ends_with(col, "_mean_peak") || ends_with(col, "_max_peak") || ends_with(col, "_largest");
}

ojson number_or_null(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

// The member rows of each ensemble, in study order.
std::vector<std::pair<std::string, std::vector<const ojson*>>> groups_of(const std::vector<ojson>& rows) {
  std::vector<std::pair<std::string, std::vector<const ojson*>>> groups;
  for (const auto& r : rows) {
    if (!r.contains("ensemble") || !r["ensemble"].is_string()) continue;
    const std::string e = r["ensemble"].get<std::string>();
    if (groups.empty() || groups.back().first != e) groups.push_back({e, {}});
    groups.back().second.push_back(&r);
  }
  return groups;
}

}  // namespace

std::vector<ojson> ensemble_rows(const std::vector<ojson>& member_rows) {
  std::vector<ojson> out;
  for (const auto& [name, members] : groups_of(member_rows)) {
    ojson row;
    row["case"] = name;
    int finished = 0, unstable = 0;
    double wall = 0, guarded = 0;
    bool guard_known = true;
    std::vector<const ojson*> completed;
    for (const ojson* m : members) {
      const std::string st = m->value("status", std::string());
      if (st == "completed" || st == "unstable") ++finished;
      if (st == "unstable") ++unstable;
      if (st == "completed") completed.push_back(m);
      if (m->contains("wall_seconds") && (*m)["wall_seconds"].is_number()) wall += (*m)["wall_seconds"].get<double>();
      if (m->contains("guarded") && (*m)["guarded"].is_number()) guarded += (*m)["guarded"].get<double>();
      else guard_known = false;
    }
    const int n = static_cast<int>(members.size());
    row["status"] = finished == 0 ? "pending" : finished < n ? "partial" : unstable ? "unstable" : "completed";
    row["replicas"] = n;
    row["finished"] = finished;
    row["unstable"] = unstable;
    row["wall_seconds"] = wall;
    row["guarded"] = guard_known ? ojson(guarded) : ojson(nullptr);  // all members together
    // The scene's facts are the same in every member: the first member's.
    const ojson& first = *members.front();
    for (const char* k : {"dx", "particles", "steps", "t_end", "motion", "amplitude_deg", "omega", "depth", "filling",
                          "period", "filter_hz", "baffles", "baffle_area", "baffle_length"})
      if (first.contains(k)) row[k] = first[k];
    // The spread columns, in the members' column order.
    std::vector<std::string> cols;
    for (const ojson* m : completed)
      for (const auto& [k, v] : m->items())
        if (is_spread_column(k) && std::find(cols.begin(), cols.end(), k) == cols.end()) cols.push_back(k);
    for (const auto& c : cols) {
      std::vector<double> v;
      for (const ojson* m : completed)
        if (m->contains(c) && (*m)[c].is_number()) v.push_back((*m)[c].get<double>());
      const Spread s = spread(v);
      row[c] = number_or_null(s.mean);
      row[c + "_sd"] = number_or_null(s.sd);
      row[c + "_ci95"] = number_or_null(s.ci95);
      row[c + "_n"] = s.n;
    }
    out.push_back(std::move(row));
  }
  return out;
}

ojson peaks_by_index(const fs::path& dir, const std::vector<ojson>& member_rows,
                     const std::vector<geometry::Scene>& member_scenes) {
  ojson out = ojson::object();
  // name -> column -> raw|filtered -> per-member peak lists
  std::map<std::string, std::map<std::string, std::array<std::vector<std::vector<Peak>>, 2>>> lists;
  std::vector<std::string> order;
  for (std::size_t i = 0; i < member_rows.size(); ++i) {
    const ojson& r = member_rows[i];
    if (!r.contains("ensemble") || r.value("status", std::string()) != "completed") continue;
    const std::string e = r["ensemble"].get<std::string>();
    if (std::find(order.begin(), order.end(), e) == order.end()) order.push_back(e);
    const geometry::Scene& sc = member_scenes[i];
    const fs::path mdir = dir / r["case"].get<std::string>();
    const double period = excitation_period(sc);
    const PeakSettings ps = peak_settings(sc);
    for (const char* file : {"probes.csv", "loads.csv"}) {
      const History h = read_history(mdir / file);
      for (std::size_t k = 0; k < h.names.size(); ++k) {
        const PeakSummary s = summarise_peaks(h.t, h.values[k], period, ps);
        if (!s.measured) continue;
        auto& slot = lists[e][h.names[k]];
        slot[0].push_back(s.raw.peaks);
        if (s.filtered) slot[1].push_back(s.filtered->peaks);
      }
    }
  }
  for (const auto& e : order) {
    ojson cols = ojson::object();
    for (const auto& [col, both] : lists[e]) {
      ojson c = ojson::object();
      for (int f = 0; f < 2; ++f) {
        std::size_t most = 0;
        for (const auto& l : both[f]) most = std::max(most, l.size());
        ojson arr = ojson::array();
        for (std::size_t k = 0; k < most; ++k) {
          std::vector<double> v, t;
          for (const auto& l : both[f])
            if (k < l.size()) {
              v.push_back(l[k].value);
              t.push_back(l[k].t);
            }
          const Spread s = spread(v), st = spread(t);
          arr.push_back({{"index", k + 1}, {"n", s.n}, {"t_mean", number_or_null(st.mean)},
                         {"mean", number_or_null(s.mean)}, {"sd", number_or_null(s.sd)},
                         {"ci95", number_or_null(s.ci95)}});
        }
        if (f == 1 && both[f].empty()) continue;
        c[f == 0 ? "raw" : "filtered"] = arr;
      }
      cols[col] = c;
    }
    out[e] = cols;
  }
  return out;
}

void write_ensemble_summary(const fs::path& dir, const Study& study, const std::vector<ojson>& member_rows,
                            const std::vector<geometry::Scene>& member_scenes) {
  std::vector<ojson> rows = ensemble_rows(member_rows);
  if (rows.empty()) return;
  sph::io::write_text_atomic(dir / "ensemble.csv", rows_to_csv(rows));
  const ojson by_index = peaks_by_index(dir, member_rows, member_scenes);
  ojson j;
  j["study"] = study.name;
  j["confidence"] = 0.95;
  j["interval"] = "Student t on the completed members: mean +- t(0.975, n-1) sd / sqrt(n)";
  for (auto& r : rows) {
    const std::string name = r["case"].get<std::string>();
    r["peaks_by_index"] = by_index.contains(name) ? by_index[name] : ojson::object();
  }
  j["ensembles"] = rows;
  sph::io::write_text_atomic(dir / "ensemble.json", j.dump(2) + "\n");
}

}  // namespace studies
