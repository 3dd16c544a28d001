#pragma once
// Linear potential-flow sloshing of a rectangular tank under forced roll: the
// pressure at tank-fixed points, from rest and in the steady periodic state,
// with an optional modal damping ratio zeta (0: none). A reference the
// solver is tested against off resonance, where the liquid answers linearly,
// and that docs/paper-reproduction.md sets beside the paper's Table 3.
//
// Inertial frame, origin at the centre of the mean free surface, z up; tank
// [-L/2, L/2] x [-D, 0]; roll theta(t) = theta0 sin(omega t + phase) about a
// tank-fixed centre. phi = theta' Psi + sum_n a_n psi_n:
//  - Psi is harmonic, its normal derivative the wall's normal velocity per
//    unit theta' on walls and bottom, and zero on z = 0: -(x - xc)(z - zc)
//    plus a cosine series;
//  - psi_n = cosh(k_n (z + D)) / cosh(k_n D) cos(k_n (x + L/2)), k_n = n pi/L,
//    the natural modes, with a_n'' + 2 zeta sigma_n a_n' + sigma_n^2 a_n =
//    -g theta' C_n from the linearised free-surface condition
//    phi_tt + g phi_z = 0 on z = 0 (plus the damping term).
// From rest: a_n = a_n' = 0 at t = 0, integrated in time; the free modes it
// excites never decay without damping. Steady periodic: the particular
// solution a_n = Re(A_n e^{i(omega t + phase)}),
// A_n = -g C_n theta0 omega / (sigma_n^2 - omega^2 + 2 i zeta sigma_n omega),
// what a long forcing settles to once damping has removed the free modes.
// Pressure at a tank-fixed point r0: p = -rho phi_t(r0) - rho g z(t) with
// z(t) = z0 + theta (x0 - xc), both to first order in theta.
#include <memory>
#include <string>
#include <vector>

namespace sph { class Motion; }
namespace geometry { struct Scene; }

namespace studies {

struct LinearRollInput {
  double length = 1.2, height = 0.6, depth = 0.18;  // tank and filling, m
  double theta0_deg = 0, omega = 0, phase_deg = 0;  // roll
  double centre_x = 0.6, centre_y = 0.3;            // roll centre, tank frame (x from the left wall, y from the bottom)
  double g = 9.81, rho = 1000.0;
  double damping = 0.0;  // modal damping ratio zeta, every mode; 0: none
  double t_end = 10.0;
  int modes = 60;     // natural modes kept (only odd ones answer a roll about the centreline)
  double dt = 0.0;    // integration step; 0: 1/200 of the shortest natural period kept, at most T/2000
  // Any roll history instead of the sine (a ramp, a motion table, an
  // irregular record): theta, its rate and acceleration from the motion's
  // state, integrated from rest in the time domain. Its sway and heave must
  // be zero (linear_roll refuses others). The steady solution is then of the
  // sine theta0, omega when omega > 0 (a ramped sine settles to it with
  // damping), and absent otherwise.
  std::shared_ptr<const sph::Motion> motion;
};

struct LinearRollProbe {
  std::string name;
  double x = 0, y = 0;           // tank frame
  std::vector<double> p;         // pressure at t[k], Pa
  std::vector<double> period_max;  // the largest pressure of each whole excitation period
  double quasi_static = 0;       // hydrostatic pressure with the surface level at the roll amplitude
  std::vector<double> p_steady;  // the steady periodic pressure at t[k], Pa
  double steady_max = 0;         // its largest value over a period, Pa (infinite: undamped at resonance); NaN: no steady solution
};

struct LinearRollResult {
  std::vector<double> t;
  std::vector<LinearRollProbe> probes;
  double period = 0;
};

// Throws std::invalid_argument naming the field for a depth outside (0, height),
// a non-positive omega (without a motion) or length, a motion that sways or
// heaves, or a probe outside the liquid's rectangle.
LinearRollResult linear_roll(const LinearRollInput& in, std::vector<LinearRollProbe> probes);

// The theory's input from a scene that rolls (a sine, ramped or not, a motion
// table, an irregular roll) and is filled to a depth: the tank, the filling,
// the roll (its sine, and the scene's own motion for anything but the
// impulsive sine), its centre, g, rho and t_end = time.end; modes and damping
// stay at their defaults. Throws std::invalid_argument naming the key for any
// other motion, or fluid blocks instead of a depth. Baffles are not the
// theory's: the caller decides whether to say so.
LinearRollInput linear_roll_input(const geometry::Scene& scene);

// The n-th linear natural frequency of the tank's liquid, rad/s (spec eq. 19):
// sqrt(g (n pi / L) tanh(n pi D / L)).
double natural_frequency(const LinearRollInput& in, int n = 1);


}  // namespace studies
