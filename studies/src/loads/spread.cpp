// The spread of a value over an ensemble's replicas, and its combination
// with a resolution error (studies/load_stats.hpp, docs/ensembles.md).
#include "studies/load_stats.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>

namespace studies {

double student_t975(int dof) {
  if (dof < 1) throw std::invalid_argument(fmt::format("student_t975: dof = {}: must be >= 1", dof));
  return boost::math::quantile(boost::math::students_t(static_cast<double>(dof)), 0.975);
}

Spread spread(const std::vector<double>& values) {
  Spread s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) {
    s.mean = s.sd = s.ci95 = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n < 2) {
    s.sd = s.ci95 = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double ss = 0;  // two-pass: no cancellation for a tight spread about a large mean
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  s.ci95 = student_t975(s.n - 1) * s.sd / std::sqrt(static_cast<double>(s.n));
  return s;
}

double combined_uncertainty(double resolution_error, double ci95) {
  const double a = std::isfinite(resolution_error) ? resolution_error : 0.0;
  const double b = std::isfinite(ci95) ? ci95 : 0.0;
  return std::hypot(a, b);
}

}  // namespace studies
