#include "optimize/sph_evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <omp.h>
#include <yaml-cpp/yaml.h>
#include <fmt/format.h>
#include "studies/cluster.hpp"
#include "studies/ensemble.hpp"
#include "studies/extremes_report.hpp"
#include "studies/peaks.hpp"
#include "studies/scene_record.hpp"

namespace optimize {

namespace fs = std::filesystem;

namespace {

// The mean impact peak; for a history with none, its largest value after T/4
// (never below 0), with `none` set.
double mean_peak(const studies::PeakSummary* summary, bool filtered, bool& none) {
  const studies::PeakStats* st = summary ? summary->stats(filtered) : nullptr;
  none = !st || st->peaks.empty();
  if (!none) return st->mean_peak;
  return std::max(0.0, st ? st->largest : 0.0);
}

const studies::PeakSummary* find(const std::map<std::string, studies::PeakSummary>& m, const std::string& name) {
  const auto it = m.find(name);
  return it == m.end() ? nullptr : &it->second;
}

// A baffle is pushed one way and then the other each period: the peaks of
// |f| come every half period.
studies::PeakSummary baffle_load_peaks(const studies::History& loads, const std::string& col, double T,
                                       const studies::PeakSettings& ps) {
  const auto* v = loads.column(col);
  if (!v) return {};
  std::vector<double> magnitude(v->size());
  std::transform(v->begin(), v->end(), magnitude.begin(), [](double x) { return std::abs(x); });
  return studies::summarise_peaks(loads.t, magnitude, 0.5 * T, ps);
}

// The runs behind one excitation's scene: its members when it asks for an
// ensemble (docs/ensembles.md), else the scene itself.
std::vector<geometry::Scene> members_of(const geometry::Scene& s) {
  if (s.ensemble.replicas <= 1 || s.ensemble.perturbed()) return {s};
  std::vector<geometry::Scene> m(static_cast<std::size_t>(s.ensemble.replicas), s);
  for (int k = 0; k < s.ensemble.replicas; ++k) m[static_cast<std::size_t>(k)].ensemble.replica = k;
  return m;
}

}  // namespace

double phase_snapshot_time(const geometry::Scene& scene) {
  const double T = studies::excitation_period(scene);
  if (T <= 0) return 0.0;
  const double k = std::floor((scene.time.end - 0.75 * T) / T + 1e-9);
  return k < 0 ? 0.0 : k * T + 0.75 * T;
}

Parts measure_run(const studies::RunResult& r, const geometry::Scene& scene, const std::string& exc, bool filtered,
                  std::vector<std::string>& notes) {
  Parts parts;
  // An irregular sea has no period to count peaks by: each probe and wall
  // load is its extreme-value design load, the GPD most probable maximum of
  // its impact events (docs/extremes.md, summary.json's extremes), and the
  // baffle's own loads are not measured.
  if (scene.motion.type == geometry::MotionKind::irregular) {
    auto design_load = [&](const std::string& name) {
      if (const auto mpm = studies::gpd_mpm(r.summary, name)) return *mpm;
      const nlohmann::json* c = nullptr;
      if (r.summary.contains("extremes") && r.summary["extremes"].is_object() && r.summary["extremes"].contains("columns") &&
          r.summary["extremes"]["columns"].contains(name))
        c = &r.summary["extremes"]["columns"][name];
      const double largest = c && c->is_object() && c->contains("max_observed") && (*c)["max_observed"].is_number()
                                 ? (*c)["max_observed"].get<double>()
                                 : 0.0;
      notes.push_back(fmt::format("{}/{}: no extreme-value fit; its largest value ({:.4g}) stands in", exc, name, largest));
      return largest;
    };
    for (const auto& p : scene.probes) parts[exc + "/" + p.name] = design_load(p.name);
    for (const char* w : {"left", "right", "bottom", "top"}) parts[exc + "/" + w] = design_load(w);
    for (const char* comp : {"fx", "fy"}) parts[exc + "/baffle_" + comp] = 0.0;
    return parts;
  }
  const double T = studies::excitation_period(scene);
  const studies::PeakSettings ps = studies::peak_settings(scene);
  auto take = [&](const std::string& name, const studies::PeakSummary* summary) {
    bool none = false;
    double v = mean_peak(summary, filtered, none);
    if (none)
      notes.push_back(fmt::format("{}/{}: no impact peak; its largest value after T/4 ({:.4g}) stands in", exc, name, v));
    parts[exc + "/" + name] = v;
  };
  for (const auto& p : scene.probes) take(p.name, find(r.probe_peaks, p.name));
  for (const char* w : {"left", "right", "bottom", "top"}) take(w, find(r.load_peaks, w));
  for (const char* comp : {"fx", "fy"}) {
    double total = 0.0;
    for (const auto& b : scene.baffles) {
      const std::string col = b.name + "_" + comp;
      if (!r.loads.column(col)) continue;
      const studies::PeakSummary pk = baffle_load_peaks(r.loads, col, T, ps);
      bool none = false;
      double m = mean_peak(&pk, filtered, none);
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
    auto work = [](const geometry::Scene& s) { return s.time.end / geometry::planned_dt(s) / (s.dx * s.dx); };
    fine_cost_ = work(plan_.scene({}, Fidelity::fine, 0)) / work(plan_.scene({}, Fidelity::search, 0));
  }
}

double SphEvaluator::relative_cost(Fidelity f) const { return f == Fidelity::fine ? fine_cost_ : 1.0; }

std::vector<geometry::Scene> SphEvaluator::scenes(const Layout& layout, Fidelity f) {
  std::lock_guard<std::mutex> g(mu_);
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
  const auto sc = scenes(layout, f);
  std::string joined;
  std::size_t runs = 0;
  for (const auto& s : sc)
    for (const auto& m : members_of(s)) {
      if (!joined.empty()) joined.push_back(',');
      joined.append(studies::scene_hash(m));
      ++runs;
    }
  return runs == 1 ? joined : studies::fnv1a_hex(joined);
}

std::vector<studies::RunResult> SphEvaluator::run_planned(const Layout& layout, Fidelity f,
                                                          const std::vector<PlannedRun>& plan) {
  std::vector<studies::RunResult> out;
  // Under MPI even a single run goes out: the searches of several spaces
  // may be evaluating at once, and each rank runs one scene at a time.
  if (!studies::cluster::farming() || runs_dir_.empty()) {
    for (const PlannedRun& p : plan) {
      ++solver_calls_;
      out.push_back(runner_(p.scene, p.ro));
      if (out.back().status != studies::RunStatus::completed) break;  // the design is unstable: no need for the rest
    }
    return out;
  }
  // Each run into its folder (a run that is not kept into a scratch one,
  // removed once read), then read back: the same doubles as in process.
  const int threads = omp_get_max_threads();
  std::vector<studies::cluster::Job> jobs;
  std::vector<fs::path> dirs;
  std::vector<bool> scratch;
  std::unique_lock<std::mutex> g(mu_);
  for (const PlannedRun& p : plan) {
    YAML::Node doc = plan_.scene_document(layout.baffles, f, p.excitation);
    if (p.scene.ensemble.perturbed()) doc["ensemble"]["replica"] = p.scene.ensemble.replica;
    const bool keep = !p.ro.out.empty();
    dirs.push_back(keep ? p.ro.out : runs_dir_ / ".farm" / fmt::format("{}_{}", to_string(f), p.hash));
    scratch.push_back(!keep);
    jobs.push_back({YAML::Dump(doc), plan_.base_dir.string(), dirs.back().string(), p.hash, threads, p.ro.snapshots,
                    p.ro.snapshot_at});
  }
  g.unlock();
  std::vector<std::size_t> order(plan.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  solver_calls_ += static_cast<int>(plan.size());
  studies::cluster::farm(
      jobs, order, [](std::size_t) { return true; },
      [&](std::size_t k) {
        studies::cluster::JobResult res;
        try {
          omp_set_num_threads(threads);
          studies::RunOptions ro = plan[k].ro;
          ro.out = dirs[k];
          const studies::RunResult r = runner_(plan[k].scene, ro);
          res.status = studies::to_string(r.status);
        } catch (const std::exception& e) {
          res.error = e.what();
        }
        return res;
      },
      [](std::size_t, const studies::cluster::JobResult&) {});
  for (std::size_t k = 0; k < plan.size(); ++k) {
    out.push_back(studies::read_run(dirs[k], plan[k].scene));
    if (scratch[k]) fs::remove_all(dirs[k]);
  }
  std::error_code ec;
  fs::remove(runs_dir_ / ".farm", ec);  // only when empty: another process's scratch runs stay
  return out;
}

Outcome SphEvaluator::evaluate(const Layout& layout, Fidelity f) {
  const std::vector<geometry::Scene> sc = scenes(layout, f);
  // Every run of this evaluation: each excitation's members (one, without
  // an ensemble). They are independent: under MPI they go out together
  // (docs/cluster.md) and are read back from their folders.
  std::vector<PlannedRun> plan;
  for (std::size_t e = 0; e < sc.size(); ++e)
    for (geometry::Scene& m : members_of(sc[e])) {
      PlannedRun p{e, m, studies::scene_hash(m), {}};
      p.ro.progress = false;
      p.ro.snapshots = false;
      if (!runs_dir_.empty() && (keep_ == "all" || (keep_ == "fine" && f == Fidelity::fine))) {
        p.ro.out = runs_dir_ / fmt::format("{}_{}", to_string(f), p.hash);
        if (const double t = phase_snapshot_time(m); t > 0) p.ro.snapshot_at = {t};
      }
      plan.push_back(std::move(p));
    }
  const std::vector<studies::RunResult> results = run_planned(layout, f, plan);
  Outcome o;
  std::map<std::string, std::vector<double>> samples;  // part ("EXCITATION/QUANTITY") -> one value per run
  std::map<int, Parts> by_member;                      // replica -> its parts of every excitation
  for (std::size_t k = 0; k < results.size(); ++k) {
    const PlannedRun& p = plan[k];
    const studies::RunResult& r = results[k];
    o.scene_hashes.push_back(p.hash);
    o.seconds += r.wall_seconds;
    if (r.status != studies::RunStatus::completed) {
      // One unstable member makes the design unstable: its mean would
      // rest on the members that happened to survive.
      o.status = Status::unstable;
      o.reason = !p.scene.ensemble.perturbed()
                     ? fmt::format("excitation {}: {}", plan_.excitation_names[p.excitation], r.diagnosis)
                     : fmt::format("excitation {}, replica {}: {}", plan_.excitation_names[p.excitation],
                                   p.scene.ensemble.replica, r.diagnosis);
      o.parts.clear();
      return o;
    }
    if (r.summary.contains("health") && r.summary["health"].contains("guarded"))
      o.guarded = o.guarded.value_or(0) + r.summary["health"]["guarded"].get<long>();
    std::vector<std::string> notes;
    for (const auto& [q, v] : measure_run(r, p.scene, plan_.excitation_names[p.excitation], filtered_, notes)) {
      samples[q].push_back(v);
      if (p.scene.ensemble.perturbed()) by_member[p.scene.ensemble.replica][q] = v;
    }
    for (auto& n : notes)
      if (std::find(o.notes.begin(), o.notes.end(), n) == o.notes.end()) o.notes.push_back(std::move(n));
  }
  // An ensemble's parts are the replica means; each part's 95 % interval
  // goes beside it as "<part>_ci95" (the objective reads only its terms).
  for (const auto& [q, v] : samples) {
    const studies::Spread s = studies::spread(v);
    o.parts[q] = s.mean;
    if (v.size() > 1) o.parts[q + "_ci95"] = s.ci95;
  }
  for (auto& [k, parts] : by_member) o.member_parts.push_back(std::move(parts));
  return o;
}

}  // namespace optimize
