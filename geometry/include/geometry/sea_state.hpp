#pragma once
// Irregular tank motion from a spectrum (scene motion type 'irregular';
// docs/scenes.md, "Irregular motion", has the formulas). Two forms:
//  - the motion spectrum itself: a JONSWAP shape with a significant amplitude;
//  - a sea state: a JONSWAP wave spectrum through a one-degree-of-freedom
//    linear roll response of the ship in beam seas.
// The target spectrum is tabulated at full scale (the scale where the inputs
// are stated), synthesised into a seeded sum of harmonics, and the harmonics
// are carried to model scale by Froude scaling.
#include <cstdint>
#include <vector>

#include "sph/motion.hpp"

namespace geometry {

struct MotionSpec;

namespace sea {

// The JONSWAP shape (Hasselmann et al. 1973, in angular frequency, alpha = 1):
//   g^2 w^-5 exp(-5/4 (wp/w)^4) gamma^r,  r = exp(-(w - wp)^2 / (2 sigma^2 wp^2)),
// sigma = 0.07 below the peak and 0.09 above. Only its shape is used: every
// spectrum below is normalised to its stated m0.
double jonswap_shape(double omega, double omega_p, double gamma);

// Roll amplitude per wave amplitude (rad/m) of a ship whose roll is a linear
// oscillator driven by the wave slope k zeta = (w^2 / g) zeta (deep water,
// a ship narrow beside the wave length; beam seas):
//   |H(w)| = (w^2 / g) wn^2 / sqrt((wn^2 - w^2)^2 + (2 zeta_r wn w)^2).
double roll_rao(double omega, double natural_period, double damping, double g);

// A one-sided spectral density S(w) tabulated on an increasing grid of w
// (rad/s); integrals are by the trapezoidal rule.
struct Spectrum {
  std::vector<double> omega, density;
  double moment(int n) const;   // m_n = integral of w^n S(w)
  double m0() const { return moment(0); }
  double peak_omega() const;    // where the tabulated density is largest
};

// The target spectrum of the scene's irregular motion at full scale (the
// inputs' scale): roll in rad^2 s, sway in m^2 s. g is the scene's gravity.
Spectrum target_spectrum(const MotionSpec& motion, double g);

// The band the synthesis covers: the smallest interval holding all but
// `tail` of m0 at each end.
struct Band {
  double lo = 0.0, hi = 0.0;
};
Band energy_band(const Spectrum& s, double tail = 5e-4);

// The deterministic-amplitude, random-phase synthesis: n equal bins over the
// band, one frequency drawn uniformly inside each bin (so no two components
// share a frequency and the record does not repeat), amplitude
// sqrt(2 S(w_k) dw), phase uniform in [0, 2 pi). The draws come from a
// counter-based generator of (seed, realisation, k): the same inputs give the
// same record on every machine.
std::vector<sph::MotionComponent> synthesise(const Spectrum& s, int n, std::uint64_t seed, std::uint64_t realisation);

// The scene's realised record at model scale: the synthesis of the target
// spectrum carried by Froude scale lambda (time / sqrt(lambda), sway / lambda;
// angles unchanged). `replica` is the ensemble member (-1: the unperturbed
// scene), each member a different realisation.
std::vector<sph::MotionComponent> realised_components(const MotionSpec& motion, double g, int replica);

// The peak period of the target at model scale, s.
double model_peak_period(const MotionSpec& motion, double g);

}  // namespace sea
}  // namespace geometry
