// slosh draw: pictures of a scene's layout, to scale, and of particle
// snapshots coloured by pressure. Both are gnuplot scripts, run by
// studies::run_gnuplot, which puts the image into place only when gnuplot
// succeeded.
#include "commands.hpp"
#include "subcommand.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include "geometry/build.hpp"
#include "geometry/layout.hpp"
#include "geometry/scene.hpp"
#include "sph/csv.hpp"
#include "sph/snapshot.hpp"
#include "studies/gnuplot.hpp"
#include "studies/study_file.hpp"

namespace fs = std::filesystem;

namespace slosh {
namespace {

struct DrawArgs {
  std::string scene, out, case_name, snapshot;
  std::vector<std::string> overrides;
  bool particles = false;  // layout: overlay the built particles and baffle load points
  int width = 1400;        // pixels
  std::string prange;      // snapshot: colour range "lo:hi" in Pa (default: 0 to the maximum)
};

using studies::gnuplot_part_path;
using studies::gnuplot_string;

// A length or coordinate on a drawing's labels: four significant digits.
std::string label_number(double v) { return fmt::format("{:.4g}", v); }

void check_png(const fs::path& out) {
  if (out.extension() != ".png") throw std::runtime_error(fmt::format("--out {}: expected a .png file", out.string()));
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
}

// ---- layout ----------------------------------------------------------------

class Script {
 public:
  void line(const std::string& s) { s_ += s + '\n'; }
  void rect(double x0, double y0, double x1, double y1, const char* colour, const char* layer, const char* border = "",
            bool filled = true) {
    line(fmt::format("set object {} rect from {},{} to {},{} fc rgb '{}' fs {} {} {}", ++objects_, x0, y0, x1, y1,
                     colour, filled ? "solid 1.0" : "empty",
                     border[0] ? fmt::format("border lc rgb '{}'", border) : std::string("noborder"), layer));
  }
  void label(const std::string& text, double x, double y, const char* how = "center", const char* colour = "#000000") {
    line(fmt::format("set label {} at {},{} {} tc rgb '{}' front", gnuplot_string(text), x, y, how, colour));
  }
  // A dimension line with arrow heads at both ends.
  void dim(double x0, double y0, double x1, double y1, const char* colour = "#8b0000") {
    line(fmt::format("set arrow from {},{} to {},{} heads size screen 0.006,25 lw 1.2 lc rgb '{}' front", x0, y0, x1, y1,
                     colour));
  }
  void segment(double x0, double y0, double x1, double y1, const char* colour, const char* dash = "") {
    line(fmt::format("set arrow from {},{} to {},{} nohead lw 1 lc rgb '{}' {} front", x0, y0, x1, y1, colour, dash));
  }
  const std::string& text() const { return s_; }

 private:
  std::string s_;
  int objects_ = 0;
};

std::string datablock(const std::string& name, const std::vector<std::array<double, 4>>& rows, int cols) {
  std::string s = "$" + name + " << EOD\n";
  for (const auto& r : rows) {
    for (int c = 0; c < cols; ++c) s += fmt::format("{}{}", c ? " " : "", r[static_cast<std::size_t>(c)]);
    s += '\n';
  }
  return s + "EOD\n";
}

// Where the layout drawing puts the tank: its wall drawn to scale, and the
// margins the annotations need, all scaled with the tank.
struct LayoutFrame {
  double L = 0, H = 0;                // the tank
  double tw = 0;                      // drawn wall = the dummy layers, to scale
  double s = 0;                       // annotation offsets scale with the tank
  double xa = 0, xb = 0, ya = 0, yb = 0;  // the plot's range
  int width = 0, height = 0;          // pixels
};

LayoutFrame layout_frame(const geometry::Scene& sc, int width) {
  LayoutFrame f;
  f.L = sc.tank.length;
  f.H = sc.tank.height;
  f.tw = sc.tank.wall_layers * sc.dx;
  f.s = std::max(f.L, f.H);
  f.xa = -f.tw - 0.11 * f.s;
  f.xb = f.L + f.tw + 0.09 * f.s;
  f.ya = -f.tw - 0.08 * f.s;
  f.yb = f.H + f.tw + 0.035 * f.s;
  f.width = width;
  f.height = static_cast<int>(std::lround(width * (f.yb - f.ya) / (f.xb - f.xa))) + 40;
  return f;
}

// The terminal, ranges and title: the scene, its baffles and their material.
void layout_preamble(Script& S, const LayoutFrame& f, const fs::path& out, const geometry::Scene& sc,
                     const geometry::Material& m) {
  S.line(fmt::format("set terminal pngcairo size {},{} noenhanced font ',11'", f.width, f.height));
  S.line("set output " + gnuplot_string(gnuplot_part_path(out).string()));
  S.line(fmt::format("set xrange [{}:{}]", f.xa, f.xb));
  S.line(fmt::format("set yrange [{}:{}]", f.ya, f.yb));
  S.line("set size ratio -1");
  S.line("unset border; unset xtics; unset ytics; unset key");
  S.line("set lmargin 0; set rmargin 0; set bmargin 0; set tmargin 2");
  std::string kinds;
  for (const auto& b : sc.baffles) kinds += (kinds.empty() ? "" : ", ") + b.type;
  S.line("set title " +
         gnuplot_string(fmt::format("{}: {}   |   dx = {} m, plates {:.5f} m^2/m, {:.4g} m long", sc.name,
                        kinds.empty() ? std::string("no baffles") : kinds, label_number(sc.dx), m.area, m.length)));
}

// The tank (wall band, interior, fluid) and the dimensions of the tank and the fluid.
void draw_tank(Script& S, const LayoutFrame& f, const geometry::Scene& sc) {
  const double L = f.L, H = f.H, tw = f.tw, s = f.s;
  S.rect(-tw, -tw, L + tw, H + tw, "#9e9e9e", "back");
  S.rect(0, 0, L, H, "#ffffff", "back");
  std::vector<std::array<double, 4>> fluid = sc.fluid.blocks;
  if (sc.fluid.depth) fluid.push_back({0.0, 0.0, L, *sc.fluid.depth});
  for (const auto& b : fluid) S.rect(b[0], b[1], b[2], b[3], "#a6cee3", "back");
  const double off = 0.03 * s;
  S.dim(0, -tw - 0.035 * s, L, -tw - 0.035 * s, "#404040");
  S.label(fmt::format("L = {} m", label_number(L)), 0.5 * L, -tw - 0.06 * s, "center", "#404040");
  S.dim(L + tw + off, 0, L + tw + off, H, "#404040");
  S.label(fmt::format("H = {} m", label_number(H)), L + tw + off + 0.018 * s, 0.5 * H, "center rotate by 90", "#404040");
  if (sc.fluid.depth) {
    S.dim(-tw - off, 0, -tw - off, *sc.fluid.depth, "#1f5fa0");
    S.label(fmt::format("D = {} m", label_number(*sc.fluid.depth)), -tw - off - 0.02 * s, 0.5 * *sc.fluid.depth,
            "center rotate by 90", "#1f5fa0");
  }
}

constexpr double kOnEdge = 1e-9;  // a plate this close to a wall or the roof touches it

// A plate standing on the bottom: the height of everything stacked on it, and its position.
void standing_plate_dimensions(Script& S, const LayoutFrame& f, const geometry::Baffle& b, const geometry::Plate& p) {
  const double s = f.s, xc = 0.5 * (p.x0 + p.x1);
  double top = p.y1, right = p.x1;
  for (const auto& o : b.plates)
    if (o.x0 <= xc + kOnEdge && o.x1 >= xc - kOnEdge && o.y0 <= top + kOnEdge) {
      top = std::max(top, o.y1);
      right = std::max(right, o.x1);
    }
  const double xd = right + 0.014 * s;
  S.dim(xd, 0, xd, top);
  if (right > p.x1 + kOnEdge) S.segment(right, top, xd + 0.005 * s, top, "#8b0000", "dt 2");
  S.label(fmt::format("H_b = {}", label_number(top)), xd + 0.013 * s, 0.5 * top, "center rotate by 90", "#8b0000");
  S.segment(xc, -f.tw, xc, -f.tw - 0.012 * s, "#000000");
  S.label(fmt::format("x = {}", label_number(xc)), xc, -f.tw - 0.02 * s, "center", "#000000");
}

// A horizontal plate: its top height at the free end, its length below it.
void horizontal_plate_dimensions(Script& S, const LayoutFrame& f, const geometry::Plate& p) {
  const double s = f.s, xc = 0.5 * (p.x0 + p.x1);
  const bool at_left = p.x0 < kOnEdge, at_right = p.x1 > f.L - kOnEdge;
  const double xd = at_left && !at_right ? p.x1 + 0.014 * s : p.x0 - 0.014 * s;
  S.dim(xd, 0, xd, p.y1);
  S.label(fmt::format("y = {}", label_number(p.y1)), xd + (xd > p.x1 ? 0.013 : -0.013) * s, 0.5 * p.y1, "center rotate by 90",
          "#8b0000");
  S.dim(p.x0, p.y0 - 0.015 * s, p.x1, p.y0 - 0.015 * s);
  S.label(fmt::format("{}", label_number(p.width())), xc, p.y0 - 0.03 * s, "center", "#8b0000");
}

// The dimensions that place one plate of a baffle.
void plate_dimensions(Script& S, const LayoutFrame& f, const geometry::Baffle& b, const geometry::Plate& p) {
  const double s = f.s, H = f.H, xc = 0.5 * (p.x0 + p.x1);
  if (p.upright && p.y0 < kOnEdge) {
    standing_plate_dimensions(S, f, b, p);
  } else if (p.upright && p.y1 > H - kOnEdge) {
    // hanging from the roof
    const double xd = p.x1 + 0.014 * s;
    S.dim(xd, H, xd, p.y0);
    S.label(fmt::format("l = {}", label_number(H - p.y0)), xd + 0.013 * s, 0.5 * (H + p.y0), "center rotate by 90", "#8b0000");
    S.segment(xc, H + f.tw, xc, H + f.tw + 0.012 * s, "#000000");
    S.label(fmt::format("x = {}", label_number(xc)), xc, H + f.tw + 0.022 * s, "center", "#000000");
  } else if (p.role.rfind("top", 0) == 0) {
    S.dim(p.x0, p.y1 + 0.015 * s, p.x1, p.y1 + 0.015 * s);
    S.label(fmt::format("w = {}", label_number(p.width())), xc, p.y1 + 0.03 * s, "center", "#8b0000");
  } else if (!p.upright) {
    horizontal_plate_dimensions(S, f, p);
  } else {
    // a free upright plate: its span
    const double xd = p.x1 + 0.014 * s;
    S.dim(xd, p.y0, xd, p.y1);
    S.label(fmt::format("y {} .. {}", label_number(p.y0), label_number(p.y1)), xd + 0.013 * s, 0.5 * (p.y0 + p.y1), "center rotate by 90",
            "#8b0000");
  }
}

// A baffle's plates (outlined only, over particles), its name and thickness,
// then its dimensions.
void draw_baffle(Script& S, const LayoutFrame& f, const geometry::Baffle& b, bool outlined) {
  const double s = f.s;
  double bx0 = 1e9, bx1 = -1e9, by1 = -1e9;
  for (const auto& p : b.plates) {
    S.rect(p.x0, p.y0, p.x1, p.y1, "#2b2b2b", "front", "#000000", !outlined);
    bx0 = std::min(bx0, p.x0);
    bx1 = std::max(bx1, p.x1);
    by1 = std::max(by1, p.y1);
  }
  double thick = b.plates.front().thickness();
  for (const auto& [k, v] : b.params)
    if (k == "thickness") thick = v;
  const bool spans = bx1 - bx0 > 0.5 * f.L;  // combined baffles: name over the middle
  S.label(fmt::format("{}: {}, d = {} m", b.name, b.type, label_number(thick)), spans ? 0.5 * f.L : 0.5 * (bx0 + bx1),
          std::min(by1 + 0.05 * s, f.H - 0.02 * s), "center", "#000000");
  for (const auto& p : b.plates) plate_dimensions(S, f, b, p);
}

// The drawing's point layers: gnuplot data blocks and the plot clauses that draw them.
struct PointLayers {
  std::string data;
  std::vector<std::string> plots;
};

// The built particles (fluid, tank, baffle) and the baffle load points with their normals.
void add_particle_layers(Script& S, const LayoutFrame& f, const geometry::Scene& sc, PointLayers& layers) {
  const sph::Problem pb = geometry::build_problem(sc);
  std::vector<std::array<double, 4>> fl, tank, baf, pts;
  for (const auto& X : pb.fluid) fl.push_back({X.x, X.y, 0, 0});
  for (std::size_t k = 0; k < pb.wall.size(); ++k)
    (pb.wall_body[k] == 0 ? tank : baf).push_back({pb.wall[k].x, pb.wall[k].y, 0, 0});
  const double nl = 1.2 * sc.dx;
  for (const auto& lg : pb.loads)
    if (!lg.normal_only)
      for (const auto& sp : lg.points) pts.push_back({sp.X.x, sp.X.y, nl * sp.n.x, nl * sp.n.y});
  const double ps = std::clamp(0.12 * f.width / (f.xb - f.xa) * sc.dx, 0.1, 1.2);
  layers.data += datablock("fluid", fl, 2) + datablock("tank", tank, 2) + datablock("baffle", baf, 2) +
                 datablock("loads", pts, 4);
  layers.plots.push_back(fmt::format("$tank using 1:2 with points pt 7 ps {} lc rgb '#606060'", ps));
  layers.plots.push_back(fmt::format("$fluid using 1:2 with points pt 7 ps {} lc rgb '#1f78b4'", ps));
  layers.plots.push_back(fmt::format("$baffle using 1:2 with points pt 7 ps {} lc rgb '#ff7f00'", ps));
  layers.plots.push_back("$loads using 1:2:3:4 with vectors head size screen 0.003,30 lc rgb '#d00000'");
  S.line("set label " + gnuplot_string(fmt::format("{} fluid, {} tank and {} baffle particles (orange); red: baffle load points "
                                       "and normals",
                                       fl.size(), tank.size(), baf.size())) +
         fmt::format(" at {},{} left front", f.xa + 0.01 * f.s, f.yb - 0.02 * f.s));
}

// The probes, named beside them (outside the tank for one on a wall).
void add_probe_layer(Script& S, const LayoutFrame& f, const geometry::Scene& sc, PointLayers& layers) {
  std::vector<std::array<double, 4>> probes;
  for (const auto& p : sc.probes) {
    probes.push_back({p.x, p.y, 0, 0});
    const bool right = p.x > f.L - kOnEdge, left = p.x < kOnEdge;
    S.label(p.name, p.x + (right ? 0.03 : left ? -0.03 : 0.0) * f.s, p.y + (right || left ? 0.0 : 0.03 * f.s),
            "center", "#c00000");
  }
  layers.data += datablock("probes", probes, 2);
  layers.plots.push_back("$probes using 1:2 with points pt 7 ps 1.6 lc rgb '#e00000'");
}

}  // namespace

geometry::Material draw_layout_png(const geometry::Scene& sc, const fs::path& out, int width, bool particles,
                                   const std::vector<std::pair<std::string, double>>& fillings) {
  check_png(out);
  const LayoutFrame f = layout_frame(sc, width);
  const geometry::Material m = geometry::material(sc);
  Script S;
  layout_preamble(S, f, out, sc, m);
  draw_tank(S, f, sc);
  // The other fillings the design is judged at: one dashed line each, its
  // level named at the left wall (the drawing's own filling is shaded).
  for (const auto& [name, depth] : fillings) {
    S.segment(0, depth, f.L, depth, "#1f5fa0", "dt 2");
    S.label(fmt::format("{} ({} m)", name, label_number(depth)), 0.01 * f.s, depth + 0.012 * f.s, "left", "#1f5fa0");
  }
  for (const auto& b : sc.baffles) draw_baffle(S, f, b, particles);
  PointLayers layers;
  if (particles) add_particle_layers(S, f, sc, layers);
  add_probe_layer(S, f, sc, layers);
  const std::string script = layers.data + S.text() + "plot " +
                             fmt::format("{}", fmt::join(layers.plots, ", \\\n     ")) + "\nunset output\n";
  studies::run_gnuplot(script, out);
  return m;
}

namespace {

int draw_layout(const DrawArgs& a) {
  // A design of a study with conditions is drawn at its first condition,
  // with every condition's still-water level on it.
  std::vector<std::pair<std::string, double>> fillings;
  const geometry::Scene sc = [&] {
    if (!studies::is_study_file(a.scene) || a.case_name.empty()) return load_scene_or_case(a.scene, a.case_name, a.overrides);
    const studies::Study st = studies::load_study(a.scene);
    fillings = condition_fillings(st, a.case_name);
    return studies::load_study_case(st, studies::cases_of(st, a.case_name)[0], a.overrides);
  }();
  const geometry::Material m = draw_layout_png(sc, a.out, a.width, a.particles, fillings);
  std::printf("%s: %s (%zu baffles, plates %.5f m^2/m, %.4g m)\n", sc.name.c_str(), a.out.c_str(), sc.baffles.size(),
              m.area, m.length);
  return 0;
}

// ---- snapshots -------------------------------------------------------------

using sph::io::Snapshot;

// The snapshot drawing's extent (the particles' bounds, padded), size and dot size.
struct SnapshotFrame {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  double pmax = 0;  // the fluid's largest pressure
  int width = 0, height = 0;
  double point_size = 0;
};

// Particle spacing from nearest neighbours of a sample: sets the dot size.
double typical_spacing(const Snapshot& s) {
  std::vector<double> nn;
  const std::size_t stride = std::max<std::size_t>(1, s.x.size() / 200);
  for (std::size_t i = 0; i < s.x.size(); i += stride) {
    double best = 1e300;
    for (std::size_t j = 0; j < s.x.size(); ++j)
      if (j != i) best = std::min(best, std::hypot(s.x[i] - s.x[j], s.y[i] - s.y[j]));
    nn.push_back(best);
  }
  std::nth_element(nn.begin(), nn.begin() + static_cast<std::ptrdiff_t>(nn.size() / 2), nn.end());
  return nn[nn.size() / 2];
}

SnapshotFrame snapshot_frame(const Snapshot& s, int width) {
  SnapshotFrame f;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    f.x0 = std::min(f.x0, s.x[i]);
    f.x1 = std::max(f.x1, s.x[i]);
    f.y0 = std::min(f.y0, s.y[i]);
    f.y1 = std::max(f.y1, s.y[i]);
    if (s.kind[i] == 0) f.pmax = std::max(f.pmax, s.p[i]);
  }
  const double spacing = typical_spacing(s);
  const double pad = 0.04 * std::max(f.x1 - f.x0, f.y1 - f.y0);
  f.x0 -= pad, f.x1 += pad, f.y0 -= pad, f.y1 += pad;
  f.width = width;
  f.height = static_cast<int>(std::lround(0.86 * width * (f.y1 - f.y0) / (f.x1 - f.x0))) + 70;
  f.point_size = std::clamp(0.86 * width / (f.x1 - f.x0) * spacing / 6.0, 0.08, 1.5);
  return f;
}

// The colour range as gnuplot text: --prange lo:hi, checked, or 0 to the
// fluid's largest pressure.
std::pair<std::string, std::string> colour_range(const std::string& prange, double pmax) {
  if (prange.empty()) return {"0", pmax > 0 ? label_number(pmax) : "1"};
  const auto c = prange.find(':');
  if (c == std::string::npos) throw std::runtime_error(fmt::format("--prange {}: expected lo:hi", prange));
  const std::string lo = prange.substr(0, c), hi = prange.substr(c + 1);
  try {
    if (!(std::stod(hi) > std::stod(lo))) throw std::invalid_argument("order");
  } catch (const std::exception&) {
    throw std::runtime_error(fmt::format("--prange {}: expected two numbers lo:hi with lo < hi", prange));
  }
  return {lo, hi};
}

// The particles as two gnuplot data blocks: the fluid with its pressure, the
// walls and baffles with their kind.
std::string snapshot_data(const Snapshot& s) {
  std::string data = "$fluid << EOD\n";
  for (std::size_t i = 0; i < s.x.size(); ++i)
    if (s.kind[i] == 0) data += fmt::format("{} {} {}\n", s.x[i], s.y[i], s.p[i]);
  data += "EOD\n$solid << EOD\n";
  for (std::size_t i = 0; i < s.x.size(); ++i)
    if (s.kind[i] != 0) data += fmt::format("{} {} {}\n", s.x[i], s.y[i], s.kind[i]);
  return data + "EOD\n";
}

}  // namespace

double draw_snapshot_png(const fs::path& file, const fs::path& out, int width, const std::string& prange,
                         const std::string& title) {
  check_png(out);
  const Snapshot s = sph::io::read_snapshot(file);
  if (s.x.empty()) throw std::runtime_error(fmt::format("{}: no particles", file.string()));
  const SnapshotFrame f = snapshot_frame(s, width);
  const auto [lo, hi] = colour_range(prange, f.pmax);
  std::string script = snapshot_data(s);
  script += fmt::format("set terminal pngcairo size {},{} noenhanced font ',11'\n", f.width, f.height);
  script += "set output " + gnuplot_string(gnuplot_part_path(out).string()) + "\n";
  script += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\nset size ratio -1\n", f.x0, f.x1, f.y0, f.y1);
  script += "unset key\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset grid\n";
  script += "set palette defined (0 '#313695', 1 '#4575b4', 2 '#74add1', 3 '#abd9e9', 4 '#fee090', 5 '#fdae61', "
            "6 '#f46d43', 7 '#d73027', 8 '#a50026')\n";
  script += fmt::format("set cbrange [{}:{}]\nset cblabel 'p [Pa]'\n", lo, hi);
  const std::string when = std::isnan(s.t) ? std::string() : fmt::format(", t = {:.4f} s", s.t);
  const std::string head = title.empty() ? file.filename().string() : title;
  script += "set title " + gnuplot_string(fmt::format("{}{}  ({} particles; walls grey, baffles black)", head,
                                          when, s.x.size())) + "\n";
  script += fmt::format(
      "plot $solid using 1:2:($3 == 1 ? 0x9e9e9e : 0x202020) with points pt 7 ps {0} lc rgb variable, \\\n"
      "     $fluid using 1:2:3 with points pt 7 ps {0} lc palette\nunset output\n",
      f.point_size);
  studies::run_gnuplot(script, out);
  return s.t;
}

namespace {

int draw_snapshot(const DrawArgs& a) {
  const double t = draw_snapshot_png(a.snapshot, a.out, a.width, a.prange, "");
  std::printf("%s: %s%s\n", a.snapshot.c_str(), a.out.c_str(),
              std::isnan(t) ? "" : fmt::format(" (t = {:.4f} s)", t).c_str());
  return 0;
}

void add_draw_options(CLI::App& sub, DrawArgs& a) {
  sub.add_option("scene", a.scene, "scene or study YAML file (layout drawing)")->check(CLI::ExistingFile);
  add_out_option(sub, a.out, "PNG file to write");
  add_case_option(sub, a.case_name);
  add_set_option(sub, a.overrides);
  sub.add_flag("--particles", a.particles, "overlay the built particles and the baffle load points");
  sub.add_option("--snapshot", a.snapshot, "draw this snapshot (.vtp, or particle .csv) coloured by pressure")
      ->check(CLI::ExistingFile);
  sub.add_option("--prange", a.prange, "snapshot colour range lo:hi in Pa (default 0 to the fluid maximum)");
  sub.add_option("--width", a.width, "image width in pixels")->check(CLI::Range(300, 6000));
}

}  // namespace

std::vector<std::pair<std::string, double>> condition_fillings(const studies::Study& st, const std::string& design) {
  if (st.conditions.empty() || std::find(st.designs.begin(), st.designs.end(), design) == st.designs.end()) return {};
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < st.case_names.size(); ++i) {
    if (st.designs[st.design_of[i]] != design) continue;
    const studies::ResolvedCondition& r = st.resolved[i];
    if (std::any_of(out.begin(), out.end(), [&](const auto& p) { return std::abs(p.second - r.depth) < 1e-9; })) continue;
    out.emplace_back(fmt::format("{:.0f} % filling", 100 * r.filling), r.depth);
  }
  // One filling only: nothing to add to the shaded one.
  if (out.size() < 2) return {};
  return out;
}

namespace {

int cmd_draw(const DrawArgs& a) {
  if (a.snapshot.empty() == a.scene.empty())
    throw std::runtime_error("draw: give either a scene (or study) file or --snapshot FILE");
  return a.snapshot.empty() ? draw_layout(a) : draw_snapshot(a);
}

}  // namespace

// A scene's layout to scale (tank, baffles, fluid, probes, with dimensions),
// or a particle snapshot coloured by pressure. Drawn by gnuplot.
Subcommand draw_subcommand() {
  return make_subcommand("draw", "draw a scene's layout to scale, or a snapshot coloured by pressure (PNG)",
                         add_draw_options, cmd_draw);
}

}  // namespace slosh
