#include "studies/motion_record.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sph/io.hpp"

namespace studies {

void write_motion_record(const std::filesystem::path& file, const sph::Motion& motion, double every, double t_end) {
  sph::io::SeriesWriter out(file, {"roll_deg", "sway", "heave"});
  // Times as k * every, not a running sum, so the last sample lands on t_end's grid without drift.
  const long n = static_cast<long>(std::floor(t_end / every + 1e-9));
  std::vector<double> row(3);
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * every;
    const sph::RigidState s = motion.state(t);
    row[0] = s.theta * 180.0 / std::numbers::pi;
    row[1] = s.d.x;
    row[2] = s.d.y;
    out.row(t, row);
  }
  out.commit();
}

}  // namespace studies
