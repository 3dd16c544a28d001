#include "sph/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph {

StepSize next_step_size(const TimeControl& time, double alpha, double h, const StepBounds& b) {
  if (time.dt > 0) return {time.dt, -1};
  const double inf = std::numeric_limits<double>::infinity();
  const double dt_c = time.cfl * h / (b.max_sound + b.max_speed);
  const double dt_f = b.max_accel > 0 ? time.force_cfl * std::sqrt(h / b.max_accel) : inf;
  // Monaghan's term diffuses momentum like nu = alpha h c / 8 (2D); the
  // explicit diffusion limit dt <= 0.125 h^2 / nu then reads h / (alpha c).
  // With the paper's alpha = 0.03 it is ~40x looser than the CFL step, but a
  // scene with strong viscosity is held by it.
  const double nu = alpha * h * b.max_sound / 8.0;
  const double dt_v = nu > 0 ? time.viscous_cfl * h * h / nu : inf;
  const double dts[3] = {dt_c, dt_f, dt_v};
  int k = 0;
  for (int j = 1; j < 3; ++j)
    if (dts[j] < dts[k]) k = j;
  return {dts[k], k};
}

void StepStats::record(StepSize s, bool first) {
  if (s.limiter >= 0) ++limited_by[s.limiter];
  dt_min = first ? s.dt : std::min(dt_min, s.dt);
  dt_max = std::max(dt_max, s.dt);
}

}  // namespace sph
