#include "studies/plot.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include "studies/gnuplot.hpp"

namespace studies {
namespace {

namespace fs = std::filesystem;

void check_one_line(std::string_view what, std::string_view s) {
  if (s.find_first_of("\n\r") != std::string_view::npos)
    throw std::invalid_argument(fmt::format("plot: {} contains a line break", what));
}

void check_spec(const PlotSpec& spec) {
  if (spec.series.empty()) throw std::invalid_argument("plot: no series to plot");
  if (spec.width <= 0 || spec.height <= 0)
    throw std::invalid_argument(
        fmt::format("plot: bad size {}x{}", spec.width, spec.height));
  check_one_line("title", spec.title);
  check_one_line("xlabel", spec.xlabel);
  check_one_line("ylabel", spec.ylabel);
  for (const auto& s : spec.series) {
    if (s.csv.empty()) throw std::invalid_argument("plot: series with no CSV file");
    if (s.xcol < 1 || s.ycol < 1)
      throw std::invalid_argument(fmt::format(
          "plot: series '{}': columns are 1-based, got {}:{}", s.csv, s.xcol, s.ycol));
    check_one_line("series file name", s.csv);
    check_one_line("series title", s.title);
    check_one_line("series style", s.style);
    check_one_line("series using", s.using_spec);
  }
}

void render(const PlotSpec& spec, const fs::path& out, const std::string& terminal) {
  check_spec(spec);
  for (const auto& s : spec.series) {
    std::ifstream probe(s.csv);
    if (!probe)
      throw std::runtime_error(fmt::format("plot '{}': cannot read '{}': {}", out.string(),
                                           s.csv, std::strerror(errno)));
  }
  run_gnuplot(gnuplot_script(spec, terminal, gnuplot_part_path(out)), out);
}

}  // namespace

std::string gnuplot_script(const PlotSpec& spec, const std::string& terminal,
                           const fs::path& output) {
  check_spec(spec);
  std::string s;
  s += terminal + '\n';
  s += "set output " + gnuplot_string(output.string()) + '\n';
  s += "set datafile separator ','\n";
  if (!spec.title.empty()) s += "set title " + gnuplot_string(spec.title) + '\n';
  if (!spec.xlabel.empty()) s += "set xlabel " + gnuplot_string(spec.xlabel) + '\n';
  if (!spec.ylabel.empty()) s += "set ylabel " + gnuplot_string(spec.ylabel) + '\n';
  s += "set grid\n";
  if (spec.logx) s += "set logscale x\n";
  if (spec.logy) s += "set logscale y\n";
  for (const auto& line : spec.extra) s += line + '\n';
  s += "plot ";
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const Series& ser = spec.series[i];
    if (i) s += ", \\\n     ";
    const std::string cols = ser.using_spec.empty() ? fmt::format("{}:{}", ser.xcol, ser.ycol) : ser.using_spec;
    s += fmt::format("{} skip 1 using {} with {} {}", gnuplot_string(ser.csv), cols,
                     ser.style.empty() ? std::string("lines") : ser.style,
                     ser.title.empty() ? std::string("notitle") : "title " + gnuplot_string(ser.title));
  }
  s += "\nunset output\n";
  return s;
}

void plot_png(const PlotSpec& spec, const fs::path& out_png) {
  render(spec, out_png,
         fmt::format("set terminal pngcairo size {},{} noenhanced", spec.width, spec.height));
}

void plot_svg(const PlotSpec& spec, const fs::path& out_svg) {
  render(spec, out_svg,
         fmt::format("set terminal svg size {},{} noenhanced background rgb 'white'",
                     spec.width, spec.height));
}

}  // namespace studies
