#include "sph/io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

namespace sph::io {

int write_all(int fd, std::string_view text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

namespace {

namespace fs = std::filesystem;

// "<path>.part": the name a file is written under until it is complete.
fs::path part_path(const fs::path& path) {
  fs::path part = path;
  part += ".part";
  return part;
}

std::string errno_message(int err) { return std::strerror(err); }

// Rename a finished temporary file into place; on failure the temporary is
// removed so that nothing half-done is left behind under either name.
void rename_into_place(const fs::path& part, const fs::path& path) {
  std::error_code ec;
  fs::rename(part, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(part, ignored);
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", part.string(),
                                         path.string(), ec.message()));
  }
}

// Shortest text that reads back to exactly the same double (fmt's default).
// Used for the VTK files, where size matters and any exact form will do.
template <typename Out>
void put_exact(Out& out, double v) {
  fmt::format_to(std::back_inserter(out), "{}", v);
}

// 17 significant digits: the CSV convention promised in io.hpp.
template <typename Out>
void put_g17(Out& out, double v) {
  fmt::format_to(std::back_inserter(out), "{:.17g}", v);
}

void check_size(std::size_t got, std::size_t want, const char* what) {
  if (got != want)
    throw std::invalid_argument(
        fmt::format("{} has {} entries, expected {} (the size of x)", what, got, want));
}

void check_particles(const FluidParticles& f, const WallParticles& w) {
  const std::size_t nf = f.x.size();
  check_size(f.y.size(), nf, "FluidParticles::y");
  check_size(f.vx.size(), nf, "FluidParticles::vx");
  check_size(f.vy.size(), nf, "FluidParticles::vy");
  check_size(f.rho.size(), nf, "FluidParticles::rho");
  check_size(f.p.size(), nf, "FluidParticles::p");
  const std::size_t nw = w.x.size();
  check_size(w.y.size(), nw, "WallParticles::y");
  check_size(w.vx.size(), nw, "WallParticles::vx");
  check_size(w.vy.size(), nw, "WallParticles::vy");
  check_size(w.rho.size(), nw, "WallParticles::rho");
  check_size(w.p.size(), nw, "WallParticles::p");
  check_size(w.body.size(), nw, "WallParticles::body");
}

// Kind code of every wall body: 1 for "wall", 2 for "baffle".
std::vector<int> kind_codes(const BodyKinds& kinds) {
  std::vector<int> codes;
  codes.reserve(kinds.size());
  for (std::size_t b = 0; b < kinds.size(); ++b) {
    if (kinds[b] == "wall")
      codes.push_back(1);
    else if (kinds[b] == "baffle")
      codes.push_back(2);
    else
      throw std::invalid_argument(fmt::format(
          "body {} has kind '{}': expected \"wall\" or \"baffle\"", b, kinds[b]));
  }
  return codes;
}

int wall_kind(const std::vector<int>& codes, std::uint16_t body) {
  if (body >= codes.size())
    throw std::out_of_range(fmt::format(
        "wall particle belongs to body {} but only {} body kinds were given", body,
        codes.size()));
  return codes[body];
}

std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------

void write_text_atomic(const fs::path& path, const std::string& content) {
  const fs::path part = part_path(path);
  // POSIX calls rather than stdio: every failure (a full disk among them) is
  // reported with its errno, at the write or at the close that flushes it.
  const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(fmt::format("cannot open '{}' for writing: {}", part.string(),
                                         errno_message(errno)));
  int err = write_all(fd, content);
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    std::error_code ignored;
    fs::remove(part, ignored);
    throw std::runtime_error(fmt::format("cannot write '{}': {}", path.string(), errno_message(err)));
  }
  rename_into_place(part, path);
}

// ---------------------------------------------------------------------------

SeriesWriter::SeriesWriter(fs::path path, std::vector<std::string> columns)
    : path_(std::move(path)), part_(part_path(path_)), ncols_(columns.size()) {
  for (const auto& c : columns)
    if (c.empty() || c.find_first_of(",\n\r\"") != std::string::npos)
      throw std::invalid_argument(
          fmt::format("series '{}': bad column name '{}' (empty, or contains a comma, "
                      "quote or line break)",
                      path_.string(), c));
  errno = 0;
  out_.open(part_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_)
    throw std::runtime_error(fmt::format("cannot open '{}' for writing: {}", part_.string(),
                                         errno ? errno_message(errno) : "unknown error"));
  std::string header = "t";
  for (const auto& c : columns) {
    header += ',';
    header += c;
  }
  header += '\n';
  out_ << header;
}

void SeriesWriter::row(double t, const std::vector<double>& values) {
  if (committed_)
    throw std::logic_error(fmt::format("series '{}': row() after commit()", path_.string()));
  if (values.size() != ncols_)
    throw std::invalid_argument(fmt::format("series '{}': row has {} values, expected {}",
                                            path_.string(), values.size(), ncols_));
  fmt::memory_buffer line;
  put_g17(line, t);
  for (double v : values) {
    line.push_back(',');
    put_g17(line, v);
  }
  line.push_back('\n');
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
  if (!out_)
    throw std::runtime_error(fmt::format("cannot write '{}': {}", path_.string(),
                                         errno ? errno_message(errno) : "stream error"));
}

void SeriesWriter::commit() {
  if (committed_) return;
  errno = 0;
  out_.flush();
  out_.close();
  if (!out_)
    throw std::runtime_error(fmt::format("cannot write '{}': {}", path_.string(),
                                         errno ? errno_message(errno) : "stream error"));
  rename_into_place(part_, path_);
  committed_ = true;
}

// ---------------------------------------------------------------------------

namespace {

// The text of a VTK PolyData file of fluid then wall particles, one value (or
// tuple) per line, which keeps the files diffable.
class VtpText {
 public:
  VtpText(std::size_t nf, std::size_t nw) : nf_(nf), nw_(nw) {}

  void put(std::string_view s) { b_.append(s.data(), s.data() + s.size()); }
  template <typename... Args>
  void format(fmt::format_string<Args...> f, Args&&... args) {
    fmt::format_to(std::back_inserter(b_), f, std::forward<Args>(args)...);
  }
  void exact(double v) { put_exact(b_, v); }

  void open_array(std::string_view type, std::string_view name, int comps) {
    format("        <DataArray type=\"{}\"", type);
    if (!name.empty()) format(" Name=\"{}\"", name);
    if (comps != 1) format(" NumberOfComponents=\"{}\"", comps);
    put(" format=\"ascii\">\n");
  }
  void close_array() { put("        </DataArray>\n"); }
  void scalar_array(std::string_view name, const std::vector<double>& f, const std::vector<double>& w) {
    open_array("Float64", name, 1);
    for (double v : f) { exact(v); b_.push_back('\n'); }
    for (double v : w) { exact(v); b_.push_back('\n'); }
    close_array();
  }
  void vector_array(std::string_view name, const std::vector<double>& fx, const std::vector<double>& fy,
                    const std::vector<double>& wx, const std::vector<double>& wy) {
    open_array("Float64", name, 3);
    for (std::size_t i = 0; i < nf_; ++i) tuple(fx[i], fy[i]);
    for (std::size_t i = 0; i < nw_; ++i) tuple(wx[i], wy[i]);
    close_array();
  }
  std::string text() const { return fmt::to_string(b_); }

 private:
  void tuple(double x, double y) {
    exact(x); b_.push_back(' ');
    exact(y); put(" 0\n");
  }
  fmt::memory_buffer b_;
  std::size_t nf_, nw_;
};

void vtp_header(VtpText& v, double t, std::size_t n) {
  v.put("<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        "  <PolyData>\n"
        "    <FieldData>\n"
        "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
        "format=\"ascii\">");
  v.exact(t);
  v.put("</DataArray>\n"
        "    </FieldData>\n");
  v.format("    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" "
           "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
           n);
}

void vtp_point_data(VtpText& v, const FluidParticles& fluid, const WallParticles& walls, const std::vector<int>& codes) {
  const std::size_t nf = fluid.x.size(), nw = walls.x.size();
  v.put("      <PointData Scalars=\"rho\" Vectors=\"velocity\">\n");
  v.vector_array("velocity", fluid.vx, fluid.vy, walls.vx, walls.vy);
  v.scalar_array("rho", fluid.rho, walls.rho);
  v.scalar_array("p", fluid.p, walls.p);
  v.open_array("Int32", "kind", 1);
  for (std::size_t i = 0; i < nf; ++i) v.put("0\n");
  for (std::size_t i = 0; i < nw; ++i) v.format("{}\n", wall_kind(codes, walls.body[i]));
  v.close_array();
  v.open_array("Int32", "body", 1);
  for (std::size_t i = 0; i < nf; ++i) v.put("-1\n");
  for (std::size_t i = 0; i < nw; ++i) v.format("{}\n", walls.body[i]);
  v.close_array();
  v.put("      </PointData>\n");
}

// Each particle a vertex of its own.
void vtp_points_and_verts(VtpText& v, const FluidParticles& fluid, const WallParticles& walls, std::size_t n) {
  v.put("      <Points>\n");
  v.vector_array("Points", fluid.x, fluid.y, walls.x, walls.y);
  v.put("      </Points>\n"
        "      <Verts>\n");
  v.open_array("Int32", "connectivity", 1);
  for (std::size_t i = 0; i < n; ++i) v.format("{}\n", i);
  v.close_array();
  v.open_array("Int32", "offsets", 1);
  for (std::size_t i = 0; i < n; ++i) v.format("{}\n", i + 1);
  v.close_array();
  v.put("      </Verts>\n"
        "    </Piece>\n"
        "  </PolyData>\n"
        "</VTKFile>\n");
}

}  // namespace

void write_vtp(const fs::path& path, const FluidParticles& fluid, const WallParticles& walls,
               const BodyKinds& kinds, double t) {
  check_particles(fluid, walls);
  const std::vector<int> codes = kind_codes(kinds);
  const std::size_t nf = fluid.x.size(), nw = walls.x.size(), n = nf + nw;
  if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error(fmt::format("'{}': {} particles do not fit Int32 connectivity",
                                        path.string(), n));
  VtpText v(nf, nw);
  vtp_header(v, t, n);
  vtp_point_data(v, fluid, walls, codes);
  vtp_points_and_verts(v, fluid, walls, n);
  write_text_atomic(path, v.text());
}

void write_particles_csv(const fs::path& path, const FluidParticles& fluid,
                         const WallParticles& walls, const BodyKinds& kinds) {
  check_particles(fluid, walls);
  const std::vector<int> codes = kind_codes(kinds);
  static constexpr std::string_view kind_name[] = {"fluid", "wall", "baffle"};

  fmt::memory_buffer b;
  auto put = [&](std::string_view s) { b.append(s.data(), s.data() + s.size()); };
  auto row = [&](double x, double y, double vx, double vy, double rho, double p, int kind) {
    for (double v : {x, y, vx, vy, rho, p}) {
      put_g17(b, v);
      b.push_back(',');
    }
    put(kind_name[kind]);
    b.push_back('\n');
  };
  put("x,y,vx,vy,rho,p,kind\n");
  for (std::size_t i = 0; i < fluid.x.size(); ++i)
    row(fluid.x[i], fluid.y[i], fluid.vx[i], fluid.vy[i], fluid.rho[i], fluid.p[i], 0);
  for (std::size_t i = 0; i < walls.x.size(); ++i)
    row(walls.x[i], walls.y[i], walls.vx[i], walls.vy[i], walls.rho[i], walls.p[i],
        wall_kind(codes, walls.body[i]));
  write_text_atomic(path, fmt::to_string(b));
}

// ---------------------------------------------------------------------------

PvdWriter::PvdWriter(fs::path path) : path_(std::move(path)) {}

void PvdWriter::add(double t, const std::string& relative_file) {
  entries_.emplace_back(t, relative_file);
  std::string s =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const auto& [time, file] : entries_)
    s += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", time,
                     xml_escape(file));
  s += "  </Collection>\n"
       "</VTKFile>\n";
  try {
    write_text_atomic(path_, s);
  } catch (...) {
    entries_.pop_back();  // the file on disk does not list it either
    throw;
  }
}

}  // namespace sph::io
