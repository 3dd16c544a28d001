#pragma once
// Impact events of an irregular record (docs/peaks.md, "Impact events"): the
// peaks an extreme-value fit may treat as independent. A regular run has one
// impact per excitation period (studies/peaks.hpp); an irregular record has
// no period, so its peaks are the maxima of clusters of threshold
// exceedances, declustered by a minimum separation (runs declustering, Coles
// 2001, sec. 5.3.2).
#include <optional>
#include <vector>
#include <nlohmann/json.hpp>

#include "geometry/scene.hpp"
#include "studies/peaks.hpp"

namespace studies {

struct History;

struct EventOptions {
  // The threshold: the record's mean plus this many of its standard
  // deviations, both over the window (measurement.event_threshold).
  double threshold_sd = 1.0;
  // Exceedances separated by less than this time below the threshold belong
  // to one event (s; measurement.event_separation).
  double separation = 0.0;
  double t_min = 0.0;  // the window's start: no sample before it counts
};

struct Event {
  Peak peak;                          // the cluster's largest value (ties: the earliest)
  double t_start = 0.0, t_end = 0.0;  // the threshold's up-crossing and down-crossing around the cluster (interpolated)
  // The time from the last crossing, before the peak, of the 10 % level
  // mean + 0.1 (peak - mean) to the peak; NaN when the record does not fall
  // that low after the previous event's peak (or the window's start).
  double rise_time = 0.0;
};

struct EventRecord {
  double mean = 0.0, sd = 0.0, threshold = 0.0;  // of the record over the window
  double separation = 0.0;
  double window_start = 0.0, duration = 0.0;     // s: the window [window_start, window_start + duration]
  std::vector<Event> events;
};

// The events of v(t) over t >= opt.t_min: every maximal run of samples above
// the threshold is an exceedance; runs whose gap (down-crossing to the next
// up-crossing) is shorter than opt.separation are merged; each merged cluster
// is one event. A cluster must begin and end inside the window (an up-crossing
// after its first sample, a down-crossing before the record's end), so a
// record cut mid-impact does not report a half-risen value, as for peaks.
EventRecord impact_events(const std::vector<double>& t, const std::vector<double>& v, const EventOptions& opt);

// The events of one history, raw and low-pass filtered (docs/peaks.md: the
// same filter as the peaks).
struct EventSummary {
  bool measured = false;
  EventRecord raw;
  std::optional<EventRecord> filtered;
  double filter_hz = 0.0;
  const EventRecord* record(bool want_filtered) const;
};

// The scene's event settings: its measurement keys, the window from
// event_window_start, the separation's default from default_event_separation.
EventOptions event_options(const geometry::Scene& scene);

// Half the tank's first natural sloshing period at its filling (the bare
// tank's linear mode, spec eq. 19): an impact and the run-up falling back
// after it come within it, the next impact on the same wall about a period
// later.
double default_event_separation(const geometry::Scene& scene);

// Where an irregular record's events may start: after the ramp-in, and not
// before measurement.peak_skip_periods peak periods nor measurement.peak_from.
double event_window_start(const geometry::Scene& scene);

EventSummary summarise_events(const std::vector<double>& t, const std::vector<double>& v, const EventOptions& opt,
                              double filter_hz);
EventSummary summarise_events(const History& h, const std::string& column, const EventOptions& opt,
                              double filter_hz);

// As summary.json holds it: {threshold, mean, sd, separation, window_start,
// duration, count, events: [{t, value, t_start, t_end, rise_time | null}],
// filtered: {filter_hz, the same keys}}; null when not measured.
nlohmann::json to_json(const EventSummary& summary);

}  // namespace studies
