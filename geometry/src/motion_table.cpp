// Measured tank motion from a CSV file (scene motion type 'table').
#include "geometry/motion_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace geometry {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  while (true) {
    const std::size_t c = line.find(',');
    out.push_back(trim(line.substr(0, c)));
    if (c == std::string_view::npos) break;
    line.remove_prefix(c + 1);
  }
  return out;
}

[[noreturn]] void fail(const std::string& where, std::size_t line, const std::string& what) {
  std::string msg = fmt::format("{}:{}: {}", where, line, what);
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  throw SceneError(msg);
}

}  // namespace

sph::MotionTable load_motion_table(const std::filesystem::path& file) {
  const std::string where = file.string();
  std::ifstream in(file);
  if (!in) {
    std::string msg = fmt::format("motion table '{}': cannot open", where);
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw SceneError(msg);
  }

  static constexpr std::array<const char*, 4> names = {"t", "roll_deg", "sway", "heave"};
  std::array<std::size_t, 4> col{};  // column index of t, roll_deg, sway, heave
  bool have_header = false;
  std::size_t header_line = 0;
  sph::MotionTable table;

  std::string raw;
  for (std::size_t lineno = 1; std::getline(in, raw); ++lineno) {
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto fields = split(line);

    if (!have_header) {
      if (fields.size() != names.size())
        fail(where, lineno, fmt::format("header = '{}': expected the columns t, roll_deg, sway, heave", line));
      for (std::size_t k = 0; k < names.size(); ++k) {
        const auto it = std::find(fields.begin(), fields.end(), std::string_view(names[k]));
        if (it == fields.end())
          fail(where, lineno, fmt::format("header = '{}': missing column '{}' (expected t, roll_deg, sway, heave)",
                                          line, names[k]));
        col[k] = static_cast<std::size_t>(it - fields.begin());
      }
      have_header = true;
      header_line = lineno;
      continue;
    }

    if (fields.size() != names.size())
      fail(where, lineno, fmt::format("row = '{}': expected 4 values, got {}", line, fields.size()));
    std::array<double, 4> v{};
    for (std::size_t k = 0; k < names.size(); ++k) {
      std::string_view s = fields[col[k]];
      if (!s.empty() && s.front() == '+') s.remove_prefix(1);
      double x = 0.0;
      const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
      if (s.empty() || ec != std::errc() || p != s.data() + s.size() || !std::isfinite(x))
        fail(where, lineno, fmt::format("{} = '{}': expected a finite number", names[k], fields[col[k]]));
      v[k] = x;
    }
    if (!table.t.empty() && !(v[0] > table.t.back()))
      fail(where, lineno, fmt::format("t = {}: not strictly increasing (previous t = {})", v[0], table.t.back()));
    table.t.push_back(v[0]);
    table.roll.push_back(v[1] * std::numbers::pi / 180.0);
    table.sway.push_back(v[2]);
    table.heave.push_back(v[3]);
  }

  if (!have_header) fail(where, 1, "header = '': file is empty; expected the columns t, roll_deg, sway, heave");
  if (table.t.size() < 2)
    fail(where, header_line, fmt::format("rows = {}: need at least 2 samples", table.t.size()));
  return table;
}

}  // namespace geometry
