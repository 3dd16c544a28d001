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

// Mean of the record over the candidate part (t >= opt.t_min): the level
// impact_peaks measures its threshold from, and the base an impact rises from.
double record_mean(const std::vector<double>& t, const std::vector<double>& v, const PeakOptions& opt);

// The double-peak structure of sloshing impacts (docs/peaks.md): a wall
// pressure record at resonance shows the impact spike, a dip, and a second,
// broader maximum as the run-up along the wall falls back, all within one
// impact. impact_peaks keeps only the larger of the two; this says whether
// the other exists, and where.
struct StructureOptions {
  // The second maximum must rise this fraction of the primary's height above
  // the record mean: a part of the impact, not a ripple in the trough.
  double min_height = 0.15;
  // ... stand this fraction of its own height (above the record mean) above
  // the lowest value between it and the primary: ringing and noise on one
  // crest make shallow notches, not a second peak. Its own height, not the
  // primary's: a spike several times the run-up peak must not hide it.
  double min_dip = 0.2;
  // ... and lie at least this fraction of the period from the primary, so
  // the jagged top of a single spike does not count as two maxima.
  double min_gap = 0.05;
};

struct Impact {
  Peak peak;                        // the impact peak, as impact_peaks found it
  double t_start = 0.0, t_end = 0.0;  // the impact's window (see impact_structure)
  bool is_double = false;
  Peak secondary;                   // when is_double: the second maximum
  double dip = 0.0;                 // when is_double: the lowest value between the two maxima
};

// The structure of the impact around each of peaks (from impact_peaks with
// the same t, v, opt). An impact's window is the period centred on its peak,
// t_peak +- T/2, cut at the midpoint to a neighbouring impact peak nearer than
// T, so that each maximum belongs to the nearer impact. With m the
// record_mean, the impact is double when its window holds a strict local
// maximum s (v[s-1] < v[s] >= v[s+1], inside the window) other than the peak
// with v[s] - m >= min_height (v_peak - m), |t_s - t_peak| >= min_gap T, and
// v[s] - min(v between peak and s) >= min_dip (v[s] - m). Of several such
// maxima the largest (ties: the earliest) is the secondary. The dip may go as
// low as the record between impacts: the run-up can leave the wall before it
// falls back.
std::vector<Impact> impact_structure(const std::vector<double>& t, const std::vector<double>& v,
                                     const std::vector<Peak>& peaks, const PeakOptions& opt,
                                     const StructureOptions& so = {});

double mean_of(const std::vector<Peak>& peaks);
double max_of(const std::vector<Peak>& peaks);

// Zero-phase low-pass filter: a second-order Butterworth section run forward
// then backward (no time shift of peaks), for uniformly sampled data at
// interval dt with cut-off frequency fc (Hz). Returns the input unchanged when
// fc <= 0.
std::vector<double> lowpass(const std::vector<double>& v, double dt, double fc);

// The largest value of v in each whole period [k T, (k + 1) T) within [0, t.back()].
std::vector<double> period_maxima(const std::vector<double>& t, const std::vector<double>& v, double period);

}  // namespace studies
