// The spread of a value over an ensemble's replicas, and its combination
// with a resolution error (studies/load_stats.hpp, docs/ensembles.md).
#include "studies/load_stats.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <fmt/format.h>

namespace studies {

double student_t975(int dof) {
  if (dof < 1) throw std::invalid_argument(fmt::format("student_t975: dof = {}: must be >= 1", dof));
  // Exact to the digits printed in the standard tables up to 30 degrees of
  // freedom; past that the Cornish-Fisher expansion about the normal
  // quantile, whose error there is below 1e-4.
  static constexpr std::array<double, 30> table = {
      12.706205, 4.302653, 3.182446, 2.776445, 2.570582, 2.446912, 2.364624, 2.306004, 2.262157, 2.228139,
      2.200985,  2.178813, 2.160369, 2.144787, 2.131450, 2.119905, 2.109816, 2.100922, 2.093024, 2.085963,
      2.079614,  2.073873, 2.068658, 2.063899, 2.059539, 2.055529, 2.051831, 2.048407, 2.045230, 2.042272};
  if (dof <= 30) return table[static_cast<std::size_t>(dof - 1)];
  const double z = 1.959963984540054, n = dof;
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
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
