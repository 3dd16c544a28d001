#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>
#include "sph/vec2.hpp"

namespace sph {

// Rigid-body state of the tank at one instant. The tank frame coincides with the
// inertial frame at rest; a tank-fixed point X sits at
//   x(t) = c + R(theta) (X - c) + d(t)
// with c the roll centre and d the (sway, heave) offset.
struct RigidState {
  double theta = 0.0, omega = 0.0, alpha = 0.0;  // roll angle, rate, acceleration (rad, rad/s, rad/s^2)
  Vec2 d, dv, da;                                // translation, its velocity and acceleration
};

// One state's transform with its cos and sin evaluated once, for loops over
// many points (every dummy particle, every step). Same arithmetic, in the
// same order, as Motion's per-point functions, so results are identical.
struct RigidFrame {
  double c = 1.0, s = 0.0;
  Vec2 centre, d;
  RigidState state;
  Vec2 rotate(Vec2 v) const { return {c * v.x - s * v.y, s * v.x + c * v.y}; }
  Vec2 to_world(Vec2 X) const { return centre + rotate(X - centre) + d; }
  Vec2 to_tank(Vec2 x) const {
    const Vec2 r = x - centre - d;
    return centre + Vec2{c * r.x + s * r.y, -s * r.x + c * r.y};
  }
  Vec2 velocity(Vec2 x) const {
    const Vec2 r = x - centre - d;
    return state.omega * Vec2{-r.y, r.x} + state.dv;
  }
  Vec2 acceleration(Vec2 x) const {
    const Vec2 r = x - centre - d;
    return state.alpha * Vec2{-r.y, r.x} - (state.omega * state.omega) * r + state.da;
  }
};

// Prescribed tank motion. Position, velocity and acceleration of a point come
// from one state so they are always consistent with each other.
class Motion {
 public:
  explicit Motion(Vec2 centre) : centre_(centre) {}
  virtual ~Motion() = default;
  virtual RigidState state(double t) const = 0;
  virtual bool moves() const { return true; }
  virtual std::string describe() const = 0;
  Vec2 centre() const { return centre_; }

  // Tank frame -> inertial frame for a state.
  Vec2 to_world(const RigidState& s, Vec2 X) const;
  // Inertial -> tank frame.
  Vec2 to_tank(const RigidState& s, Vec2 x) const;
  // Rotate a tank-frame direction into the inertial frame.
  static Vec2 rotate(const RigidState& s, Vec2 v);
  Vec2 velocity(const RigidState& s, Vec2 x_world) const;
  Vec2 acceleration(const RigidState& s, Vec2 x_world) const;
  RigidFrame frame(const RigidState& s) const;

 protected:
  Vec2 centre_;
};

// A smooth start: the envelope r(t) that takes a harmonic motion's amplitude
// from 0 to 1 over `duration` seconds, r(tau) = tau - sin(2 pi tau)/(2 pi)
// with tau = t/duration. Its rate and acceleration vanish at both ends, so
// the walls' velocity and acceleration never jump (an impulsive start from
// rest, duration 0, jumps the velocity to a omega at t = 0 and excites the
// free sloshing modes that a periodic state would not have).
struct Ramp {
  double duration = 0.0;  // s; 0 = no ramp
  // r, dr/dt and d2r/dt2 at t.
  std::array<double, 3> at(double t) const;
};

std::unique_ptr<Motion> make_no_motion(Vec2 centre);
// theta(t) = r(t) amplitude sin(omega t + phase), r the ramp's envelope
std::unique_ptr<Motion> make_roll(double amplitude_rad, double omega, double phase, Vec2 centre, double ramp = 0.0);
// x offset = r(t) amplitude sin(omega t + phase)
std::unique_ptr<Motion> make_sway(double amplitude, double omega, double phase, Vec2 centre, double ramp = 0.0);

// One component of a synthesised irregular motion: amplitude sin(omega t + phase).
struct MotionComponent {
  double amplitude = 0.0, omega = 0.0, phase = 0.0;
};
enum class MotionDof { roll, sway };
// An irregular record as a sum of harmonics in one degree of freedom (roll in
// rad, sway in m), under the ramp's envelope r(t) of `ramp` seconds. The sum
// runs in the components' order, so a record is the same bit for bit for the
// same components whatever the thread count. Position, rate and acceleration
// are the exact derivatives of the same sum.
std::unique_ptr<Motion> make_harmonic_sum(std::vector<MotionComponent> components, MotionDof dof, Vec2 centre,
                                          double ramp = 0.0);

// A measured motion: samples of t (strictly increasing), roll angle (rad), sway and
// heave (m). Each channel is a natural cubic spline through the samples, so
// velocity and acceleration are the spline's derivatives (continuous, consistent
// with the position). Before the first sample the tank holds the first state,
// after the last it holds the last.
struct MotionTable {
  std::vector<double> t, roll, sway, heave;
};
std::unique_ptr<Motion> make_table_motion(const MotionTable& table, Vec2 centre);

// A natural cubic spline, public because tests and the motion table share it.
class CubicSpline {
 public:
  CubicSpline() = default;
  CubicSpline(std::vector<double> x, std::vector<double> y);
  // value, first and second derivative at t (clamped to the data's range)
  void eval(double t, double& f, double& df, double& d2f) const;

 private:
  std::vector<double> x_, y_, m_;  // m_ = second derivatives at the knots
};

}  // namespace sph
