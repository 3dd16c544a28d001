// Irregular motion from a spectrum: the target spectrum, its band, and the
// seeded synthesis (geometry/sea_state.hpp; docs/scenes.md has the formulas).
#include "geometry/sea_state.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "geometry/scene.hpp"

namespace geometry::sea {

namespace {

constexpr double kPi = std::numbers::pi;

// Tabulation: a grid fine enough that the trapezoidal m0 of a gamma = 7
// JONSWAP peak is exact to 1e-6, wide enough that the far tails hold under
// 1e-6 of it (w^-5 above, exp(-(wp/w)^4) below).
constexpr int kGridPoints = 20000;
constexpr double kGridLo = 0.2, kGridHi = 12.0;  // times the lowest and highest reference frequency

// splitmix64 (Steele, Lea and Flood 2014): a counter-based generator, so a
// draw depends only on (seed, realisation, k, stream), never on the order
// draws are made in, and the same on every platform (std:: distributions are not).
std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// Uniform in [0, 1), 53 bits.
double uniform(std::uint64_t seed, std::uint64_t realisation, std::uint64_t k, std::uint64_t stream) {
  const std::uint64_t z = mix(mix(mix(seed) ^ realisation) ^ (k << 1 | stream));
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

double trapezoid(const std::vector<double>& x, const std::vector<double>& y) {
  double s = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) s += 0.5 * (x[i] - x[i - 1]) * (y[i] + y[i - 1]);
  return s;
}

// A log-spaced grid over [lo, hi].
std::vector<double> grid(double lo, double hi) {
  std::vector<double> w(kGridPoints);
  const double r = std::log(hi / lo) / (kGridPoints - 1);
  for (int i = 0; i < kGridPoints; ++i) w[i] = lo * std::exp(r * i);
  return w;
}

// A JONSWAP spectrum of moment m0 over the grid.
std::vector<double> jonswap(const std::vector<double>& w, double omega_p, double gamma, double m0) {
  std::vector<double> S(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) S[i] = jonswap_shape(w[i], omega_p, gamma);
  const double scale = m0 / trapezoid(w, S);
  for (double& s : S) s *= scale;
  return S;
}

}  // namespace

double jonswap_shape(double omega, double omega_p, double gamma) {
  if (!(omega > 0)) return 0.0;
  constexpr double g = 9.80665;  // cancels in the normalisation; kept so the shape reads as the formula
  const double sigma = omega <= omega_p ? 0.07 : 0.09;
  const double x = (omega - omega_p) / (sigma * omega_p);
  const double r = std::exp(-0.5 * x * x);
  const double q = omega_p / omega;
  return g * g * std::pow(omega, -5.0) * std::exp(-1.25 * q * q * q * q) * std::pow(gamma, r);
}

double roll_rao(double omega, double natural_period, double damping, double g) {
  const double wn = 2.0 * kPi / natural_period;
  const double k = omega * omega / g;  // deep-water wave number: the slope per metre of amplitude
  const double a = wn * wn - omega * omega, b = 2.0 * damping * wn * omega;
  return k * wn * wn / std::sqrt(a * a + b * b);
}

double Spectrum::moment(int n) const {
  std::vector<double> y(omega.size());
  for (std::size_t i = 0; i < omega.size(); ++i) y[i] = std::pow(omega[i], n) * density[i];
  return trapezoid(omega, y);
}

double Spectrum::peak_omega() const {
  if (density.empty()) return 0.0;
  const auto it = std::max_element(density.begin(), density.end());
  return omega[static_cast<std::size_t>(it - density.begin())];
}

Spectrum target_spectrum(const MotionSpec& motion, double g) {
  const IrregularSpec& irr = motion.irregular;
  const double wp = 2.0 * kPi / irr.peak_period;
  Spectrum s;
  if (irr.form == IrregularForm::motion_spectrum) {
    // Significant amplitude = 2 sqrt(m0) (single amplitude; Hs = 4 sqrt(m0) is a height).
    const double a = irr.dof == sph::MotionDof::roll ? irr.significant_amplitude * kPi / 180.0 : irr.significant_amplitude;
    s.omega = grid(kGridLo * wp, kGridHi * wp);
    s.density = jonswap(s.omega, wp, irr.gamma, 0.25 * a * a);
    return s;
  }
  // The sea, then the roll response: S_theta = |H|^2 S_zeta. The grid spans
  // both the wave peak and the roll resonance, which may lie far apart.
  const double wn = 2.0 * kPi / irr.roll_period;
  s.omega = grid(kGridLo * std::min(wp, wn), kGridHi * std::max(wp, wn));
  s.density = jonswap(s.omega, wp, irr.gamma, irr.hs * irr.hs / 16.0);
  for (std::size_t i = 0; i < s.omega.size(); ++i) {
    const double h = roll_rao(s.omega[i], irr.roll_period, irr.damping, g);
    s.density[i] *= h * h;
  }
  return s;
}

Band energy_band(const Spectrum& s, double tail) {
  const std::size_t n = s.omega.size();
  if (n < 2) throw std::invalid_argument("spectrum: need at least 2 samples");
  std::vector<double> cum(n, 0.0);
  for (std::size_t i = 1; i < n; ++i)
    cum[i] = cum[i - 1] + 0.5 * (s.omega[i] - s.omega[i - 1]) * (s.density[i] + s.density[i - 1]);
  const double total = cum.back();
  // Linear interpolation of the cumulative at a level.
  auto at = [&](double level) {
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(cum.begin(), cum.end(), level) - cum.begin());
    if (i == 0) return s.omega.front();
    if (i >= n) return s.omega.back();
    const double f = (level - cum[i - 1]) / (cum[i] - cum[i - 1]);
    return s.omega[i - 1] + f * (s.omega[i] - s.omega[i - 1]);
  };
  return {at(tail * total), at((1.0 - tail) * total)};
}

std::vector<sph::MotionComponent> synthesise(const Spectrum& s, int n, std::uint64_t seed, std::uint64_t realisation) {
  if (n < 1) throw std::invalid_argument("synthesis: need at least 1 component");
  const Band band = energy_band(s);
  const double dw = (band.hi - band.lo) / n;
  std::vector<sph::MotionComponent> parts(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double w = band.lo + (k + uniform(seed, realisation, static_cast<std::uint64_t>(k), 0)) * dw;
    // The density at w, linearly interpolated in the table.
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(s.omega.begin(), s.omega.end(), w) - s.omega.begin());
    const std::size_t j = std::clamp<std::size_t>(i, 1, s.omega.size() - 1);
    const double f = (w - s.omega[j - 1]) / (s.omega[j] - s.omega[j - 1]);
    const double S = std::max(0.0, s.density[j - 1] + f * (s.density[j] - s.density[j - 1]));
    parts[static_cast<std::size_t>(k)] = {std::sqrt(2.0 * S * dw), w,
                                          2.0 * kPi * uniform(seed, realisation, static_cast<std::uint64_t>(k), 1)};
  }
  return parts;
}

std::vector<sph::MotionComponent> realised_components(const MotionSpec& motion, double g, int replica) {
  const IrregularSpec& irr = motion.irregular;
  // Realisation 0 is the unperturbed scene; member k of an ensemble is k + 1.
  const std::uint64_t realisation = replica < 0 ? 0 : static_cast<std::uint64_t>(replica) + 1;
  std::vector<sph::MotionComponent> parts = synthesise(target_spectrum(motion, g), irr.components, irr.seed, realisation);
  const double time_scale = std::sqrt(irr.scale);  // full-scale frequency x sqrt(lambda) = model frequency
  const double length_scale = irr.dof == sph::MotionDof::sway ? irr.scale : 1.0;
  for (sph::MotionComponent& c : parts) {
    c.omega *= time_scale;
    c.amplitude /= length_scale;
  }
  return parts;
}

double model_peak_period(const MotionSpec& motion, double g) {
  const IrregularSpec& irr = motion.irregular;
  const double full = irr.form == IrregularForm::motion_spectrum
                          ? irr.peak_period
                          : 2.0 * kPi / target_spectrum(motion, g).peak_omega();
  return full / std::sqrt(irr.scale);
}

}  // namespace geometry::sea
