#pragma once
// Design values from impact events (docs/extremes.md): the events of one
// history column over one or more realisations, pooled, a Weibull tail and a
// generalized Pareto tail fitted to them (studies/tail_fit.hpp), and from each
// the most probable maximum (MPM) and the level exceeded with probability p
// in an exposure of D hours, with profile-likelihood 95 % intervals, at full
// scale where the scene states a Froude scale.
#include <optional>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "studies/events.hpp"
#include "studies/load_stats.hpp"
#include "studies/tail_fit.hpp"

namespace studies {

// How a column's values scale from model to full scale under Froude scaling
// with the same liquid: a pressure by lambda, a force per metre of tank
// length by lambda^2; time by sqrt(lambda).
enum class Quantity { pressure, force_per_metre };
const char* to_string(Quantity q);
double full_scale_factor(Quantity q, double lambda);

struct ExtremeSettings {
  double exposure_hours = 3.0;  // full scale
  double probability = 0.1;     // the design level's probability of exceedance in the exposure
  double lambda = 1.0;          // Froude scale of the reported values
  double level = 0.95;          // the intervals' confidence
  // The GPD's threshold rule: the largest gpd_fraction of the pooled events
  // are its excesses, but at least kGpdMinExcesses (all when fewer).
  double gpd_fraction = 0.3;
};
// The scene's settings: measurement.exposure_hours, design_probability, and
// motion.scale of an irregular motion (1 otherwise).
ExtremeSettings extreme_settings(const geometry::Scene& scene);
inline constexpr int kGpdMinExcesses = 20;
inline constexpr int kMinEvents = 10;  // fewer pooled events: no fit, and the reason says so

// One model's design values.
struct DesignValues {
  TailFit fit;                   // at model scale
  double exposure_events = 0.0;  // expected excesses over the fit's threshold in the exposure
  // Full scale. The MPM: the level whose expected number of exceedances in
  // the exposure is one, P(X > x | X > u) = 1 / N (the mode of the
  // maximum of N events to O(1/N)); absent when N < 1. The p-level: P(max
  // of N > x) = p, i.e. P(X > x | X > u) = 1 - (1 - p)^(1/N).
  std::optional<Interval> mpm;
  std::optional<Interval> p_level;
};

// The GPD at one candidate threshold: what the threshold-stability plot shows.
struct StabilityRow {
  double fraction = 0.0;   // of the pooled events kept as excesses
  double threshold = 0.0;  // full scale
  int n = 0;
  double shape = 0.0, modified_scale = 0.0;  // xi, sigma - xi u (full scale): constant above a valid threshold
  std::optional<Interval> mpm;
};

struct ColumnExtremes {
  std::string column;
  Quantity quantity = Quantity::pressure;
  bool filtered = true;
  int realisations = 0;
  double record_hours = 0.0;     // pooled record, full scale
  double threshold = 0.0;        // full scale: the pooled events' threshold (the largest of the realisations')
  std::vector<double> events;    // pooled, full scale, above the threshold, ascending
  double max_observed = 0.0;     // full scale
  std::string reason;            // why there is no fit (too few events); empty otherwise
  std::optional<DesignValues> weibull, gpd;
  std::vector<StabilityRow> stability;
  // Each realisation fitted alone (at least kMinEvents events each): the
  // spread of its MPM beside the pooled interval.
  std::vector<double> member_mpm_weibull, member_mpm_gpd;
  Spread member_weibull, member_gpd;
};

// The extremes of one column from its event records, one per realisation
// (model scale, as EventRecord holds them).
ColumnExtremes column_extremes(const std::string& column, Quantity quantity, bool filtered,
                               const std::vector<EventRecord>& realisations, const ExtremeSettings& settings);

// The design values of one fit for an exposure with `exposure_events`
// expected excesses (the analysis above, exposed for the coverage tests).
DesignValues design_values(const TailFit& fit, const std::vector<double>& excesses, double exposure_events,
                           const ExtremeSettings& settings, double factor);

// An EventRecord read back from its summary.json form (to_json(EventSummary)).
EventRecord event_record_from_json(const nlohmann::json& j);

nlohmann::json to_json(const ColumnExtremes& e);

}  // namespace studies
