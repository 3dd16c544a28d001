#pragma once
#include <vector>

// Peak statistics used everywhere in Slosh (docs/peaks.md). One definition, so
// that validation, studies and the optimizer all measure the same thing.
namespace studies {

struct Peak {
  double t = 0.0;
  double value = 0.0;
};

struct PeakOptions {
  double period = 0.0;       // excitation period T, s (> 0)
  // A peak must rise above this fraction of the way from the signal's mean to
  // its maximum; this skips the small bumps of a signal at rest.
  double min_rise = 0.25;
  // Samples before this time are not candidates. Slosh uses T/4: before the
  // liquid has moved, the record holds only the acoustic start-up transient of
  // the weakly compressible model (an impulsive start), not an impact.
  double t_min = 0.0;
};

// Impact peaks: one per excitation period. A sample is an impact peak when it
// is the largest value within +-T/2 of itself (ties: the earliest), it lies
// above mean + min_rise (max - mean), and the signal falls back below that
// threshold after it before the record ends (so a record cut mid-impact does
// not report a half-risen value as a peak).
std::vector<Peak> impact_peaks(const std::vector<double>& t, const std::vector<double>& v,
                               const PeakOptions& opt);

double mean_of(const std::vector<Peak>& peaks);
double max_of(const std::vector<Peak>& peaks);

// Zero-phase low-pass filter: a second-order Butterworth section run forward
// then backward (no time shift of peaks), for uniformly sampled data at
// interval dt with cut-off frequency fc (Hz). Returns the input unchanged when
// fc <= 0.
std::vector<double> lowpass(const std::vector<double>& v, double dt, double fc);

}  // namespace studies
