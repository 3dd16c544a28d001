#include "sph/snapshot.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <fmt/format.h>
#include "sph/csv.hpp"

namespace sph::io {

namespace {

[[noreturn]] void fail(const std::string& message) { throw SnapshotError(message); }

// The numbers of the DataArray named `name` in a VTP file written by write_vtp.
std::vector<double> vtp_array(const std::string& text, const std::string& name, const std::string& file) {
  const std::string tag = "Name=\"" + name + "\"";
  const std::size_t at = text.find(tag);
  if (at == std::string::npos) fail(fmt::format("{}: no DataArray '{}'", file, name));
  const std::size_t begin = text.find('>', at);
  const std::size_t end = begin == std::string::npos ? begin : text.find("</DataArray>", begin);
  if (begin == std::string::npos || end == std::string::npos) fail(fmt::format("{}: DataArray '{}' is not closed", file, name));
  if (text.substr(at, begin - at).find("format=\"ascii\"") == std::string::npos)
    fail(fmt::format("{}: DataArray '{}' is not ASCII", file, name));
  std::istringstream in(text.substr(begin + 1, end - begin - 1));
  std::vector<double> v;
  double d;
  while (in >> d) {
    if (!std::isfinite(d)) fail(fmt::format("{}: DataArray '{}' holds a value that is not finite", file, name));
    v.push_back(d);
  }
  if (!in.eof()) fail(fmt::format("{}: DataArray '{}' holds a value that is not a number", file, name));
  return v;
}

int kind_of(double k, const std::string& file, std::size_t i) {
  if (k != 0.0 && k != 1.0 && k != 2.0) fail(fmt::format("{}: particle {}: kind = {}: expected 0, 1 or 2", file, i, k));
  return static_cast<int>(k);
}

Snapshot read_vtp(const std::filesystem::path& file) {
  std::ifstream f(file);
  if (!f) fail(fmt::format("cannot read '{}': {}", file.string(), std::strerror(errno)));
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str(), name = file.string();
  const auto pts = vtp_array(text, "Points", name);
  const auto p = vtp_array(text, "p", name);
  const auto kind = vtp_array(text, "kind", name);
  if (pts.size() != 3 * p.size() || kind.size() != p.size())
    fail(fmt::format("{}: {} point coordinates for {} pressures and {} kinds (3 per particle)", name, pts.size(), p.size(),
                     kind.size()));
  Snapshot s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.x.push_back(pts[3 * i]);
    s.y.push_back(pts[3 * i + 1]);
    s.p.push_back(p[i]);
    s.kind.push_back(kind_of(kind[i], name, i));
  }
  if (text.find("Name=\"TimeValue\"") != std::string::npos) {
    const auto t = vtp_array(text, "TimeValue", name);
    if (!t.empty()) s.t = t[0];
  }
  return s;
}

// The particle CSV of write_particles_csv: x,y,vx,vy,rho,p,kind (kind as text).
Snapshot read_particles_csv(const std::filesystem::path& file) {
  const CsvTable table = CsvTable::read(file);
  if (table.header() != std::vector<std::string>{"x", "y", "vx", "vy", "rho", "p", "kind"})
    fail(fmt::format("{}: expected the header x,y,vx,vy,rho,p,kind", file.string()));
  Snapshot s;
  s.x = table.numbers("x");
  s.y = table.numbers("y");
  s.p = table.numbers("p");
  const std::size_t kind = table.column("kind");
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const std::string& k = table.cell(r, kind);
    if (k != "fluid" && k != "wall" && k != "baffle")
      fail(fmt::format("{}:{}: kind = '{}': expected fluid, wall or baffle", file.string(), table.line(r), k));
    s.kind.push_back(k == "fluid" ? 0 : k == "wall" ? 1 : 2);
  }
  return s;
}

}  // namespace

Snapshot read_snapshot(const std::filesystem::path& file) {
  try {
    return file.extension() == ".csv" ? read_particles_csv(file) : read_vtp(file);
  } catch (const CsvError& e) {
    fail(e.what());
  }
}

}  // namespace sph::io
