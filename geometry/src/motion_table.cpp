// Measured tank motion from a CSV file (scene motion type 'table').
#include "geometry/motion_table.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "sph/csv.hpp"

namespace geometry {
namespace {

constexpr std::array<const char*, 4> kColumns = {"t", "roll_deg", "sway", "heave"};

// The four columns' indices, in kColumns' order; the header must name exactly these.
std::array<std::size_t, 4> motion_columns(const sph::io::CsvTable& table) {
  if (table.header().empty())
    table.fail(1, "header = '': file is empty; expected the columns t, roll_deg, sway, heave");
  if (table.width() != kColumns.size())
    table.fail(table.header_line(),
               fmt::format("header = '{}': expected the columns t, roll_deg, sway, heave", table.header_text()));
  std::array<std::size_t, 4> col{};
  for (std::size_t k = 0; k < kColumns.size(); ++k) {
    const std::optional<std::size_t> c = table.find(kColumns[k]);
    if (!c)
      table.fail(table.header_line(), fmt::format("header = '{}': missing column '{}' (expected t, roll_deg, sway, heave)",
                                                  table.header_text(), kColumns[k]));
    col[k] = *c;
  }
  return col;
}

sph::MotionTable motion_of(const sph::io::CsvTable& table) {
  const std::array<std::size_t, 4> col = motion_columns(table);
  sph::MotionTable motion;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const double t = table.number(r, col[0]);
    if (!motion.t.empty() && !(t > motion.t.back()))
      table.fail(table.line(r), fmt::format("t = {}: not strictly increasing (previous t = {})", t, motion.t.back()));
    motion.t.push_back(t);
    const double roll_deg = table.number(r, col[1]);
    if (!(std::abs(roll_deg) < 90.0)) table.fail(table.line(r), fmt::format("roll_deg = {}: must be in (-90, 90)", roll_deg));
    motion.roll.push_back(roll_deg * std::numbers::pi / 180.0);
    motion.sway.push_back(table.number(r, col[2]));
    motion.heave.push_back(table.number(r, col[3]));
  }
  if (motion.t.size() < 2)
    table.fail(table.header_line(), fmt::format("rows = {}: need at least 2 samples", motion.t.size()));
  return motion;
}

}  // namespace

sph::MotionTable load_motion_table(const std::filesystem::path& file) {
  try {
    return motion_of(sph::io::CsvTable::read(file));
  } catch (const sph::io::CsvError& e) {
    throw SceneError(e.what());
  }
}

}  // namespace geometry
