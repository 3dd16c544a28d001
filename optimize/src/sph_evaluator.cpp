#include "optimize/sph_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include "studies/peaks.hpp"
#include "studies/scene_record.hpp"

namespace optimize {

namespace {

using nlohmann::json;

// The mean impact peak; for a history with none, its largest value after T/4
// (peak_summary's "largest", never below 0), with `none` set.
double mean_peak(const json& pj, bool filtered, bool& none) {
  const json& src = filtered && pj.contains("filtered") ? pj["filtered"] : pj;
  none = !src.contains("peaks") || src["peaks"].empty();
  if (!none) return src["mean_peak"].get<double>();
  return std::max(0.0, src.value("largest", 0.0));
}

}  // namespace

Parts measure_run(const studies::RunResult& r, const geometry::Scene& scene, const std::string& exc, bool filtered,
                  std::vector<std::string>& notes) {
  Parts parts;
  const double T = studies::excitation_period(scene);
  const studies::PeakSettings ps = studies::peak_settings(scene);
  auto take = [&](const std::string& name, const json& pj) {
    bool none = false;
    double v = mean_peak(pj, filtered, none);
    if (none)
      notes.push_back(fmt::format("{}/{}: no impact peak; its largest value after T/4 ({:.4g}) stands in", exc, name, v));
    parts[exc + "/" + name] = v;
  };
  for (const auto& p : scene.probes) take(p.name, r.summary["probes"][p.name]);
  for (const char* w : {"left", "right", "bottom", "top"}) take(w, r.summary["loads"][w]);
  for (const char* comp : {"fx", "fy"}) {
    double total = 0.0;
    for (const auto& b : scene.baffles) {
      const std::string col = b.name + "_" + comp;
      const auto* v = r.loads.column(col);
      if (!v) continue;
      // A baffle is pushed one way and then the other each period: the peaks
      // of |f| come every half period.
      studies::History h;
      h.t = r.loads.t;
      h.names = {col};
      h.values = {std::vector<double>(v->size())};
      std::transform(v->begin(), v->end(), h.values[0].begin(), [](double x) { return std::abs(x); });
      const json pj = studies::peak_summary(h, col, 0.5 * T, ps);
      bool none = false;
      double m = mean_peak(pj, filtered, none);
      if (none) notes.push_back(fmt::format("{}/{}: no impact peak; its largest value ({:.4g}) stands in", exc, col, m));
      total += m;
    }
    parts[exc + "/baffle_" + comp] = total;
  }
  return parts;
}

SphEvaluator::SphEvaluator(const ScenePlan& plan, bool filtered, std::filesystem::path runs_dir, std::string keep,
                           SceneRunner runner)
    : plan_(plan), filtered_(filtered), runs_dir_(std::move(runs_dir)), keep_(std::move(keep)), runner_(std::move(runner)) {
  if (!runner_) runner_ = [](const geometry::Scene& s, const studies::RunOptions& o) { return studies::run_scene(s, o); };
  if (plan_.fine_dx > 0) {
    // Work ~ particles x steps: dx^-2 particles, end/dt steps (end/dx when the step adapts).
    auto work = [](const geometry::Scene& s) {
      const double dt = s.time.dt > 0 ? s.time.dt : s.time.cfl * s.physics.h_factor * s.dx / s.physics.c0;
      return s.time.end / dt / (s.dx * s.dx);
    };
    const YAML::Node none(YAML::NodeType::Sequence);
    fine_cost_ = work(plan_.scene(none, Fidelity::fine, 0)) / work(plan_.scene(none, Fidelity::search, 0));
  }
}

double SphEvaluator::relative_cost(Fidelity f) const { return f == Fidelity::fine ? fine_cost_ : 1.0; }

const std::vector<geometry::Scene>& SphEvaluator::scenes(const Layout& layout, Fidelity f) {
  const std::string id = std::string(to_string(f)) + "|" + layout.text();
  if (id == cached_for_) return cached_;
  cached_.clear();
  cached_for_.clear();
  for (std::size_t e = 0; e < plan_.excitation_names.size(); ++e) {
    try {
      cached_.push_back(plan_.scene(layout.baffles, f, e));
    } catch (const geometry::SceneError& err) {
      cached_.clear();
      throw InvalidDesign(err.what());
    }
  }
  cached_for_ = id;
  return cached_;
}

std::string SphEvaluator::resolve(const Layout& layout, Fidelity f) {
  const auto& sc = scenes(layout, f);
  std::string joined;
  for (const auto& s : sc) {
    if (!joined.empty()) joined.push_back(',');
    joined.append(studies::scene_hash(s));
  }
  return sc.size() == 1 ? joined : studies::fnv1a_hex(joined);
}

Outcome SphEvaluator::evaluate(const Layout& layout, Fidelity f) {
  const std::vector<geometry::Scene> sc = scenes(layout, f);
  Outcome o;
  for (std::size_t e = 0; e < sc.size(); ++e) {
    const std::string hash = studies::scene_hash(sc[e]);
    o.scene_hashes.push_back(hash);
    studies::RunOptions ro;
    ro.progress = false;
    ro.snapshots = false;
    if (!runs_dir_.empty() && (keep_ == "all" || (keep_ == "fine" && f == Fidelity::fine)))
      ro.out = runs_dir_ / fmt::format("{}_{}", to_string(f), hash);
    ++solver_calls_;
    const studies::RunResult r = runner_(sc[e], ro);
    o.seconds += r.wall_seconds;
    if (r.status != "completed") {
      o.status = "unstable";
      o.reason = fmt::format("excitation {}: {}", plan_.excitation_names[e], r.diagnosis);
      o.parts.clear();
      return o;
    }
    const Parts p = measure_run(r, sc[e], plan_.excitation_names[e], filtered_, o.notes);
    o.parts.insert(p.begin(), p.end());
  }
  return o;
}

}  // namespace optimize
