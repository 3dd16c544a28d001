// Whether a record has reached a periodic state (studies/load_stats.hpp,
// docs/peaks.md): the per-period maxima and their change over the last periods.
#include "studies/load_stats.hpp"

#include <cmath>
#include <limits>

namespace studies {

SteadyState steady_state(const std::vector<double>& t, const std::vector<double>& v, double period) {
  SteadyState st;
  if (!(period > 0) || t.empty() || t.size() != v.size()) return st;
  st.period_max = period_maxima(t, v, period);
  const std::size_t whole = st.period_max.size();
  const int n = SteadyState::kSteadyPeriods;
  if (whole < static_cast<std::size_t>(n)) return st;
  double mean = 0.0, change = 0.0;
  for (std::size_t k = whole - n; k < whole; ++k) mean += st.period_max[k] / n;
  for (std::size_t k = whole - n + 1; k < whole; ++k)
    change = std::max(change, std::abs(st.period_max[k] - st.period_max[k - 1]));
  st.change = std::abs(mean) > 0 ? change / std::abs(mean) : (change > 0 ? std::numeric_limits<double>::infinity() : 0.0);
  return st;
}

}  // namespace studies
