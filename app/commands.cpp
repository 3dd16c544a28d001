#include "commands.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>
#include "geometry/build.hpp"
#include "geometry/scene.hpp"
#include "sph/csv.hpp"
#include "sph/solver.hpp"
#include "studies/peaks.hpp"
#include "studies/plot.hpp"
#include "studies/run.hpp"
#include "studies/study_file.hpp"
#include "studies/study_runner.hpp"

namespace fs = std::filesystem;

namespace slosh {

std::string source_root() {
  if (const char* r = std::getenv("SLOSH_ROOT")) return r;
#ifdef SLOSH_SOURCE_DIR
  return SLOSH_SOURCE_DIR;
#else
  return ".";
#endif
}

geometry::Scene load_scene_or_case(const std::string& file, const std::string& case_name, const std::vector<std::string>& overrides) {
  if (studies::is_study_file(file)) {
    const studies::Study study = studies::load_study(file);
    if (case_name.empty())
      throw std::runtime_error(fmt::format("{} is a study file (study {}): give --case NAME (cases: {})", file,
                                           study.name, fmt::join(study.case_names, ", ")));
    return studies::load_study_case(study, case_name, overrides);
  }
  if (!case_name.empty())
    throw std::runtime_error(fmt::format("--case {}: {} is a scene file, not a study file (a study has the top-level "
                                         "keys study, base and cases)",
                                         case_name, file));
  return geometry::load_scene(file, overrides);
}

SceneDocument scene_document_or_case(const std::string& file, const std::string& case_name,
                                     const std::vector<std::string>& overrides) {
  YAML::Node doc;
  if (studies::is_study_file(file)) {
    doc = studies::case_document(studies::load_study(file), case_name);
    geometry::apply_overrides(doc, overrides);
  } else {
    doc = geometry::load_scene_document(file, overrides);
  }
  return {YAML::Dump(doc), std::filesystem::absolute(file).parent_path().string()};
}

namespace {

void print_peaks(const studies::RunResult& r) {
  for (const auto& [name, pj] : r.summary["probes"].items()) {
    if (!pj.contains("peaks")) continue;
    std::string vals;
    if (pj["peaks"].empty()) {
      // A mean of 0 read as a measured zero load; a short or calm run has no impacts.
      std::printf("  %s: no impact peaks (docs/peaks.md)\n", name.c_str());
      continue;
    }
    for (const auto& p : pj["peaks"]) vals += fmt::format(" {:.0f}", p["value"].get<double>());
    std::printf("  %s peaks [Pa]:%s   mean %.0f\n", name.c_str(), vals.c_str(), pj["mean_peak"].get<double>());
  }
}

}  // namespace

std::vector<std::string> with_replicas(std::vector<std::string> overrides, int replicas) {
  if (replicas > 0) overrides.push_back(fmt::format("ensemble.replicas={}", replicas));
  return overrides;
}

namespace {

// A scene's ensemble: its members run as the cases of a one-case study into
// the folder (resumable, each member cached), then each probe's replica mean
// and 95 % interval printed from ensemble.json.
int run_ensemble(const RunArgs& a, const geometry::Scene& scene, const std::vector<std::string>& overrides) {
  const studies::Study st =
      studies::is_study_file(a.scene) ? studies::load_study(a.scene) : studies::scene_as_study(a.scene, scene.name);
  studies::StudyRunOptions opt;
  opt.out = a.out;
  opt.cases = {a.case_name.empty() ? scene.name : a.case_name};
  opt.overrides = overrides;
  opt.progress = !a.no_progress;
  const studies::StudyRunResult r = studies::run_cases(st, opt);
  std::printf("%s: ensemble of %d: %d ran, %d skipped, %d busy, %d unstable; %s\n", scene.name.c_str(),
              scene.ensemble.replicas, r.ran, r.skipped, r.busy, r.unstable, (fs::path(a.out) / "ensemble.csv").c_str());
  std::ifstream f(fs::path(a.out) / "ensemble.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  for (const auto& e : j["ensembles"]) {
    for (const auto& [col, both] : e["peaks_by_index"].items()) {
      const bool filtered = both.contains("filtered");
      const auto& list = filtered ? both["filtered"] : both["raw"];
      if (list.empty()) continue;
      std::string cells;
      for (const auto& p : list) {
        if (p["mean"].is_null()) continue;
        cells += p["ci95"].is_null() ? fmt::format(" {:.0f}", p["mean"].get<double>())
                                     : fmt::format(" {:.0f}±{:.0f}", p["mean"].get<double>(), p["ci95"].get<double>());
      }
      const std::string key = col + (filtered ? "_filtered" : "") + "_mean_peak";
      std::string mean;
      if (e.contains(key) && e[key].is_number())
        mean = e[key + "_ci95"].is_number()
                   ? fmt::format("   mean {:.0f} ± {:.0f} (n = {})", e[key].get<double>(), e[key + "_ci95"].get<double>(),
                                 e[key + "_n"].get<int>())
                   : fmt::format("   mean {:.0f} (n = {})", e[key].get<double>(), e[key + "_n"].get<int>());
      std::printf("  %s %speaks [Pa], replica mean ± 95%%:%s%s\n", col.c_str(), filtered ? "filtered " : "",
                  cells.c_str(), mean.c_str());
    }
  }
  if (r.busy) return 4;
  return r.unstable ? 3 : 0;
}

}  // namespace

int cmd_run(const RunArgs& a) {
  const std::vector<std::string> overrides = with_replicas(a.overrides, a.replicas);
  const geometry::Scene scene = load_scene_or_case(a.scene, a.case_name, overrides);
  if (scene.ensemble.replicas > 1 && !scene.ensemble.perturbed()) return run_ensemble(a, scene, overrides);
  studies::RunOptions opt;
  opt.out = a.out;
  opt.progress = !a.no_progress;
  const studies::RunResult r = studies::run_scene(scene, opt);
  std::printf("%s: %s, %zu particles, %ld steps to t = %.4g s in %.1f s (%.3g particle-steps/s, %d threads)\n",
              scene.name.c_str(), studies::to_string(r.status), r.particles, r.steps, r.t_end, r.wall_seconds,
              r.particle_steps_per_second, r.threads);
  print_peaks(r);
  if (r.status != studies::RunStatus::completed) {
    std::fprintf(stderr, "slosh: run stopped: %s\n", r.diagnosis.c_str());
    return 3;
  }
  return 0;
}

namespace {

// The run of the validation scene: its summary.json reused with --reuse, or
// the scene run into out.
nlohmann::json validation_run(const ValidateArgs& a, const geometry::Scene& scene, const fs::path& out) {
  nlohmann::json summary;
  if (a.reuse && fs::exists(out / "summary.json")) {
    std::ifstream f(out / "summary.json");
    summary = nlohmann::json::parse(f);
    std::printf("reusing %s\n", (out / "summary.json").c_str());
  } else {
    studies::RunOptions opt;
    opt.out = out;
    summary = studies::run_scene(scene, opt).summary;
  }
  return summary;
}

// The side-by-side table of P1's filtered impact peaks against the
// experiment's and the paper's SPH.
void print_validation(const nlohmann::json& pj, const nlohmann::json& pf, const std::vector<double>& experiment) {
  // The paper's own SPH peaks (Table 1), for the side-by-side print.
  static const double paper_sph[] = {3118.88, 3197.19, 3371.71, 3197.32};
  // One peak's columns: value, error against the experiment, time; "-" when there is no such peak.
  struct PeakCells {
    std::string value = "-", error = "-", time = "-";
  };
  auto cells = [](const nlohmann::json& src, std::size_t k, double e) {
    PeakCells c;
    if (src.contains("peaks") && k < src["peaks"].size()) {
      const double v = src["peaks"][k]["value"];
      c.value = fmt::format("{:.1f}", v);
      c.error = fmt::format("{:+.2f}%", 100.0 * (v - e) / e);
      c.time = fmt::format("{:.3f}", src["peaks"][k]["t"].get<double>());
    }
    return c;
  };
  std::printf("Case 1 (20%% filling, 10 deg, 2.79 rad/s), P1 impact peaks, low-pass %g Hz (docs/peaks.md)\n",
              pf.contains("filter_hz") ? pf["filter_hz"].get<double>() : 0.0);
  std::printf("%-5s %13s %13s %9s | %10s %9s %7s\n", "peak", "experiment/Pa", "paper SPH/Pa", "paper err", "Slosh",
              "err", "t/s");
  for (std::size_t k = 0; k < experiment.size(); ++k) {
    const double e = experiment[k];
    const double ps = k < 4 ? paper_sph[k] : 0.0;
    const PeakCells filtered = cells(pf, k, e);
    std::printf("%-5zu %13.2f %13.2f %8.2f%% | %10s %9s %7s\n", k + 1, e, ps, 100.0 * (ps - e) / e,
                filtered.value.c_str(), filtered.error.c_str(), filtered.time.c_str());
  }
  // The unfiltered history's peaks are the weakly compressible model's
  // water-hammer spikes: not what a transducer reads, and not always one per
  // impact, so they stay out of the comparison.
  std::string raw;
  for (const auto& p : pj.value("peaks", nlohmann::json::array())) raw += fmt::format(" {:.0f}", p["value"].get<double>());
  std::printf("unfiltered P1 peaks [Pa]:%s (pressure spikes of the compressible model, not comparable with the sensor)\n",
              raw.empty() ? " none" : raw.c_str());
}

// Raw and filtered P1 histories, and the experiment's peaks drawn at the
// times of ours (the experiment's times are not published).
void plot_validation(const std::string& plot, const fs::path& out, const nlohmann::json& pf,
                     const std::vector<double>& experiment, const geometry::Scene& scene) {
  const fs::path csv = out / "p1_history.csv";
  {
    const sph::io::CsvTable probes = sph::io::CsvTable::read(out / "probes.csv");
    const std::vector<double> t = probes.numbers("t"), p = probes.numbers("P1");
    const double dt = t.size() > 1 ? (t.back() - t.front()) / static_cast<double>(t.size() - 1) : 1.0;
    const double fc = pf.contains("filter_hz") ? pf["filter_hz"].get<double>() : 0.0;
    const std::vector<double> f = studies::lowpass(p, dt, fc);
    std::ofstream o(csv);
    o << "t,raw,filtered\n";
    for (std::size_t i = 0; i < t.size(); ++i) o << fmt::format("{},{},{}\n", t[i], p[i], f[i]);
  }
  const fs::path ref_csv = out / "p1_experiment_peaks.csv";
  {
    std::ofstream o(ref_csv);
    o << "t,experiment\n";
    for (std::size_t k = 0; k < experiment.size() && pf.contains("peaks") && k < pf["peaks"].size(); ++k)
      o << fmt::format("{},{}\n", pf["peaks"][k]["t"].get<double>(), experiment[k]);
  }
  studies::PlotSpec spec;
  spec.title = "Case 1: pressure at P1 (20% filling, 10 deg, 2.79 rad/s, dx = 0.006 m)";
  spec.xlabel = "t [s]";
  spec.ylabel = "p [Pa]";
  spec.series.push_back({csv.string(), 1, 2, "Slosh, raw", "lines lc rgb '#b0b0b0'"});
  spec.series.push_back({csv.string(), 1, 3, fmt::format("Slosh, low-pass {:g} Hz", pf.value("filter_hz", 0.0)),
                         "lines lw 2 lc rgb '#1f5fbf'"});
  spec.series.push_back({ref_csv.string(), 1, 2, "experiment peak values (at our peak times)",
                         "points pt 7 ps 1.5 lc rgb '#d62728'"});
  spec.extra.push_back("set yrange [0:6000]");
  spec.extra.push_back(fmt::format("set xrange [0:{}]", scene.time.end));
  studies::plot_png(spec, plot);
  std::printf("plot: %s\n", plot.c_str());
}

}  // namespace

int cmd_validate(const ValidateArgs& a) {
  const std::string file = a.scene.empty() ? source_root() + "/studies/paper/case01.yaml" : a.scene;
  const geometry::Scene scene = geometry::load_scene(file, a.overrides);
  const fs::path out = a.out;
  nlohmann::json summary = validation_run(a, scene, out);
  const auto ref = scene.reference.find("P1");
  if (ref == scene.reference.end()) throw std::runtime_error("validate: the scene has no reference peaks for P1");
  const auto& pj = summary["probes"]["P1"];
  const nlohmann::json none = nlohmann::json::object();
  const auto& pf = pj.contains("filtered") ? pj["filtered"] : none;
  print_validation(pj, pf, ref->second.peaks);
  std::printf("particles %d, steps %ld, wall time %.1f s, %.3g particle-steps/s, status %s\n",
              summary["particles"].get<int>(), summary["steps"].get<long>(), summary["wall_seconds"].get<double>(),
              summary["particle_steps_per_second"].get<double>(), summary["status"].get<std::string>().c_str());
  if (!a.plot.empty()) plot_validation(a.plot, out, pf, ref->second.peaks, scene);
  return 0;
}

}  // namespace slosh
