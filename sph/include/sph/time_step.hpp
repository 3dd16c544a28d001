#pragma once
#include "sph/config.hpp"

namespace sph {

// What the last evaluation left for the next step's size.
struct StepBounds {
  double max_sound = 0.0, max_speed = 0.0, max_accel = 0.0;
};

// A step size and the criterion that set it: 0 CFL, 1 force, 2 viscous, -1
// the fixed time.dt.
struct StepSize {
  double dt = 0.0;
  int limiter = -1;
};

// time.dt when it is set, else the smallest of the CFL, force and viscous
// limits at kernel length h.
StepSize next_step_size(const TimeControl& time, double alpha, double h, const StepBounds& b);

// Steps taken so far: the smallest and largest, and (adaptive step) how many
// were set by each criterion: CFL, force, viscous.
struct StepStats {
  double dt_min = 0.0, dt_max = 0.0;
  long limited_by[3] = {0, 0, 0};
  void record(StepSize s, bool first);
};

}  // namespace sph
