#include "sph/measurements.hpp"

#include <algorithm>
#include <cmath>
#include "sph/walls.hpp"

namespace sph {

double surface_pressure(const ParticleState& s, Vec2 X, Vec2 n) {
  const Problem& prob = s.problem;
  const FluidParticles& fluid = s.fluid;
  const Motion& m = *prob.motion;
  const Vec2 xs = m.to_world(s.rigid, X);
  const Vec2 nw = Motion::rotate(s.rigid, n);
  const Vec2 a = m.acceleration(s.rigid, xs);
  const double gax = -a.x, gay = -prob.physics.g - a.y;
  const Stencil st = s.grid.stencil(xs.x, xs.y);
  if (st.c < 0) return 0.0;
  const double s2 = s.kernel.support2();
  const bool sided = n.x != 0.0 || n.y != 0.0;
  double num = 0, den = 0, vol = 0;
  for_each_within(s.fluid_start, fluid.x, fluid.y, st, xs.x, xs.y, s2,
                  [&](std::uint32_t j, double dx, double dy, double r2) {
                    if (sided && (-dx * nw.x - dy * nw.y) <= 0.0) return;  // only fluid on the probe's side
                    const double w = s.kernel.W_inside(r2);
                    const double rho = fluid.rho[j];
                    num += w * (s.eos.pressure(rho) + rho * (gax * dx + gay * dy));
                    den += w;
                    vol += w * fluid.mass / rho;
                  });
  if (den <= 0 || vol < prob.probe_min_support) return 0.0;  // dry
  return clamp_wall_pressure(num / den, prob.physics);
}

double probe_pressure(const ParticleState& s, const ProbeSpec& p) {
  if (p.diameter <= 0.0) return surface_pressure(s, p.X, p.n);
  const Vec2 t{-p.n.y, p.n.x};  // along the wall
  const int n = std::max(2, static_cast<int>(std::ceil(p.diameter / (0.25 * s.problem.dx))));
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double a = p.diameter * ((i + 0.5) / n - 0.5);
    sum += surface_pressure(s, {p.X.x + a * t.x, p.X.y + a * t.y}, p.n);
  }
  return sum / n;
}

std::vector<double> probe_pressures(const ParticleState& s) {
  std::vector<double> out;
  out.reserve(s.problem.probes.size());
  for (const auto& p : s.problem.probes) out.push_back(probe_pressure(s, p));
  return out;
}

SensorAverage::SensorAverage(const std::vector<ProbeSpec>& probes)
    : probes_(probes), window_(probes.size()), span_(probes.size(), 0.0) {
  for (const auto& p : probes) any_ = any_ || p.window > 0.0;
}

void SensorAverage::add(const ParticleState& s, double dt) {
  for (std::size_t k = 0; k < probes_.size(); ++k) {
    const ProbeSpec& p = probes_[k];
    if (p.window <= 0.0) continue;
    auto& w = window_[k];
    w.push_back({dt, probe_pressure(s, p)});
    span_[k] += dt;
    // Drop the oldest while the rest still cover the window.
    while (w.size() > 1 && span_[k] - w.front().dt >= p.window) {
      span_[k] -= w.front().dt;
      w.pop_front();
    }
  }
}

std::vector<double> SensorAverage::values(const ParticleState& s) const {
  std::vector<double> out;
  out.reserve(probes_.size());
  for (std::size_t k = 0; k < probes_.size(); ++k) {
    const auto& w = window_[k];
    if (probes_[k].window <= 0.0 || w.empty()) {
      out.push_back(probe_pressure(s, probes_[k]));  // no window, or no step yet (t = 0)
      continue;
    }
    double num = 0.0, den = 0.0;
    for (const Entry& e : w) {
      num += e.dt * e.p;
      den += e.dt;
    }
    out.push_back(num / den);
  }
  return out;
}

namespace {

// The fluid kernel sum (fluid volume fraction) at a tank-frame point.
double support_at(const ParticleState& s, Vec2 X) {
  const Vec2 xs = s.problem.motion->to_world(s.rigid, X);
  const Stencil st = s.grid.stencil(xs.x, xs.y);
  if (st.c < 0) return 0.0;
  double vol = 0;
  for_each_within(s.fluid_start, s.fluid.x, s.fluid.y, st, xs.x, xs.y, s.kernel.support2(),
                  [&](std::uint32_t j, double, double, double r2) {
                    vol += s.kernel.W_inside(r2) * s.fluid.mass / s.fluid.rho[j];
                  });
  return vol;
}

// The free surface is where the fluid kernel sum crosses one half, searched
// from the top so that the first crossing met is the highest one.
double gauge_level(const ParticleState& s, const GaugeSpec& g) {
  const double step = 0.5 * s.problem.dx;
  double prev_y = g.y1, prev_v = support_at(s, {g.x, g.y1});
  if (prev_v >= 0.5) return g.y1;
  for (double y = g.y1 - step; y >= g.y0 - 1e-12; y -= step) {
    const double v = support_at(s, {g.x, y});
    if (v >= 0.5) return y + (prev_y - y) * (v - 0.5) / (v - prev_v);
    prev_y = y;
    prev_v = v;
  }
  return g.y0;
}

}  // namespace

std::vector<double> gauge_levels(const ParticleState& s) {
  std::vector<double> out;
  for (const auto& g : s.problem.gauges) out.push_back(gauge_level(s, g));
  return out;
}

std::vector<std::string> load_columns(const Problem& prob) {
  std::vector<std::string> cols;
  for (const auto& g : prob.loads) {
    if (g.normal_only) {
      cols.push_back(g.name);
    } else {
      cols.push_back(g.name + "_fx");
      cols.push_back(g.name + "_fy");
    }
  }
  return cols;
}

std::vector<double> loads(const ParticleState& s) {
  std::vector<double> out;
  for (const auto& g : s.problem.loads) {
    double fn = 0, fx = 0, fy = 0;
    for (const auto& sp : g.points) {
      const double p = surface_pressure(s, sp.X, sp.n);
      fn += p * sp.dl;
      fx -= p * sp.dl * sp.n.x;  // the fluid pushes the solid along -n
      fy -= p * sp.dl * sp.n.y;
    }
    if (g.normal_only) {
      out.push_back(fn);
    } else {
      out.push_back(fx);
      out.push_back(fy);
    }
  }
  return out;
}

}  // namespace sph
