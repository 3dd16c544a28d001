// The realised motion of a run, written beside its histories (motion.csv).
#pragma once

#include <filesystem>

#include "sph/motion.hpp"

namespace studies {

// Samples of the motion every `every` seconds over [0, t_end], with the
// columns of a motion table (t, roll_deg, sway, heave), so that the record
// replays exactly as `motion: {type: table, file: motion.csv}`.
void write_motion_record(const std::filesystem::path& file, const sph::Motion& motion, double every, double t_end);

}  // namespace studies
