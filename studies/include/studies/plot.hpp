#pragma once
#include <filesystem>
#include <string>
#include <vector>
#include "studies/gnuplot.hpp"

// Figures for reports, drawn by gnuplot: the plot is described by a PlotSpec,
// turned into a gnuplot script and run by run_gnuplot (studies/gnuplot.hpp),
// which puts the image into place only when gnuplot succeeded.
namespace studies {

// One curve: columns xcol:ycol (1-based, as gnuplot counts) of a CSV file
// whose first row is a header (it is skipped).
struct Series {
  std::string csv;
  int xcol = 1;
  int ycol = 2;
  std::string title;               // legend entry; empty: no legend entry
  std::string style = "lines";     // gnuplot "with ..." text, e.g. "linespoints lw 2"
  // When set, the gnuplot "using" text instead of xcol:ycol, for styles that
  // take more columns or labels: "0:2:3:xtic(1)" for bars with error bars.
  std::string using_spec{};
};

struct PlotSpec {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  int width = 1000, height = 500;  // pixels (png) or points (svg)
  bool logx = false, logy = false;
  std::vector<std::string> extra;  // raw gnuplot lines, run just before "plot"
};

// Labels and titles are drawn literally (gnuplot's "noenhanced"), so "rho_max"
// shows an underscore, not a subscript; add "set termoption enhanced" to
// extra to get gnuplot's markup back.

// The gnuplot script that draws spec into output with the given terminal line
// (e.g. "set terminal pngcairo size 1000,500"). Exposed for tests and debugging.
std::string gnuplot_script(const PlotSpec& spec, const std::string& terminal,
                           const std::filesystem::path& output);

// Render spec to a PNG (pngcairo) or SVG file, atomically. Throws
// std::invalid_argument for a bad spec, std::runtime_error (one line) when a
// CSV file cannot be read, gnuplot is missing, or gnuplot fails.
void plot_png(const PlotSpec& spec, const std::filesystem::path& out_png);
void plot_svg(const PlotSpec& spec, const std::filesystem::path& out_svg);

}  // namespace studies
