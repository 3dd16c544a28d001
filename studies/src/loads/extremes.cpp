// Design values from pooled impact events (studies/extremes.hpp,
// docs/extremes.md).
#include "studies/extremes.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <fmt/format.h>

namespace studies {

const char* to_string(Quantity q) { return q == Quantity::pressure ? "pressure" : "force_per_metre"; }

double full_scale_factor(Quantity q, double lambda) { return q == Quantity::pressure ? lambda : lambda * lambda; }

ExtremeSettings extreme_settings(const geometry::Scene& scene) {
  ExtremeSettings s;
  s.exposure_hours = scene.exposure_hours;
  s.probability = scene.design_probability;
  if (scene.motion.type == geometry::MotionKind::irregular) s.lambda = scene.motion.irregular.scale;
  return s;
}

namespace {

// An interval carried to full scale.
Interval scaled(Interval iv, double factor) {
  iv.value *= factor;
  iv.lo *= factor;
  iv.hi *= factor;  // +inf stays +inf
  return iv;
}

std::vector<double> excesses_over(const std::vector<double>& sorted, double u) {
  std::vector<double> y;
  for (double v : sorted)
    if (v > u) y.push_back(v - u);
  return y;
}

// The GPD threshold that keeps the largest `keep` of sorted (ascending)
// values as excesses: the next value below them.
double threshold_keeping(const std::vector<double>& sorted, std::size_t keep, double floor) {
  if (keep >= sorted.size()) return floor;
  return sorted[sorted.size() - keep - 1];
}

std::size_t gpd_keep(std::size_t n, double fraction) {
  const auto k = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(n)));
  return std::min(n, std::max<std::size_t>(k, kGpdMinExcesses));
}

nlohmann::json interval_json(const std::optional<Interval>& iv) {
  if (!iv) return nullptr;
  return {{"value", iv->value},
          {"lo", iv->lo},
          {"hi", std::isfinite(iv->hi) ? nlohmann::json(iv->hi) : nlohmann::json("unbounded")},
          {"level", iv->level}};
}

}  // namespace

DesignValues design_values(const TailFit& fit, const std::vector<double>& y, double exposure_events,
                           const ExtremeSettings& s, double factor) {
  DesignValues d;
  d.fit = fit;
  d.exposure_events = exposure_events;
  if (!fit.ok || !(exposure_events > 0)) return d;
  if (exposure_events >= 1) d.mpm = scaled(quantile_interval(fit, y, 1.0 / exposure_events, s.level), factor);
  const double pe = -std::expm1(std::log1p(-s.probability) / exposure_events);
  if (pe <= 1) d.p_level = scaled(quantile_interval(fit, y, std::min(pe, 1.0), s.level), factor);
  return d;
}

namespace {

// A realisation's event peaks above u, ascending: what the pooled fit and
// each realisation's own fit both start from.
std::vector<double> peaks_above(const EventRecord& r, double u) {
  std::vector<double> v;
  for (const Event& ev : r.events)
    if (ev.peak.value > u) v.push_back(ev.peak.value);
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

ColumnExtremes column_extremes(const std::string& column, Quantity quantity, bool filtered,
                               const std::vector<EventRecord>& recs, const ExtremeSettings& s) {
  ColumnExtremes e;
  e.column = column;
  e.quantity = quantity;
  e.filtered = filtered;
  e.realisations = static_cast<int>(recs.size());
  const double factor = full_scale_factor(quantity, s.lambda);
  const double time_factor = std::sqrt(s.lambda);  // model s -> full-scale s
  double u = -INFINITY, model_seconds = 0;
  for (const EventRecord& r : recs) {
    u = std::max(u, r.threshold);
    model_seconds += r.duration;
  }
  e.record_hours = model_seconds * time_factor / 3600.0;
  if (recs.empty()) {
    e.reason = "no realisation";
    return e;
  }
  std::vector<double> pooled;
  for (const EventRecord& r : recs) {
    const std::vector<double> own = peaks_above(r, u);
    pooled.insert(pooled.end(), own.begin(), own.end());
  }
  std::sort(pooled.begin(), pooled.end());
  e.threshold = u * factor;
  for (double v : pooled) e.events.push_back(v * factor);
  e.max_observed = pooled.empty() ? 0.0 : pooled.back() * factor;
  if (static_cast<int>(pooled.size()) < kMinEvents) {
    e.reason = fmt::format("{} events above the threshold: at least {} are needed for a tail fit", pooled.size(),
                           kMinEvents);
    return e;
  }
  const double hours = e.record_hours;
  // Expected excesses of a threshold in the exposure: their observed rate,
  // carried to the exposure (the rate is taken as known; docs/extremes.md).
  auto exposure_events = [&](std::size_t n) { return static_cast<double>(n) / hours * s.exposure_hours; };

  const std::vector<double> yw = excesses_over(pooled, u);
  e.weibull = design_values(fit_tail(TailModel::weibull, yw, u), yw, exposure_events(yw.size()), s, factor);
  const double u2 = threshold_keeping(pooled, gpd_keep(pooled.size(), s.gpd_fraction), u);
  const std::vector<double> yg = excesses_over(pooled, u2);
  if (yg.size() >= 5) e.gpd = design_values(fit_tail(TailModel::gpd, yg, u2), yg, exposure_events(yg.size()), s, factor);

  for (double fraction : {1.0, 0.8, 0.6, 0.5, 0.4, 0.3, 0.2, 0.15, 0.1}) {
    const auto keep = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(pooled.size())));
    if (keep < static_cast<std::size_t>(kMinEvents)) break;
    const double ut = threshold_keeping(pooled, keep, u);
    const std::vector<double> y = excesses_over(pooled, ut);
    if (y.size() < 5) continue;
    const TailFit f = fit_tail(TailModel::gpd, y, ut);
    StabilityRow row;
    row.fraction = fraction;
    row.threshold = ut * factor;
    row.n = static_cast<int>(y.size());
    row.shape = f.shape;
    row.modified_scale = (f.scale - f.shape * ut) * factor;
    row.mpm = design_values(f, y, exposure_events(y.size()), s, factor).mpm;
    e.stability.push_back(row);
  }

  // Each realisation alone, at the pooled threshold (its own GPD threshold by the same rule).
  if (recs.size() > 1)
    for (const EventRecord& r : recs) {
      const std::vector<double> own = peaks_above(r, u);
      if (static_cast<int>(own.size()) < kMinEvents) continue;
      const double h = r.duration * time_factor / 3600.0;
      auto n_exp = [&](std::size_t n) { return static_cast<double>(n) / h * s.exposure_hours; };
      const std::vector<double> y1 = excesses_over(own, u);
      const TailFit fw = fit_tail(TailModel::weibull, y1, u);
      if (n_exp(y1.size()) >= 1) e.member_mpm_weibull.push_back(tail_quantile(fw, 1.0 / n_exp(y1.size())) * factor);
      const double ur = threshold_keeping(own, gpd_keep(own.size(), s.gpd_fraction), u);
      const std::vector<double> y2 = excesses_over(own, ur);
      if (y2.size() < 5) continue;
      const TailFit fg = fit_tail(TailModel::gpd, y2, ur);
      if (n_exp(y2.size()) >= 1) e.member_mpm_gpd.push_back(tail_quantile(fg, 1.0 / n_exp(y2.size())) * factor);
    }
  e.member_weibull = spread(e.member_mpm_weibull);
  e.member_gpd = spread(e.member_mpm_gpd);
  return e;
}

EventRecord event_record_from_json(const nlohmann::json& j) {
  EventRecord r;
  r.threshold = j.at("threshold").get<double>();
  r.mean = j.at("mean").get<double>();
  r.sd = j.at("sd").get<double>();
  r.separation = j.at("separation").get<double>();
  r.window_start = j.at("window_start").get<double>();
  r.duration = j.at("duration").get<double>();
  for (const auto& ev : j.at("events")) {
    Event e;
    e.peak = {ev.at("t").get<double>(), ev.at("value").get<double>()};
    e.t_start = ev.at("t_start").get<double>();
    e.t_end = ev.at("t_end").get<double>();
    e.rise_time = ev.at("rise_time").is_number() ? ev["rise_time"].get<double>() : NAN;
    r.events.push_back(e);
  }
  return r;
}

nlohmann::json to_json(const ColumnExtremes& e) {
  nlohmann::json j = {{"column", e.column},
                      {"quantity", to_string(e.quantity)},
                      {"of", e.filtered ? "filtered" : "raw"},
                      {"realisations", e.realisations},
                      {"record_hours", e.record_hours},
                      {"threshold", e.threshold},
                      {"events", e.events.size()},
                      {"max_observed", e.max_observed}};
  if (!e.reason.empty()) j["reason"] = e.reason;
  auto model = [&](const std::optional<DesignValues>& d) -> nlohmann::json {
    if (!d) return nullptr;
    // The fit's own parameters are at model scale; every level is at full scale.
    return {{"fit_at_model_scale", {{"threshold", d->fit.threshold}, {"shape", d->fit.shape}, {"scale", d->fit.scale}}},
            {"excesses", d->fit.n},
            {"loglik", d->fit.loglik},
            {"exposure_events", d->exposure_events},
            {"mpm", interval_json(d->mpm)},
            {"p_level", interval_json(d->p_level)}};
  };
  j["weibull"] = model(e.weibull);
  j["gpd"] = model(e.gpd);
  nlohmann::json st = nlohmann::json::array();
  for (const StabilityRow& r : e.stability)
    st.push_back({{"fraction", r.fraction},
                  {"threshold", r.threshold},
                  {"excesses", r.n},
                  {"shape", r.shape},
                  {"modified_scale", r.modified_scale},
                  {"mpm", interval_json(r.mpm)}});
  j["threshold_stability"] = st;
  auto member = [](const std::vector<double>& v, const Spread& sp) -> nlohmann::json {
    return {{"mpm", v},
            {"n", sp.n},
            {"mean", std::isfinite(sp.mean) ? nlohmann::json(sp.mean) : nlohmann::json(nullptr)},
            {"sd", std::isfinite(sp.sd) ? nlohmann::json(sp.sd) : nlohmann::json(nullptr)}};
  };
  j["realisation_spread"] = {{"weibull", member(e.member_mpm_weibull, e.member_weibull)},
                             {"gpd", member(e.member_mpm_gpd, e.member_gpd)}};
  return j;
}

}  // namespace studies
