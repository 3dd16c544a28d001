#include "studies/linear_roll.hpp"
#include "studies/peaks.hpp"
#include "geometry/build.hpp"
#include "geometry/scene.hpp"
#include "sph/motion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <fmt/format.h>

namespace studies {

namespace {

void check_input(const LinearRollInput& in) {
  const double L = in.length, D = in.depth;
  if (!(L > 0)) throw std::invalid_argument(fmt::format("tank.length = {}: must be > 0", L));
  if (!(D > 0 && D < in.height))
    throw std::invalid_argument(fmt::format("fluid.depth = {}: must lie in (0, tank.height = {})", D, in.height));
  if (!in.motion && !(in.omega > 0)) throw std::invalid_argument(fmt::format("motion.omega = {}: must be > 0", in.omega));
  if (!(in.t_end > 0)) throw std::invalid_argument(fmt::format("time.end = {}: must be > 0", in.t_end));
  if (in.modes < 1) throw std::invalid_argument(fmt::format("modes = {}: must be >= 1", in.modes));
  if (!(in.damping >= 0 && in.damping < 1))
    throw std::invalid_argument(fmt::format("damping = {}: must be in [0, 1)", in.damping));
}

// The sloshing modes and the rigid-body part of the potential, in
// coordinates centred on the calm surface's midpoint (xc, zc: the roll
// centre there).
//
// Psi = -(x - xc)(z - zc) + Gs, Gs = A0 + B0 z + sum_n cos(k_n (x + L/2)) (A_n cosh k_n z + B_n sinh k_n z)
// with Gs(x, 0) = -zc (x - xc) and Gs_z(x, -D) = 2 (x - xc). The cosine
// coefficients of x on [-L/2, L/2] are -4 L / (n pi)^2 for odd n, 0 for even.
struct Modes {
  std::vector<double> k, A, B, C, sig2;  // C_n = (2/L) int Psi_z(x, 0) cos(k_n (x + L/2)) dx
  double A0 = 0.0, B0 = 0.0;
};

Modes roll_modes(double L, double D, double g, double xc, double zc, int N) {
  Modes m;
  m.k.resize(N), m.A.resize(N), m.B.resize(N), m.C.resize(N), m.sig2.resize(N);
  for (int n = 1; n <= N; ++n) {
    const double kn = n * std::numbers::pi / L;
    const double cn = n % 2 ? -4.0 * L / (n * n * std::numbers::pi * std::numbers::pi) : 0.0;
    m.k[n - 1] = kn;
    m.A[n - 1] = -zc * cn;
    m.B[n - 1] = (2.0 * cn / kn + m.A[n - 1] * std::sinh(kn * D)) / std::cosh(kn * D);
    m.C[n - 1] = -cn + kn * m.B[n - 1];
    m.sig2[n - 1] = g * kn * std::tanh(kn * D);
  }
  m.A0 = zc * xc;
  m.B0 = -2.0 * xc;
  return m;
}

// A probe in the modes' terms: the rigid-body potential Psi there, its
// centred position, and each mode's shape psi_n there.
struct At {
  double Psi, x0, z0;
  std::vector<double> psi;
};

At probe_at(const LinearRollProbe& p, const LinearRollInput& in, const Modes& m, double xc, double zc) {
  const double L = in.length, D = in.depth;
  const int N = in.modes;
  const double x0 = p.x - L / 2, z0 = p.y - D;
  if (!(p.x >= 0 && p.x <= L && p.y >= 0 && p.y <= D))
    throw std::invalid_argument(fmt::format(
        "probe {} at ({}, {}): linear theory needs it inside the liquid at rest, 0 <= x <= {}, 0 <= y <= {}",
        p.name, p.x, p.y, L, D));
  At a{-(x0 - xc) * (z0 - zc) + m.A0 + m.B0 * z0, x0, z0, std::vector<double>(N)};
  for (int n = 0; n < N; ++n) {
    const double cx = std::cos(m.k[n] * (x0 + L / 2));
    a.Psi += cx * (m.A[n] * std::cosh(m.k[n] * z0) + m.B[n] * std::sinh(m.k[n] * z0));
    a.psi[n] = std::cosh(m.k[n] * (z0 + D)) / std::cosh(m.k[n] * D) * cx;
  }
  return a;
}

// Steady periodic: a_n' = Re(i omega A_n E), E = e^{i(omega t + phase)}; at
// a probe, sum_n a_n' psi_n = Re(S E) with S = sum_n i omega A_n psi_n.
// Undamped at resonance the amplitude is infinite, and says so (unbounded).
std::vector<std::complex<double>> steady_amplitudes(const LinearRollInput& in, const Modes& m,
                                                    const std::vector<At>& at, double th0, bool& unbounded) {
  const double w = in.omega, g = in.g, zeta = in.damping;
  std::vector<std::complex<double>> S(at.size());
  unbounded = false;
  for (int n = 0; n < in.modes; ++n) {
    const std::complex<double> den(m.sig2[n] - w * w, 2.0 * zeta * std::sqrt(m.sig2[n]) * w);
    if (m.C[n] == 0.0) continue;
    if (std::abs(den) == 0.0) {
      unbounded = true;
      continue;
    }
    const std::complex<double> An = -g * m.C[n] * th0 * w / den;
    for (std::size_t q = 0; q < at.size(); ++q) S[q] += std::complex<double>(0.0, w) * An * at[q].psi[n];
  }
  return S;
}

}  // namespace

LinearRollResult linear_roll(const LinearRollInput& in, std::vector<LinearRollProbe> probes) {
  check_input(in);
  const double L = in.length, D = in.depth, g = in.g, rho = in.rho;
  const double th0 = in.theta0_deg * std::numbers::pi / 180.0, ph = in.phase_deg * std::numbers::pi / 180.0;
  const double w = in.omega;
  const double xc = in.centre_x - L / 2, zc = in.centre_y - D;  // centred coordinates
  const int N = in.modes;
  const Modes m = roll_modes(L, D, g, xc, zc, N);
  std::vector<At> at;
  for (auto& p : probes) {
    at.push_back(probe_at(p, in, m, xc, zc));
    // Hydrostatic pressure with the surface tilted by theta0 about the centreline.
    p.quasi_static = rho * g * (-at.back().z0 + std::abs(at.back().x0 - xc) * std::sin(std::abs(th0)));
    p.p.clear();
    p.p_steady.clear();
  }

  LinearRollResult r;
  const bool sine = w > 0;
  r.period = sine ? 2 * std::numbers::pi / w : 0.0;
  const double T_short = 2 * std::numbers::pi / std::sqrt(m.sig2[N - 1]);
  const double dt = in.dt > 0 ? in.dt : sine ? std::min(T_short / 200.0, r.period / 2000.0) : T_short / 200.0;
  // The roll history: the sine, or the motion's own state (its exact
  // derivatives: a ramp's envelope, a spline, a harmonic sum).
  const sph::Motion* motion = in.motion.get();
  auto roll_state = [&](double t) {
    if (!motion) return std::array<double, 3>{th0 * std::sin(w * t + ph), th0 * w * std::cos(w * t + ph),
                                              -th0 * w * w * std::sin(w * t + ph)};
    const sph::RigidState st = motion->state(t);
    if (st.d.x != 0 || st.d.y != 0 || st.dv.x != 0 || st.dv.y != 0)
      throw std::invalid_argument(fmt::format(
          "motion: sways or heaves at t = {} s: the linear theory here is of roll alone", t));
    return std::array<double, 3>{st.theta, st.omega, st.alpha};
  };
  auto thd = [&](double t) { return roll_state(t)[1]; };
  auto sine_thdd = [&](double t) { return -th0 * w * w * std::sin(w * t + ph); };
  // From rest: a_n = a_n' = 0; velocity Verlet on
  // a_n'' = -sigma_n^2 a_n - 2 zeta sigma_n a_n' - g C_n theta'. The damping
  // term takes the half-step velocity (first order in zeta dt; exact, and
  // the undamped integration unchanged, at zeta = 0).
  const double zeta = in.damping;
  std::vector<double> a(N, 0.0), v(N, 0.0), f(N);
  auto force = [&](double t) {
    const double rate = thd(t);  // once per step: a motion's state may be a sum of hundreds of harmonics
    for (int n = 0; n < N; ++n) f[n] = -m.sig2[n] * a[n] - 2.0 * zeta * std::sqrt(m.sig2[n]) * v[n] - g * m.C[n] * rate;
  };
  bool unbounded = false;
  const std::vector<std::complex<double>> S =
      sine ? steady_amplitudes(in, m, at, th0, unbounded) : std::vector<std::complex<double>>(at.size());
  // The hydrostatic part at a probe is -rho g z(t), its height to first order in theta.
  // The sine's steady state (of the sine itself: a ramp's envelope is 1 once settled).
  auto steady = [&](std::size_t q, double t) {
    const std::complex<double> E = std::polar(1.0, w * t + ph);
    return -rho * (sine_thdd(t) * at[q].Psi + (S[q] * E).real()) - rho * g * (at[q].z0 + th0 * std::sin(w * t + ph) * (at[q].x0 - xc));
  };
  force(0.0);
  const long steps = static_cast<long>(std::ceil(in.t_end / dt));
  for (long s = 0; s <= steps; ++s) {
    const double t = s * dt;
    r.t.push_back(t);
    const std::array<double, 3> rs = roll_state(t);
    for (std::size_t q = 0; q < probes.size(); ++q) {
      double phi_t = rs[2] * at[q].Psi;
      for (int n = 0; n < N; ++n) phi_t += v[n] * at[q].psi[n];
      probes[q].p.push_back(-rho * phi_t - rho * g * (at[q].z0 + rs[0] * (at[q].x0 - xc)));
      if (sine) probes[q].p_steady.push_back(steady(q, t));
    }
    for (int n = 0; n < N; ++n) v[n] += 0.5 * dt * f[n];
    for (int n = 0; n < N; ++n) a[n] += dt * v[n];
    force(t + dt);
    for (int n = 0; n < N; ++n) v[n] += 0.5 * dt * f[n];
  }
  for (std::size_t q = 0; q < probes.size(); ++q) {
    auto& p = probes[q];
    if (!sine) {
      p.steady_max = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    p.period_max = period_maxima(r.t, p.p, r.period);
    // Over one period, 4000 samples: the maximum to well under 1e-5 relative.
    p.steady_max = -std::numeric_limits<double>::infinity();
    for (int s = 0; s < 4000; ++s) p.steady_max = std::max(p.steady_max, steady(q, r.period * s / 4000.0));
    if (unbounded) p.steady_max = std::numeric_limits<double>::infinity();
  }
  r.probes = std::move(probes);
  return r;
}

LinearRollInput linear_roll_input(const geometry::Scene& s) {
  const geometry::MotionKind k = s.motion.type;
  const bool irregular_roll = k == geometry::MotionKind::irregular && s.motion.irregular.dof == sph::MotionDof::roll;
  if (k != geometry::MotionKind::roll && k != geometry::MotionKind::table && !irregular_roll)
    throw std::invalid_argument(fmt::format("motion.type = {}{}: linear roll theory needs a roll ('roll', 'table' or "
                                            "'irregular' with dof roll)",
                                            geometry::to_string(k), k == geometry::MotionKind::irregular ? " (sway)" : ""));
  if (!s.fluid.depth)
    throw std::invalid_argument("fluid.depth: linear roll theory needs a filling depth, not fluid blocks");
  LinearRollInput in;
  in.length = s.tank.length;
  in.height = s.tank.height;
  in.depth = *s.fluid.depth;
  if (k == geometry::MotionKind::roll) {
    in.theta0_deg = s.motion.amplitude_deg;
    in.omega = s.motion.omega;
    in.phase_deg = s.motion.phase_deg;
  }
  // Anything but the impulsive sine: integrated in time from the motion the
  // SPH run would see (the ramp's envelope, the table's spline, the synthesis).
  if (k != geometry::MotionKind::roll || s.motion.ramp > 0) in.motion = geometry::make_motion(s);
  if (s.motion.centre) {
    in.centre_x = (*s.motion.centre)[0];
    in.centre_y = (*s.motion.centre)[1];
  } else {
    in.centre_x = s.tank.length / 2;
    in.centre_y = s.tank.height / 2;
  }
  in.g = s.physics.g;
  in.rho = s.physics.rho0;
  in.t_end = s.time.end;
  return in;
}

double natural_frequency(const LinearRollInput& in, int n) {
  const double k = n * std::numbers::pi / in.length;
  return std::sqrt(in.g * k * std::tanh(k * in.depth));
}

}  // namespace studies
