#include "studies/linear_roll.hpp"
#include "studies/peaks.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <fmt/format.h>

namespace studies {

LinearRollResult linear_roll(const LinearRollInput& in, std::vector<LinearRollProbe> probes) {
  const double L = in.length, D = in.depth, g = in.g, rho = in.rho;
  if (!(L > 0)) throw std::invalid_argument(fmt::format("tank.length = {}: must be > 0", L));
  if (!(D > 0 && D < in.height))
    throw std::invalid_argument(fmt::format("fluid.depth = {}: must lie in (0, tank.height = {})", D, in.height));
  if (!(in.omega > 0)) throw std::invalid_argument(fmt::format("motion.omega = {}: must be > 0", in.omega));
  if (in.modes < 1) throw std::invalid_argument(fmt::format("modes = {}: must be >= 1", in.modes));
  if (!(in.damping >= 0 && in.damping < 1))
    throw std::invalid_argument(fmt::format("damping = {}: must be in [0, 1)", in.damping));
  const double th0 = in.theta0_deg * std::numbers::pi / 180.0, ph = in.phase_deg * std::numbers::pi / 180.0;
  const double w = in.omega;
  const double xc = in.centre_x - L / 2, zc = in.centre_y - D;  // centred coordinates
  const int N = in.modes;

  // Psi = -(x - xc)(z - zc) + Gs, Gs = A0 + B0 z + sum_n cos(k_n (x + L/2)) (A_n cosh k_n z + B_n sinh k_n z)
  // with Gs(x, 0) = -zc (x - xc) and Gs_z(x, -D) = 2 (x - xc). The cosine
  // coefficients of x on [-L/2, L/2] are -4 L / (n pi)^2 for odd n, 0 for even.
  std::vector<double> k(N), A(N), B(N), C(N), sig2(N);
  for (int n = 1; n <= N; ++n) {
    const double kn = n * std::numbers::pi / L;
    const double cn = n % 2 ? -4.0 * L / (n * n * std::numbers::pi * std::numbers::pi) : 0.0;
    k[n - 1] = kn;
    A[n - 1] = -zc * cn;
    B[n - 1] = (2.0 * cn / kn + A[n - 1] * std::sinh(kn * D)) / std::cosh(kn * D);
    C[n - 1] = -cn + kn * B[n - 1];  // (2/L) int Psi_z(x, 0) cos(k_n (x + L/2)) dx
    sig2[n - 1] = g * kn * std::tanh(kn * D);
  }
  const double A0 = zc * xc, B0 = -2.0 * xc;

  struct At { double Psi, x0, z0; std::vector<double> psi; };
  std::vector<At> at;
  for (auto& p : probes) {
    const double x0 = p.x - L / 2, z0 = p.y - D;
    if (!(p.x >= 0 && p.x <= L && p.y >= 0 && p.y <= D))
      throw std::invalid_argument(fmt::format(
          "probe {} at ({}, {}): linear theory needs it inside the liquid at rest, 0 <= x <= {}, 0 <= y <= {}",
          p.name, p.x, p.y, L, D));
    At a{-(x0 - xc) * (z0 - zc) + A0 + B0 * z0, x0, z0, std::vector<double>(N)};
    for (int n = 0; n < N; ++n) {
      const double cx = std::cos(k[n] * (x0 + L / 2));
      a.Psi += cx * (A[n] * std::cosh(k[n] * z0) + B[n] * std::sinh(k[n] * z0));
      a.psi[n] = std::cosh(k[n] * (z0 + D)) / std::cosh(k[n] * D) * cx;
    }
    at.push_back(std::move(a));
    // Hydrostatic pressure with the surface tilted by theta0 about the centreline.
    p.quasi_static = rho * g * (-z0 + std::abs(x0 - xc) * std::sin(std::abs(th0)));
    p.p.clear();
    p.p_steady.clear();
  }

  LinearRollResult r;
  r.period = 2 * std::numbers::pi / w;
  const double T_short = 2 * std::numbers::pi / std::sqrt(sig2[N - 1]);
  const double dt = in.dt > 0 ? in.dt : std::min(T_short / 200.0, r.period / 2000.0);
  auto thd = [&](double t) { return th0 * w * std::cos(w * t + ph); };
  auto thdd = [&](double t) { return -th0 * w * w * std::sin(w * t + ph); };
  auto th = [&](double t) { return th0 * std::sin(w * t + ph); };
  // From rest: a_n = a_n' = 0; velocity Verlet on
  // a_n'' = -sigma_n^2 a_n - 2 zeta sigma_n a_n' - g C_n theta'. The damping
  // term takes the half-step velocity (first order in zeta dt; exact, and
  // the undamped integration unchanged, at zeta = 0).
  const double zeta = in.damping;
  std::vector<double> a(N, 0.0), v(N, 0.0), f(N);
  auto force = [&](double t) {
    for (int n = 0; n < N; ++n) f[n] = -sig2[n] * a[n] - 2.0 * zeta * std::sqrt(sig2[n]) * v[n] - g * C[n] * thd(t);
  };
  // Steady periodic: a_n' = Re(i omega A_n E), E = e^{i(omega t + phase)}; at
  // a probe, sum_n a_n' psi_n = Re(S E) with S = sum_n i omega A_n psi_n.
  // Undamped at resonance the amplitude is infinite, and says so.
  std::vector<std::complex<double>> S(probes.size());
  bool unbounded = false;
  for (int n = 0; n < N; ++n) {
    const std::complex<double> den(sig2[n] - w * w, 2.0 * zeta * std::sqrt(sig2[n]) * w);
    if (C[n] == 0.0) continue;
    if (std::abs(den) == 0.0) {
      unbounded = true;
      continue;
    }
    const std::complex<double> An = -g * C[n] * th0 * w / den;
    for (std::size_t q = 0; q < probes.size(); ++q) S[q] += std::complex<double>(0.0, w) * An * at[q].psi[n];
  }
  // The hydrostatic part at a probe, its height z(t) to first order in theta.
  auto hydrostatic = [&](std::size_t q, double t) { return -rho * g * (at[q].z0 + th(t) * (at[q].x0 - xc)); };
  auto steady = [&](std::size_t q, double t) {
    const std::complex<double> E = std::polar(1.0, w * t + ph);
    return -rho * (thdd(t) * at[q].Psi + (S[q] * E).real()) + hydrostatic(q, t);
  };
  force(0.0);
  const long steps = static_cast<long>(std::ceil(in.t_end / dt));
  for (long s = 0; s <= steps; ++s) {
    const double t = s * dt;
    r.t.push_back(t);
    for (std::size_t q = 0; q < probes.size(); ++q) {
      double phi_t = thdd(t) * at[q].Psi;
      for (int n = 0; n < N; ++n) phi_t += v[n] * at[q].psi[n];
      probes[q].p.push_back(-rho * phi_t + hydrostatic(q, t));
      probes[q].p_steady.push_back(steady(q, t));
    }
    for (int n = 0; n < N; ++n) v[n] += 0.5 * dt * f[n];
    for (int n = 0; n < N; ++n) a[n] += dt * v[n];
    force(t + dt);
    for (int n = 0; n < N; ++n) v[n] += 0.5 * dt * f[n];
  }
  for (std::size_t q = 0; q < probes.size(); ++q) {
    auto& p = probes[q];
    p.period_max = period_maxima(r.t, p.p, r.period);
    // Over one period, 4000 samples: the maximum to well under 1e-5 relative.
    p.steady_max = -std::numeric_limits<double>::infinity();
    for (int s = 0; s < 4000; ++s) p.steady_max = std::max(p.steady_max, steady(q, r.period * s / 4000.0));
    if (unbounded) p.steady_max = std::numeric_limits<double>::infinity();
  }
  r.probes = std::move(probes);
  return r;
}

double natural_frequency(const LinearRollInput& in, int n) {
  const double k = n * std::numbers::pi / in.length;
  return std::sqrt(in.g * k * std::tanh(k * in.depth));
}

}  // namespace studies
