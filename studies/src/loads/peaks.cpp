#include "studies/peaks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace studies {

std::vector<Peak> impact_peaks(const std::vector<double>& t, const std::vector<double>& v, const PeakOptions& opt) {
  if (t.size() != v.size()) throw std::invalid_argument("impact_peaks: t and v differ in length");
  if (!(opt.period > 0)) throw std::invalid_argument("impact_peaks: period must be > 0");
  std::vector<Peak> out;
  const std::size_t n = v.size();
  if (n < 3) return out;
  // Mean and maximum over the candidate part of the record only.
  std::size_t first = 0;
  while (first < n && t[first] < opt.t_min) ++first;
  if (first >= n) return out;
  const double mean = std::accumulate(v.begin() + static_cast<long>(first), v.end(), 0.0) / static_cast<double>(n - first);
  const double vmax = *std::max_element(v.begin() + static_cast<long>(first), v.end());
  const double threshold = mean + opt.min_rise * (vmax - mean);
  const double half = 0.5 * opt.period;
  std::size_t lo = 0, hi = 0;  // window [lo, hi) of samples within +-T/2 of i
  for (std::size_t i = 0; i < n; ++i) {
    while (t[lo] < t[i] - half) ++lo;
    while (hi < n && t[hi] <= t[i] + half) ++hi;
    if (t[i] < opt.t_min || v[i] <= threshold) continue;
    bool is_max = true;
    for (std::size_t k = lo; k < hi && is_max; ++k) {
      if (v[k] > v[i] || (v[k] == v[i] && k < i)) is_max = false;
    }
    if (!is_max) continue;
    bool falls = false;
    for (std::size_t k = i + 1; k < n && !falls; ++k) falls = v[k] < threshold;
    if (!falls) continue;
    out.push_back({t[i], v[i]});
  }
  return out;
}

double record_mean(const std::vector<double>& t, const std::vector<double>& v, const PeakOptions& opt) {
  if (t.size() != v.size()) throw std::invalid_argument("record_mean: t and v differ in length");
  std::size_t first = 0;
  while (first < t.size() && t[first] < opt.t_min) ++first;
  if (first >= t.size()) return 0.0;
  return std::accumulate(v.begin() + static_cast<long>(first), v.end(), 0.0) / static_cast<double>(v.size() - first);
}

std::vector<Impact> impact_structure(const std::vector<double>& t, const std::vector<double>& v,
                                     const std::vector<Peak>& peaks, const PeakOptions& opt,
                                     const StructureOptions& so) {
  if (t.size() != v.size()) throw std::invalid_argument("impact_structure: t and v differ in length");
  if (!(opt.period > 0)) throw std::invalid_argument("impact_structure: period must be > 0");
  std::vector<Impact> out;
  const std::size_t n = v.size();
  if (n < 3 || peaks.empty()) {
    for (const Peak& pk : peaks) out.push_back({pk, pk.t, pk.t, false, {}, 0.0});
    return out;
  }
  const double base = record_mean(t, v, opt);
  const double half = 0.5 * opt.period;
  const double gap = so.min_gap * opt.period;
  auto index_of = [&](double tt) {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), tt) - t.begin());
  };
  for (std::size_t q = 0; q < peaks.size(); ++q) {
    const Peak& pk = peaks[q];
    Impact im;
    im.peak = pk;
    const std::size_t p = std::min(index_of(pk.t), n - 1);
    // One period centred on the peak, shared with a neighbouring impact peak
    // closer than T at the midpoint: each maximum belongs to the nearer impact.
    double t_hi = pk.t + half, t_lo = pk.t - half;
    if (q + 1 < peaks.size()) t_hi = std::min(t_hi, 0.5 * (pk.t + peaks[q + 1].t));
    if (q > 0) t_lo = std::max(t_lo, 0.5 * (pk.t + peaks[q - 1].t));
    const std::size_t hi =
        std::max(p, static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t_hi) - t.begin()) - 1);
    const std::size_t lo = std::min(index_of(t_lo), p);
    im.t_start = t[lo];
    im.t_end = t[hi];
    const double tall = base + so.min_height * (v[p] - base);
    double best = -std::numeric_limits<double>::infinity();
    // Walk outwards from the peak on each side, carrying the lowest value
    // passed, so each candidate is judged by the dip that separates it from
    // the peak. A candidate must be a strict local maximum inside the impact,
    // so the impact's edges (still falling or rising) never count.
    auto scan = [&](long dir) {
      double lowest = v[p];
      for (long k = static_cast<long>(p) + dir; k > static_cast<long>(lo) && k < static_cast<long>(hi); k += dir) {
        const auto u = static_cast<std::size_t>(k);
        const bool local_max = v[u - 1] < v[u] && v[u] >= v[u + 1];
        const bool clear = v[u] - lowest >= so.min_dip * (v[u] - base);
        if (local_max && v[u] >= tall && std::abs(t[u] - pk.t) >= gap && clear) {
          if (v[u] > best || (v[u] == best && t[u] < im.secondary.t)) {
            best = v[u];
            im.is_double = true;
            im.secondary = {t[u], v[u]};
            im.dip = lowest;
          }
        }
        lowest = std::min(lowest, v[u]);
      }
    };
    scan(-1);
    scan(+1);
    out.push_back(im);
  }
  return out;
}

double mean_of(const std::vector<Peak>& p) {
  if (p.empty()) return 0.0;
  double s = 0;
  for (const auto& q : p) s += q.value;
  return s / static_cast<double>(p.size());
}

double max_of(const std::vector<Peak>& p) {
  double m = 0;
  for (const auto& q : p) m = std::max(m, q.value);
  return m;
}

std::vector<double> lowpass(const std::vector<double>& v, double dt, double fc) {
  if (fc <= 0 || v.size() < 3) return v;
  // Bilinear-transform Butterworth, 2nd order.
  const double K = std::tan(M_PI * fc * dt);
  const double norm = 1.0 / (1.0 + std::sqrt(2.0) * K + K * K);
  const double b0 = K * K * norm, b1 = 2 * b0, b2 = b0;
  const double a1 = 2 * (K * K - 1) * norm, a2 = (1 - std::sqrt(2.0) * K + K * K) * norm;
  auto pass = [&](std::vector<double> x) {
    std::vector<double> y(x.size());
    // Start from the steady state of the first sample so there is no start-up transient.
    double x1 = x[0], x2 = x[0], y1 = x[0], y2 = x[0];
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double yi = b0 * x[i] + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1; x1 = x[i]; y2 = y1; y1 = yi;
      y[i] = yi;
    }
    return y;
  };
  std::vector<double> f = pass(v);
  std::reverse(f.begin(), f.end());
  f = pass(f);
  std::reverse(f.begin(), f.end());
  return f;
}

std::vector<double> period_maxima(const std::vector<double>& t, const std::vector<double>& v, double period) {
  std::vector<double> out;
  if (t.empty() || period <= 0) return out;
  const long whole = static_cast<long>(std::floor(t.back() / period + 1e-9));
  out.assign(static_cast<std::size_t>(std::max(0L, whole)), -std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < t.size() && k < v.size(); ++k) {
    const long j = static_cast<long>(std::floor(t[k] / period));
    if (j >= 0 && j < whole) out[static_cast<std::size_t>(j)] = std::max(out[static_cast<std::size_t>(j)], v[k]);
  }
  return out;
}

}  // namespace studies
