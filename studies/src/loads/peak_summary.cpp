// A history's peak statistics: impact peaks and their structure, raw and
// filtered, over the measurement window, and their summary.json form
// (studies/load_stats.hpp, docs/peaks.md).
#include "studies/load_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "studies/run.hpp"

namespace studies {

PeakSettings peak_settings(const geometry::Scene& scene) {
  PeakSettings ps;
  ps.filter_hz = scene.peak_filter_hz;
  ps.min_rise = scene.peak_min_rise;
  ps.skip_periods = scene.peak_skip_periods;
  ps.from = scene.peak_from;
  return ps;
}

double PeakSettings::window_start(double period) const { return std::max(from, skip_periods * period); }

const PeakStats* PeakSummary::stats(bool want_filtered) const {
  if (!measured) return nullptr;
  return want_filtered && filtered ? &*filtered : &raw;
}

namespace {

PeakStats peak_stats(const std::vector<double>& t, const std::vector<double>& series, const PeakOptions& opt,
                     const StructureOptions& so) {
  PeakStats st;
  st.peaks = impact_peaks(t, series, opt);
  st.mean_peak = mean_of(st.peaks);
  st.max_peak = max_of(st.peaks);
  double largest = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= opt.t_min) largest = std::max(largest, series[k]);
  st.largest = std::isfinite(largest) ? largest : 0.0;
  st.impacts = impact_structure(t, series, st.peaks, opt, so);
  double secondary_sum = 0.0;
  for (const Impact& im : st.impacts)
    if (im.is_double) {
      ++st.double_peaks;
      secondary_sum += im.secondary.value;
    }
  st.mean_secondary = st.double_peaks > 0 ? secondary_sum / st.double_peaks : 0.0;
  return st;
}

void put(nlohmann::json& dst, const PeakStats& st) {
  dst["peaks"] = nlohmann::json::array();
  for (const auto& p : st.peaks) dst["peaks"].push_back({{"t", p.t}, {"value", p.value}});
  dst["mean_peak"] = st.mean_peak;
  dst["max_peak"] = st.max_peak;
  dst["largest"] = st.largest;
  nlohmann::json impacts = nlohmann::json::array();
  for (const Impact& im : st.impacts) {
    nlohmann::json e = {{"t", im.peak.t}, {"value", im.peak.value}, {"t_start", im.t_start},
                        {"t_end", im.t_end}, {"double", im.is_double}};
    e["secondary"] = im.is_double ? nlohmann::json{{"t", im.secondary.t}, {"value", im.secondary.value}}
                                  : nlohmann::json(nullptr);
    e["dip"] = im.is_double ? nlohmann::json(im.dip) : nlohmann::json(nullptr);
    impacts.push_back(e);
  }
  dst["impacts"] = impacts;
  dst["double_peaks"] = st.double_peaks;
  dst["mean_secondary"] = st.mean_secondary;
}

}  // namespace

PeakSummary summarise_peaks(const std::vector<double>& t, const std::vector<double>& v, double period,
                            const PeakSettings& ps) {
  PeakSummary s;
  if (period <= 0 || t.size() != v.size()) return s;
  PeakOptions opt;
  opt.period = period;
  opt.t_min = ps.window_start(period);
  opt.min_rise = ps.min_rise;
  s.measured = true;
  s.window_start = opt.t_min;
  s.raw = peak_stats(t, v, opt, ps.structure);
  if (ps.filter_hz > 0 && t.size() > 2) {
    const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    s.filter_hz = ps.filter_hz;
    const std::vector<double> f = lowpass(v, dt, ps.filter_hz);
    s.filtered = peak_stats(t, f, opt, ps.structure);
    s.steady = steady_state(t, f, period);
  } else {
    s.steady = steady_state(t, v, period);
  }
  return s;
}

PeakSummary summarise_peaks(const History& h, const std::string& column, double period, const PeakSettings& ps) {
  const auto* v = h.column(column);
  if (!v) return {};
  return summarise_peaks(h.t, *v, period, ps);
}

nlohmann::json to_json(const PeakSummary& s) {
  nlohmann::json j;
  if (!s.measured) return j;
  put(j, s.raw);
  if (s.filtered) {
    nlohmann::json f;
    f["filter_hz"] = s.filter_hz;
    put(f, *s.filtered);
    j["filtered"] = f;
  }
  j["window_start"] = s.window_start;
  j["steady_state"] = {{"period_max", s.steady.period_max},
                       {"last_periods", SteadyState::kSteadyPeriods},
                       {"change", s.steady.change ? nlohmann::json(*s.steady.change) : nlohmann::json(nullptr)},
                       {"steady", s.steady.steady()},
                       {"of", s.filtered ? "filtered" : "raw"}};
  return j;
}

nlohmann::json peak_summary(const std::vector<double>& t, const std::vector<double>& v, double period,
                            const PeakSettings& ps) {
  return to_json(summarise_peaks(t, v, period, ps));
}

nlohmann::json peak_summary(const History& h, const std::string& column, double period, const PeakSettings& ps) {
  return to_json(summarise_peaks(h, column, period, ps));
}

}  // namespace studies
