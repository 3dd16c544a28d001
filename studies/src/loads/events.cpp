// Impact events of an irregular record: threshold exceedances declustered by
// a minimum separation (studies/events.hpp, docs/peaks.md).
#include "studies/events.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geometry/sea_state.hpp"
#include "studies/linear_roll.hpp"
#include "studies/run.hpp"

namespace studies {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRiseLevel = 0.1;  // the rise time's start: 10 % of the way from the mean to the peak

// Where the straight line between samples a and b crosses level.
double crossing(const std::vector<double>& t, const std::vector<double>& v, std::size_t a, std::size_t b, double level) {
  const double dv = v[b] - v[a];
  if (dv == 0) return t[b];
  return t[a] + (level - v[a]) / dv * (t[b] - t[a]);
}

// A maximal run of samples above the threshold: [first, last].
struct Run {
  std::size_t first = 0, last = 0;
};

}  // namespace

EventRecord impact_events(const std::vector<double>& t, const std::vector<double>& v, const EventOptions& opt) {
  EventRecord rec;
  rec.separation = opt.separation;
  std::size_t k0 = 0;
  while (k0 < t.size() && t[k0] < opt.t_min) ++k0;
  if (t.size() != v.size() || t.size() - k0 < 3) return rec;
  rec.window_start = t[k0];
  rec.duration = t.back() - t[k0];
  const double n = static_cast<double>(t.size() - k0);
  double sum = 0;
  for (std::size_t k = k0; k < t.size(); ++k) sum += v[k];
  rec.mean = sum / n;
  double ss = 0;  // two-pass, as for the replica spread
  for (std::size_t k = k0; k < t.size(); ++k) ss += (v[k] - rec.mean) * (v[k] - rec.mean);
  rec.sd = std::sqrt(ss / (n - 1));
  rec.threshold = rec.mean + opt.threshold_sd * rec.sd;
  const double u = rec.threshold;

  // Exceedance runs with an up-crossing inside the window (not its first sample).
  std::vector<Run> runs;
  for (std::size_t k = k0 + 1; k < t.size(); ++k) {
    if (!(v[k] > u) || v[k - 1] > u) continue;
    Run r{k, k};
    while (r.last + 1 < t.size() && v[r.last + 1] > u) ++r.last;
    runs.push_back(r);
    k = r.last;
  }
  // A run still above the threshold at the record's end is cut mid-impact.
  if (!runs.empty() && runs.back().last + 1 == t.size()) runs.pop_back();

  double previous_peak_t = rec.window_start;
  std::size_t i = 0;
  while (i < runs.size()) {
    // Merge the runs of one cluster: gaps below the threshold shorter than the separation.
    std::size_t j = i;
    while (j + 1 < runs.size()) {
      const double down = crossing(t, v, runs[j].last, runs[j].last + 1, u);
      const double up = crossing(t, v, runs[j + 1].first - 1, runs[j + 1].first, u);
      if (up - down >= opt.separation) break;
      ++j;
    }
    Event e;
    std::size_t kp = runs[i].first;
    for (std::size_t k = runs[i].first; k <= runs[j].last; ++k)
      if (v[k] > v[kp]) kp = k;
    e.peak = {t[kp], v[kp]};
    e.t_start = crossing(t, v, runs[i].first - 1, runs[i].first, u);
    e.t_end = crossing(t, v, runs[j].last, runs[j].last + 1, u);
    const double level = rec.mean + kRiseLevel * (v[kp] - rec.mean);
    e.rise_time = kNaN;
    for (std::size_t k = kp; k > k0 && t[k - 1] >= previous_peak_t; --k)
      if (v[k - 1] <= level) {
        e.rise_time = t[kp] - crossing(t, v, k - 1, k, level);
        break;
      }
    previous_peak_t = t[kp];
    rec.events.push_back(e);
    i = j + 1;
  }
  return rec;
}

const EventRecord* EventSummary::record(bool want_filtered) const {
  if (!measured) return nullptr;
  return want_filtered && filtered ? &*filtered : &raw;
}

double default_event_separation(const geometry::Scene& scene) {
  LinearRollInput in;
  in.length = scene.tank.length;
  in.height = scene.tank.height;
  in.g = scene.physics.g;
  if (scene.fluid.depth) {
    in.depth = *scene.fluid.depth;
  } else {
    // Blocks: the level the same liquid would stand at in the bare tank.
    double area = 0;
    for (const auto& b : scene.fluid.blocks) area += (b[2] - b[0]) * (b[3] - b[1]);
    in.depth = area / scene.tank.length;
  }
  return 0.5 * 2.0 * M_PI / natural_frequency(in, 1);
}

double event_window_start(const geometry::Scene& scene) {
  const double tp = scene.motion.type == geometry::MotionKind::irregular
                        ? geometry::sea::model_peak_period(scene.motion, scene.physics.g)
                        : excitation_period(scene);
  return std::max({scene.peak_from, scene.peak_skip_periods * tp, scene.motion.ramp * tp});
}

EventOptions event_options(const geometry::Scene& scene) {
  EventOptions o;
  o.threshold_sd = scene.event_threshold;
  o.separation = scene.event_separation > 0 ? scene.event_separation : default_event_separation(scene);
  o.t_min = event_window_start(scene);
  return o;
}

EventSummary summarise_events(const std::vector<double>& t, const std::vector<double>& v, const EventOptions& opt,
                              double filter_hz) {
  EventSummary s;
  if (t.size() != v.size() || t.size() < 3) return s;
  s.measured = true;
  s.raw = impact_events(t, v, opt);
  if (filter_hz > 0) {
    const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    s.filter_hz = filter_hz;
    s.filtered = impact_events(t, lowpass(v, dt, filter_hz), opt);
  }
  return s;
}

EventSummary summarise_events(const History& h, const std::string& column, const EventOptions& opt,
                              double filter_hz) {
  const auto* v = h.column(column);
  if (!v) return {};
  return summarise_events(h.t, *v, opt, filter_hz);
}

namespace {

nlohmann::json record_json(const EventRecord& r) {
  nlohmann::json j = {{"threshold", r.threshold},       {"mean", r.mean},         {"sd", r.sd},
                      {"separation", r.separation},     {"window_start", r.window_start},
                      {"duration", r.duration},         {"count", r.events.size()}};
  nlohmann::json ev = nlohmann::json::array();
  for (const Event& e : r.events)
    ev.push_back({{"t", e.peak.t},
                  {"value", e.peak.value},
                  {"t_start", e.t_start},
                  {"t_end", e.t_end},
                  {"rise_time", std::isfinite(e.rise_time) ? nlohmann::json(e.rise_time) : nlohmann::json(nullptr)}});
  j["events"] = ev;
  return j;
}

}  // namespace

nlohmann::json to_json(const EventSummary& s) {
  if (!s.measured) return nullptr;
  nlohmann::json j = record_json(s.raw);
  if (s.filtered) {
    nlohmann::json f = record_json(*s.filtered);
    f["filter_hz"] = s.filter_hz;
    j["filtered"] = f;
  }
  return j;
}

}  // namespace studies
