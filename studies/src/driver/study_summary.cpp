// A study's summary: one row per case (its scene's facts, its run's facts
// and the peak statistics of every history it wrote), as summary.csv and
// summary.json.
#include "studies/study_runner.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <fmt/format.h>
#include "geometry/layout.hpp"
#include "sph/csv.hpp"
#include "sph/io.hpp"
#include "studies/scene_record.hpp"

namespace studies {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

std::string csv_cell(const ojson& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return fmt::format("{}", v.get<long long>());
  if (v.is_number_unsigned()) return fmt::format("{}", v.get<unsigned long long>());
  // Shortest text that reads back to the same double: two runs with equal
  // results give equal files, and nothing is lost to rounding.
  if (v.is_number_float()) return fmt::format("{}", v.get<double>());
  return sph::io::csv_text(v.is_string() ? v.get<std::string>() : v.dump());
}

std::vector<std::string> columns_of(const std::vector<ojson>& rows) {
  std::vector<std::string> cols;
  std::set<std::string> seen;
  for (const auto& r : rows)
    for (const auto& [k, v] : r.items())
      if (seen.insert(k).second) cols.push_back(k);
  return cols;
}

// The peak statistics columns of one history.
void put_series(ojson& row, const std::string& name, const std::vector<double>& t, const std::vector<double>& v,
                double period, const PeakSettings& ps) {
  const nlohmann::json j = peak_summary(t, v, period, ps);
  auto put = [&](const std::string& prefix, const nlohmann::json& src) {
    const bool has = src.is_object() && src.contains("peaks");
    row[prefix + "_peaks"] = has ? ojson(src["peaks"].size()) : ojson(nullptr);
    row[prefix + "_mean_peak"] = has ? ojson(src["mean_peak"].get<double>()) : ojson(nullptr);
    row[prefix + "_max_peak"] = has ? ojson(src["max_peak"].get<double>()) : ojson(nullptr);
    row[prefix + "_double_peaks"] = has ? ojson(src["double_peaks"].get<int>()) : ojson(nullptr);
    row[prefix + "_largest"] = has && src.contains("largest") ? ojson(src["largest"].get<double>()) : ojson(nullptr);
  };
  put(name, j);
  put(name + "_filtered", j.is_object() && j.contains("filtered") ? j["filtered"] : nlohmann::json());
}

// The run's own facts from its summary.json (s), when it finished.
void put_run_facts(ojson& row, const nlohmann::json& s, bool done, const std::string& status) {
  auto fact = [&](const char* key) -> ojson {
    if (!done || !s.contains(key)) return nullptr;
    return ojson::parse(s[key].dump());
  };
  row["particles"] = fact("particles");
  row["steps"] = fact("steps");
  row["t_end"] = fact("t_end");
  row["wall_seconds"] = fact("wall_seconds");
  // Particles the solid guard moved. A run that completed before the guard
  // existed has no count, and by construction the guard would have moved
  // none in it.
  if (done && s.contains("health") && s["health"].contains("guarded"))
    row["guarded"] = ojson::parse(s["health"]["guarded"].dump());
  else
    row["guarded"] = status == "completed" ? ojson(0) : ojson(nullptr);
}

// What the scene says: motion, filling, excitation period, baffles and their material.
void put_scene_facts(ojson& row, const geometry::Scene& scene, double period) {
  row["motion"] = geometry::to_string(scene.motion.type);
  row["amplitude_deg"] = scene.motion.amplitude_deg;
  row["omega"] = scene.motion.omega;
  row["depth"] = scene.fluid.depth ? ojson(*scene.fluid.depth) : ojson(nullptr);
  row["filling"] = scene.fluid.depth ? ojson(*scene.fluid.depth / scene.tank.height) : ojson(nullptr);
  row["period"] = period;
  row["filter_hz"] = scene.peak_filter_hz;
  std::string types;
  for (const auto& b : scene.baffles) {
    if (!types.empty()) types += '+';
    types += b.type;
  }
  row["baffles"] = types.empty() ? "none" : types;
  const geometry::Material m = geometry::material(scene);
  row["baffle_area"] = m.area;
  row["baffle_length"] = m.length;
}

// The peak statistics of every probe and load history the run wrote.
void put_peak_columns(ojson& row, const geometry::Scene& scene, const fs::path& dir, double period) {
  const PeakSettings ps = peak_settings(scene);
  const History probes = read_history(dir / "probes.csv");
  for (std::size_t k = 0; k < probes.names.size(); ++k)
    put_series(row, probes.names[k], probes.t, probes.values[k], period, ps);
  const History loads = read_history(dir / "loads.csv");
  std::set<std::string> vector_loads;  // baffle components: they push both ways
  for (const auto& b : scene.baffles) {
    vector_loads.insert(b.name + "_fx");
    vector_loads.insert(b.name + "_fy");
  }
  for (std::size_t k = 0; k < loads.names.size(); ++k) {
    const std::string& name = loads.names[k];
    put_series(row, name, loads.t, loads.values[k], period, ps);
    if (vector_loads.count(name)) {
      // The liquid strikes a baffle from both sides in each period; the
      // impact peaks of the negated history are those of the other side.
      std::vector<double> neg(loads.values[k].size());
      std::transform(loads.values[k].begin(), loads.values[k].end(), neg.begin(), [](double x) { return -x; });
      put_series(row, name + "_neg", loads.t, neg, period, ps);
    }
  }
}

}  // namespace

ojson case_row(const std::string& case_name, const geometry::Scene& scene, const fs::path& dir,
               const std::string& status) {
  ojson row;
  row["case"] = case_name;
  row["status"] = status;
  row["scene_hash"] = scene_hash(scene);
  row["dx"] = scene.dx;
  nlohmann::json s;
  const bool done = status == "completed" || status == "unstable";
  if (done) {
    std::ifstream f(dir / "summary.json");
    s = nlohmann::json::parse(f);
  }
  put_run_facts(row, s, done, status);
  const double period = excitation_period(scene);
  put_scene_facts(row, scene, period);
  row["diagnosis"] = done && s.contains("diagnosis") ? s["diagnosis"].get<std::string>() : std::string();
  if (scene.ensemble.perturbed()) {
    // A member "<case>.r<kk>" of <case>'s ensemble (expand_replicas).
    const std::size_t dot = case_name.rfind(".r");
    row["ensemble"] = dot == std::string::npos ? case_name : case_name.substr(0, dot);
    row["replica"] = scene.ensemble.replica;
  }
  if (done) put_peak_columns(row, scene, dir, period);
  return row;
}

std::string rows_to_csv(const std::vector<ojson>& rows) {
  const auto cols = columns_of(rows);
  std::string out;
  for (std::size_t k = 0; k < cols.size(); ++k) {
    if (k) out += ',';
    out += csv_cell(ojson(cols[k]));
  }
  out += '\n';
  for (const auto& r : rows) {
    for (std::size_t k = 0; k < cols.size(); ++k) {
      if (k) out += ',';
      if (r.contains(cols[k])) out += csv_cell(r[cols[k]]);
    }
    out += '\n';
  }
  return out;
}

void write_study_summary(const fs::path& dir, const Study& study, const std::vector<std::string>& overrides,
                         const std::vector<ojson>& rows) {
  sph::io::write_text_atomic(dir / "summary.csv", rows_to_csv(rows));
  ojson j;
  j["study"] = study.name;
  j["file"] = study.file.string();
  j["overrides"] = overrides;
  j["columns"] = columns_of(rows);
  j["cases"] = rows;
  sph::io::write_text_atomic(dir / "summary.json", j.dump(2) + "\n");
}

}  // namespace studies
