#include "studies/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <unsupported/Eigen/FFT>

namespace studies {

double SpectrumEstimate::m0() const {
  if (omega.size() < 2) return 0.0;
  const double dw = omega[1] - omega[0];
  double s = 0.0;
  for (double d : density) s += d;
  return s * dw;
}

double SpectrumEstimate::peak_omega() const {
  if (density.empty()) return 0.0;
  const double top = *std::max_element(density.begin(), density.end());
  double num = 0.0, den = 0.0;
  for (std::size_t j = 0; j < density.size(); ++j)
    if (density[j] >= 0.8 * top) {
      num += omega[j] * density[j];
      den += density[j];
    }
  return num / den;
}

SpectrumEstimate welch(const std::vector<double>& x, double dt, double segment_seconds) {
  if (!(dt > 0)) throw std::invalid_argument(fmt::format("welch: dt = {}: must be > 0", dt));
  std::size_t n = 16;
  while (static_cast<double>(2 * n) * dt <= segment_seconds) n *= 2;
  if (x.size() < n)
    throw std::invalid_argument(fmt::format("welch: the record's {} samples are fewer than one segment of {}", x.size(), n));
  std::vector<double> window(n);
  double power = 0.0;  // sum of w^2: the window's power, divided out
  for (std::size_t k = 0; k < n; ++k) {
    window[k] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n));
    power += window[k] * window[k];
  }
  Eigen::FFT<double> fft;
  std::vector<double> seg(n);
  std::vector<std::complex<double>> spec;
  SpectrumEstimate est;
  const std::size_t bins = n / 2 + 1;
  est.density.assign(bins, 0.0);
  for (std::size_t start = 0; start + n <= x.size(); start += n / 2) {
    double mean = 0.0;
    for (std::size_t k = 0; k < n; ++k) mean += x[start + k];
    mean /= static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) seg[k] = (x[start + k] - mean) * window[k];
    fft.fwd(spec, seg);
    for (std::size_t j = 0; j < bins; ++j) est.density[j] += std::norm(spec[j]);
    ++est.segments;
  }
  // One-sided density per unit angular frequency: |X|^2 dt / (2 pi sum w^2),
  // doubled except at 0 and Nyquist, then averaged over the segments.
  const double scale = dt / (2.0 * std::numbers::pi * power) / est.segments;
  const double dw = 2.0 * std::numbers::pi / (static_cast<double>(n) * dt);
  est.omega.resize(bins);
  for (std::size_t j = 0; j < bins; ++j) {
    const double one_sided = (j == 0 || j + 1 == bins) ? 1.0 : 2.0;
    est.density[j] *= scale * one_sided;
    est.omega[j] = static_cast<double>(j) * dw;
  }
  return est;
}

}  // namespace studies
