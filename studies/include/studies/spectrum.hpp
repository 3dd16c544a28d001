#pragma once
// The spectral density of a sampled record (Welch's method), for checking a
// synthesised motion against its target and, later, for the response spectra
// of irregular runs. Angular frequency throughout, like the targets
// (geometry/sea_state.hpp): S(w) one-sided, its integral over w the variance.
#include <vector>

namespace studies {

struct SpectrumEstimate {
  std::vector<double> omega, density;  // rad/s; units^2 s / rad
  int segments = 0;                    // averaged segments
  double m0() const;                   // the integral of the density (rectangle rule over the bins)
  // The peak frequency as the centroid of the bins at or above 0.8 of the
  // largest density (the "Fp8" or Delft definition of model-test practice):
  // the largest bin alone jumps from bin to bin with the estimate's noise.
  // On a JONSWAP of gamma 3.3 it lies 0.5 % above the true peak.
  double peak_omega() const;
};

// Welch's estimate of the record x sampled every dt: segments of
// `segment_seconds` (rounded to a power of two of samples), overlapping by
// half, each detrended by its mean and Hann-windowed; the periodograms
// averaged. The window's power is divided out, so that m0 is the record's
// variance (to the leakage of the window).
SpectrumEstimate welch(const std::vector<double>& x, double dt, double segment_seconds);

}  // namespace studies
