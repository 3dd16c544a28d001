#include "studies/stability.hpp"

#include <algorithm>
#include <cmath>
#include <system_error>
#include <fmt/format.h>
#include "geometry/scene.hpp"
#include "sph/csv.hpp"
#include "sph/io.hpp"
#include "studies/convergence.hpp"
#include "studies/run.hpp"
#include "studies/study_file.hpp"

namespace studies {

namespace fs = std::filesystem;
using nlohmann::json;

bool csv_has_nonfinite(const fs::path& csv) {
  std::error_code ec;
  if (!fs::exists(csv, ec)) return false;
  const sph::io::CsvTable table = sph::io::CsvTable::read(csv);
  for (std::size_t col = 0; col < table.width(); ++col)
    for (const double v : table.numbers(col, sph::io::NonFinite::allowed))
      if (!std::isfinite(v)) return true;
  return false;
}

namespace {

bool expected_stopped(const std::string& name) { return name.rfind("too_large_dt", 0) == 0; }

// A case's scene at the study's spacing and end-time cap (when given).
geometry::Scene stability_scene(const Study& study, const std::string& name, const StabilityOptions& opt) {
  std::vector<std::string> over = opt.overrides;
  const geometry::Scene as_given = load_study_case(study, name, over);
  if (opt.dx > 0) {
    // The Courant number of each case is its point, so a fixed step moves with dx.
    const auto extra = overrides_at(as_given, opt.dx, as_given.time.dt <= 0);
    over.insert(over.end(), extra.begin(), extra.end());
  }
  if (opt.end_cap > 0 && as_given.time.end > opt.end_cap) over.push_back(fmt::format("time.end={:.17g}", opt.end_cap));
  return load_study_case(study, name, over);
}

// Whether a finished run kept the invariants every run must keep: mass
// conserved exactly, density in its band, no fluid through a wall.
bool invariants_held(const json& h) {
  const bool mass_ok = h["fluid_mass_initial"].get<double>() == h["fluid_mass_final"].get<double>();
  const double dlo = h["density_min_over_rho0"], dhi = h["density_max_over_rho0"], band = h["density_band"];
  const bool band_ok = dlo >= 1.0 - band && dhi <= 1.0 + band;
  const bool leak_ok = h["max_wall_penetration_dx"].get<double>() <= h["leak_tolerance_dx"].get<double>();
  return mass_ok && band_ok && leak_ok;
}

// One case run into its folder, as a row; passed is cleared when it fails
// the suite (a non-finite value written, a completed run that broke an
// invariant, or a case meant to be stopped that completed).
void run_case(const Study& study, const std::string& name, const StabilityOptions& opt, json& row, bool& passed) {
  const geometry::Scene scene = stability_scene(study, name, opt);
  row["dx"] = scene.dx;
  row["dt"] = scene.time.dt;
  row["c0"] = scene.physics.c0;
  row["end"] = scene.time.end;
  RunOptions ro;
  ro.out = opt.out / name;
  ro.progress = opt.progress;
  std::fprintf(stderr, "stability: %s ...\n", name.c_str());
  const RunResult r = run_scene(scene, ro);
  const json& s = r.summary;
  row["status"] = r.status == RunStatus::completed ? "completed" : "caught";
  if (!r.diagnosis.empty()) row["diagnosis"] = r.diagnosis;
  row["t_reached"] = r.t_end;
  row["steps"] = r.steps;
  row["particles"] = r.particles;
  row["wall_seconds"] = r.wall_seconds;
  row["health"] = s["health"];
  bool nonfinite = false;
  for (const char* f : {"probes.csv", "gauges.csv", "loads.csv"}) nonfinite |= csv_has_nonfinite(ro.out / f);
  row["nonfinite_in_output"] = nonfinite;
  const bool held = invariants_held(s["health"]);
  row["invariants_held"] = held;
  if (nonfinite) passed = false;
  if (r.status == RunStatus::completed && !held) passed = false;
  if (r.status == RunStatus::completed && expected_stopped(name)) {
    row["problem"] = "expected to be refused or caught, but completed";
    passed = false;
  }
}

}  // namespace

json run_stability(const StabilityOptions& opt) {
  const Study study = load_study(opt.study);
  prepare_output_dir(opt.out);
  json rows = json::array();
  bool passed = true;
  for (const auto& name : study.case_names) {
    json row = {{"case", name}};
    try {
      run_case(study, name, opt, row, passed);
    } catch (const geometry::InputError& e) {
      row["status"] = "refused";
      row["diagnosis"] = e.what();
      if (!expected_stopped(name)) passed = false;  // a suite scene that does not load is a broken suite
    }
    rows.push_back(row);
  }
  json table = {{"study", study.name}, {"rows", rows}, {"passed", passed}};
  if (opt.dx > 0) table["dx"] = opt.dx;
  if (opt.end_cap > 0) table["end_cap"] = opt.end_cap;
  sph::io::write_text_atomic(opt.out / "stability.json", table.dump(2) + "\n");
  sph::io::write_text_atomic(opt.out / "stability.md", stability_markdown(table));
  return table;
}

std::string stability_markdown(const json& t) {
  std::string md =
      "| case | dx / m | c0 / m/s | dt / s | result | t reached / s | rho/rho0 min-max | max Courant | deepest wall "
      "penetration / dx | guard moves | mass kept | NaN in output | wall / s | diagnosis |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : t["rows"]) {
    const std::string diag = r.value("diagnosis", std::string());
    if (r["status"] == "refused") {
      md += fmt::format("| {} | | | | refused at load | | | | | | | no | | {} |\n", r["case"].get<std::string>(), diag);
      continue;
    }
    const auto& h = r["health"];
    md += fmt::format(
        "| {} | {:g} | {:g} | {:.3g} | {} | {:.3f} | {:.4f}-{:.4f} | {:.3f} | {:.2f} | {} | {} | {} | {:.1f} | {} |\n",
        r["case"].get<std::string>(), r["dx"].get<double>(), r["c0"].get<double>(), r["dt"].get<double>(),
        r["status"].get<std::string>() == "completed"
            ? (r["invariants_held"].get<bool>() ? "completed, invariants held" : "completed, INVARIANT BROKEN")
            : "caught",
        r["t_reached"].get<double>(), h["density_min_over_rho0"].get<double>(), h["density_max_over_rho0"].get<double>(),
        h["max_courant"].get<double>(), h["max_wall_penetration_dx"].get<double>(), h.value("guarded", 0),
        h["fluid_mass_initial"].get<double>() == h["fluid_mass_final"].get<double>() ? "exactly" : "NO",
        r["nonfinite_in_output"].get<bool>() ? "YES" : "no", r["wall_seconds"].get<double>(),
        r.contains("problem") ? diag + " " + r["problem"].get<std::string>() : diag);
  }
  md += fmt::format("\nSuite {}.\n", t["passed"].get<bool>() ? "passed" : "FAILED");
  return md;
}

}  // namespace studies
