#pragma once
#include <filesystem>
#include "geometry/scene.hpp"
#include "sph/motion.hpp"

namespace geometry {

// Read a measured tank motion from CSV. The first non-blank, non-'#' line is a
// header naming the columns t, roll_deg, sway, heave (any order, no others);
// every following line holds one sample: t in s (strictly increasing), roll in
// degrees (returned in radians), sway and heave in m. At least two samples.
// Blank lines and lines starting with '#' are skipped. Any problem throws
// SceneError with one line "<file>:<line>: <column> = <value>: <what is wrong>"
// (the CSV reader's style, sph/csv.hpp).
sph::MotionTable load_motion_table(const std::filesystem::path& file);

}  // namespace geometry
