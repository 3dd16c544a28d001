#include "sph/motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <fmt/format.h>

namespace sph {

Vec2 Motion::rotate(const RigidState& s, Vec2 v) {
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  return {c * v.x - sn * v.y, sn * v.x + c * v.y};
}

Vec2 Motion::to_world(const RigidState& s, Vec2 X) const {
  return centre_ + rotate(s, X - centre_) + s.d;
}

Vec2 Motion::to_tank(const RigidState& s, Vec2 x) const {
  const Vec2 r = x - centre_ - s.d;
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  return centre_ + Vec2{c * r.x + sn * r.y, -sn * r.x + c * r.y};
}

RigidFrame Motion::frame(const RigidState& s) const {
  RigidFrame f;
  f.c = std::cos(s.theta);
  f.s = std::sin(s.theta);
  f.centre = centre_;
  f.d = s.d;
  f.state = s;
  return f;
}

// Rigid body: v = omega k x r + dv, r measured from the moving roll centre.
Vec2 Motion::velocity(const RigidState& s, Vec2 x) const {
  const Vec2 r = x - centre_ - s.d;
  return s.omega * perp(r) + s.dv;
}

// a = alpha k x r - omega^2 r + da (tangential + centripetal + translation).
Vec2 Motion::acceleration(const RigidState& s, Vec2 x) const {
  const Vec2 r = x - centre_ - s.d;
  return s.alpha * perp(r) - (s.omega * s.omega) * r + s.da;
}

std::array<double, 3> Ramp::at(double t) const {
  if (duration <= 0 || t >= duration) return {1.0, 0.0, 0.0};
  if (t <= 0) return {0.0, 0.0, 0.0};
  const double tau = t / duration, k = 2.0 * M_PI;
  return {tau - std::sin(k * tau) / k, (1.0 - std::cos(k * tau)) / duration,
          k * std::sin(k * tau) / (duration * duration)};
}

namespace {

class NoMotion final : public Motion {
 public:
  using Motion::Motion;
  RigidState state(double) const override { return {}; }
  bool moves() const override { return false; }
  std::string describe() const override { return "none"; }
};

// The harmonic a sin(w t + ph), its rate and acceleration, under the
// start-up envelope r(t): (r f)' = r' f + r f', (r f)'' = r'' f + 2 r' f' + r f''.
// Past the ramp (and without one) the plain harmonic, in the same arithmetic
// as before ramps existed, so unramped results are bit for bit unchanged.
struct Harmonic {
  double a, w, ph;
  Ramp ramp;
  void eval(double t, double& f, double& df, double& d2f) const {
    const double arg = w * t + ph;
    f = a * std::sin(arg);
    df = a * w * std::cos(arg);
    d2f = -a * w * w * std::sin(arg);
    if (t >= ramp.duration) return;
    const auto [r, dr, d2r] = ramp.at(t);
    d2f = d2r * f + 2.0 * dr * df + r * d2f;
    df = dr * f + r * df;
    f = r * f;
  }
  std::string ramped() const {
    return ramp.duration > 0 ? fmt::format(", ramped up over {:.4g} s", ramp.duration) : std::string();
  }
};

class Roll final : public Motion {
 public:
  Roll(double amp, double omega, double phase, double ramp, Vec2 c) : Motion(c), h_{amp, omega, phase, Ramp{ramp}} {}
  RigidState state(double t) const override {
    RigidState s;
    h_.eval(t, s.theta, s.omega, s.alpha);
    return s;
  }
  std::string describe() const override {
    return fmt::format("roll {:.4g} deg at {:.4g} rad/s{}", h_.a * 180.0 / M_PI, h_.w, h_.ramped());
  }

 private:
  Harmonic h_;
};

class Sway final : public Motion {
 public:
  Sway(double amp, double omega, double phase, double ramp, Vec2 c) : Motion(c), h_{amp, omega, phase, Ramp{ramp}} {}
  RigidState state(double t) const override {
    RigidState s;
    h_.eval(t, s.d.x, s.dv.x, s.da.x);
    return s;
  }
  std::string describe() const override { return fmt::format("sway {:.4g} m at {:.4g} rad/s{}", h_.a, h_.w, h_.ramped()); }

 private:
  Harmonic h_;
};

class TableMotion final : public Motion {
 public:
  TableMotion(const MotionTable& tab, Vec2 c)
      : Motion(c), roll_(tab.t, tab.roll), sway_(tab.t, tab.sway), heave_(tab.t, tab.heave),
        n_(tab.t.size()), t0_(tab.t.front()), t1_(tab.t.back()) {}
  RigidState state(double t) const override {
    RigidState s;
    roll_.eval(t, s.theta, s.omega, s.alpha);
    sway_.eval(t, s.d.x, s.dv.x, s.da.x);
    heave_.eval(t, s.d.y, s.dv.y, s.da.y);
    return s;
  }
  std::string describe() const override {
    return fmt::format("table of {} samples, t = {:.4g} .. {:.4g} s", n_, t0_, t1_);
  }

 private:
  CubicSpline roll_, sway_, heave_;
  std::size_t n_;
  double t0_, t1_;
};

// The record is summed once per step for the rigid state, not per particle,
// so a few hundred components cost nothing beside the pair sweep.
class HarmonicSum final : public Motion {
 public:
  HarmonicSum(std::vector<MotionComponent> parts, MotionDof dof, double ramp, Vec2 c)
      : Motion(c), parts_(std::move(parts)), dof_(dof), ramp_{ramp} {}
  RigidState state(double t) const override {
    double f = 0.0, df = 0.0, d2f = 0.0;
    for (const MotionComponent& k : parts_) {
      const double arg = k.omega * t + k.phase;
      const double s = std::sin(arg), c = std::cos(arg);
      f += k.amplitude * s;
      df += k.amplitude * k.omega * c;
      d2f -= k.amplitude * k.omega * k.omega * s;
    }
    if (t < ramp_.duration) {
      const auto [r, dr, d2r] = ramp_.at(t);
      d2f = d2r * f + 2.0 * dr * df + r * d2f;
      df = dr * f + r * df;
      f = r * f;
    }
    RigidState st;
    if (dof_ == MotionDof::roll) {
      st.theta = f;
      st.omega = df;
      st.alpha = d2f;
    } else {
      st.d.x = f;
      st.dv.x = df;
      st.da.x = d2f;
    }
    return st;
  }
  std::string describe() const override {
    return fmt::format("irregular {} of {} components{}", dof_ == MotionDof::roll ? "roll" : "sway", parts_.size(),
                       ramp_.duration > 0 ? fmt::format(", ramped up over {:.4g} s", ramp_.duration) : std::string());
  }

 private:
  std::vector<MotionComponent> parts_;
  MotionDof dof_;
  Ramp ramp_;
};

}  // namespace

CubicSpline::CubicSpline(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)), m_(x_.size(), 0.0) {
  const std::size_t n = x_.size();
  if (n < 2 || y_.size() != n) throw std::invalid_argument("spline: need >= 2 matching samples");
  for (std::size_t i = 1; i < n; ++i)
    if (!(x_[i] > x_[i - 1])) throw std::invalid_argument("spline: abscissae must increase");
  if (n == 2) return;
  // Natural spline: tridiagonal system for the second derivatives (Thomas algorithm).
  std::vector<double> c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
    const double a = h0 / 6.0, b = (h0 + h1) / 3.0, cc = h1 / 6.0;
    const double r = (y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0;
    const double denom = b - a * c[i - 1];
    c[i] = cc / denom;
    d[i] = (r - a * d[i - 1]) / denom;
  }
  for (std::size_t i = n - 2; i >= 1; --i) {
    m_[i] = d[i] - c[i] * m_[i + 1];
    if (i == 1) break;
  }
}

void CubicSpline::eval(double t, double& f, double& df, double& d2f) const {
  if (x_.empty()) { f = df = d2f = 0.0; return; }
  // Hold the end states outside the data: a measured record has no motion beyond it.
  if (t <= x_.front()) { f = y_.front(); df = d2f = 0.0; return; }
  if (t >= x_.back()) { f = y_.back(); df = d2f = 0.0; return; }
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), t) - x_.begin()) - 1;
  const double h = x_[i + 1] - x_[i];
  const double A = (x_[i + 1] - t) / h, B = (t - x_[i]) / h;
  f = A * y_[i] + B * y_[i + 1] + ((A * A * A - A) * m_[i] + (B * B * B - B) * m_[i + 1]) * h * h / 6.0;
  df = (y_[i + 1] - y_[i]) / h + (-(3 * A * A - 1) * m_[i] + (3 * B * B - 1) * m_[i + 1]) * h / 6.0;
  d2f = A * m_[i] + B * m_[i + 1];
}

std::unique_ptr<Motion> make_no_motion(Vec2 c) { return std::make_unique<NoMotion>(c); }
std::unique_ptr<Motion> make_roll(double a, double w, double ph, Vec2 c, double ramp) {
  return std::make_unique<Roll>(a, w, ph, ramp, c);
}
std::unique_ptr<Motion> make_sway(double a, double w, double ph, Vec2 c, double ramp) {
  return std::make_unique<Sway>(a, w, ph, ramp, c);
}
std::unique_ptr<Motion> make_table_motion(const MotionTable& t, Vec2 c) { return std::make_unique<TableMotion>(t, c); }
std::unique_ptr<Motion> make_harmonic_sum(std::vector<MotionComponent> parts, MotionDof dof, Vec2 c, double ramp) {
  return std::make_unique<HarmonicSum>(std::move(parts), dof, ramp, c);
}

}  // namespace sph
