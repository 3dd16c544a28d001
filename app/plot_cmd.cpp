// slosh plot: time histories from run outputs on one figure, for reports.
#include <stdexcept>
#include <filesystem>
#include <string>
#include <vector>
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include "studies/plot.hpp"
#include "subcommand.hpp"

namespace fs = std::filesystem;

namespace slosh {

namespace {

struct PlotArgs {
  std::vector<std::string> series;
  std::string out, title, xlabel = "t [s]", ylabel, xrange;
};

void add_plot_options(CLI::App& cmd, PlotArgs& a) {
  cmd.add_option("--series", a.series,
                 "FILE.csv:COLUMN[:TITLE] (repeatable); COLUMN is a header name, e.g. out/case10/loads.csv:right")
      ->required();
  add_out_option(cmd, a.out, "PNG to write");
  cmd.add_option("--title", a.title, "figure title");
  cmd.add_option("--xlabel", a.xlabel, "x axis label");
  cmd.add_option("--ylabel", a.ylabel, "y axis label");
  cmd.add_option("--xrange", a.xrange, "x range as lo:hi");
}

int column_index(const std::string& csv, const std::string& name) {
  std::FILE* f = std::fopen(csv.c_str(), "r");
  if (!f) throw std::runtime_error(fmt::format("plot: cannot open '{}'", csv));
  char buf[4096];
  const bool ok = std::fgets(buf, sizeof buf, f) != nullptr;
  std::fclose(f);
  if (!ok) throw std::runtime_error(fmt::format("plot: '{}' is empty", csv));
  std::string header(buf);
  while (!header.empty() && (header.back() == '\n' || header.back() == '\r')) header.pop_back();
  int k = 1;
  std::size_t pos = 0;
  while (true) {
    const std::size_t e = header.find(',', pos);
    if (header.substr(pos, e - pos) == name) return k;
    if (e == std::string::npos) break;
    pos = e + 1;
    ++k;
  }
  throw std::runtime_error(fmt::format("plot: '{}' has no column '{}' (header: {})", csv, name, header));
}

// The y label a run's own files imply (their units, docs/scenes.md); empty
// when the series mix files of different kinds or come from elsewhere.
std::string implied_ylabel(const std::vector<std::string>& series) {
  std::string label;
  for (const std::string& s : series) {
    const std::string stem = fs::path(s.substr(0, s.find(':'))).filename().string();
    const std::string l = stem == "probes.csv" ? "p [Pa]"
                          : stem == "gauges.csv" ? "free-surface level [m]"
                          : stem == "loads.csv"  ? "load [N/m]"
                                                 : "";
    if (l.empty() || (!label.empty() && l != label)) return "";
    label = l;
  }
  return label;
}

int cmd_plot(const PlotArgs& a) {
  studies::PlotSpec spec;
  spec.title = a.title;
  spec.xlabel = a.xlabel;
  spec.ylabel = a.ylabel.empty() ? implied_ylabel(a.series) : a.ylabel;
  for (const std::string& s : a.series) {
    const auto c1 = s.find(':');
    if (c1 == std::string::npos) throw std::runtime_error(fmt::format("plot: --series '{}': expected FILE:COLUMN[:TITLE]", s));
    const auto c2 = s.find(':', c1 + 1);
    const std::string file = s.substr(0, c1);
    const std::string col = s.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1);
    const std::string title = c2 == std::string::npos ? file + ":" + col : s.substr(c2 + 1);
    const int k = column_index(file, col);
    studies::Series ser{file, 1, k, title, "lines lw 1.5"};
    spec.series.push_back(ser);
  }
  // Without a range the axis ends at the data, not at the next tic (a 10 s
  // run drawn to 12 s).
  spec.extra.push_back(a.xrange.empty() ? std::string("set autoscale xfix") : fmt::format("set xrange [{}]", a.xrange));
  studies::plot_png(spec, a.out);
  fmt::print("plot: {}\n", a.out);
  return 0;
}

}  // namespace

Subcommand plot_subcommand() {
  return make_subcommand("plot", "plot columns of run outputs (CSV) against time on one figure (PNG)", add_plot_options, cmd_plot);
}

}  // namespace slosh
