// Report figures drawn by gnuplot (studies/plot.hpp).
#include <catch2/catch.hpp>

#include "support.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sph/io.hpp"
#include "studies/plot.hpp"

namespace fs = std::filesystem;

using test_support::dir_entries;
using test_support::slurp;

namespace {

struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("slosh-test-plot-") {}
};

// Whether gnuplot is here; without it the test says so and is skipped.
bool gnuplot_or_warn() {
  if (studies::gnuplot_available()) return true;
  WARN("gnuplot not found: install the Debian package gnuplot-nox; plot test skipped");
  return false;
}

fs::path write_demo_csv(const TempDir& dir) {
  const auto csv = dir / "series.csv";
  sph::io::SeriesWriter w(csv, {"sin", "cos"});
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.1 * i;
    w.row(t, {std::sin(t), std::cos(t)});
  }
  w.commit();
  return csv;
}

studies::PlotSpec demo_spec(const fs::path& csv) {
  studies::PlotSpec spec;
  spec.title = "demo_plot: it's a test";
  spec.xlabel = "t [s]";
  spec.ylabel = "value";
  spec.series.push_back({csv.string(), 1, 2, "sin(t)"});
  spec.series.push_back({csv.string(), 1, 3, "cos_t", "linespoints"});
  return spec;
}

}  // namespace

TEST_CASE("plot: gnuplot_script quotes strings and skips the CSV header") {
  studies::PlotSpec spec = demo_spec("/tmp/it's.csv");
  spec.logy = true;
  spec.extra = {"set key bottom left"};
  const std::string s = studies::gnuplot_script(spec, "set terminal svg", "/tmp/o.svg");
  CHECK(s.rfind("set terminal svg\n", 0) == 0);
  CHECK(s.find("set output '/tmp/o.svg'") != std::string::npos);
  CHECK(s.find("set datafile separator ','") != std::string::npos);
  CHECK(s.find("set title 'demo_plot: it''s a test'") != std::string::npos);
  CHECK(s.find("set logscale y") != std::string::npos);
  CHECK(s.find("set logscale x") == std::string::npos);
  CHECK(s.find("set key bottom left\nplot ") != std::string::npos);
  CHECK(s.find("'/tmp/it''s.csv' skip 1 using 1:2 with lines title 'sin(t)'") !=
        std::string::npos);
  CHECK(s.find("'/tmp/it''s.csv' skip 1 using 1:3 with linespoints title 'cos_t'") !=
        std::string::npos);

  spec.series[0].xcol = 0;
  CHECK_THROWS_AS(studies::gnuplot_script(spec, "set terminal svg", "/tmp/o.svg"),
                  std::invalid_argument);
  spec.series.clear();
  CHECK_THROWS_AS(studies::gnuplot_script(spec, "set terminal svg", "/tmp/o.svg"),
                  std::invalid_argument);
}

TEST_CASE("plot: plot_png produces a PNG file") {
  if (!gnuplot_or_warn()) return;
  TempDir dir;
  const auto csv = write_demo_csv(dir);
  studies::PlotSpec spec = demo_spec(csv);
  const auto png = dir / "plot.png";
  studies::plot_png(spec, png);
  const std::string data = slurp(png);
  REQUIRE(data.size() > 8);
  CHECK(data.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"plot.png", "series.csv"});

  // Log axes too (gnuplot drops the point at t = 0).
  spec.logx = true;
  studies::plot_png(spec, dir / "log.png");
  CHECK(slurp(dir / "log.png").substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_CASE("plot: plot_svg produces an SVG file") {
  if (!gnuplot_or_warn()) return;
  TempDir dir;
  const auto csv = write_demo_csv(dir);
  const auto svg = dir / "plot.svg";
  studies::plot_svg(demo_spec(csv), svg);
  const std::string data = slurp(svg);
  CHECK(data.find("<svg") != std::string::npos);
  CHECK(data.find("</svg>") != std::string::npos);
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"plot.svg", "series.csv"});
}

TEST_CASE("plot: plot_png reports gnuplot errors in one line and leaves no file") {
  if (!gnuplot_or_warn()) return;
  TempDir dir;
  const auto csv = write_demo_csv(dir);
  studies::PlotSpec spec = demo_spec(csv);
  const auto png = dir / "bad.png";
  SECTION("gnuplot rejects the script") {
    spec.series[1].style = "no_such_style";
    try {
      studies::plot_png(spec, png);
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      INFO(msg);
      CHECK(msg.find("gnuplot failed") != std::string::npos);
      CHECK(msg.find(png.string()) != std::string::npos);
      CHECK(msg.find('\n') == std::string::npos);
    }
  }
  SECTION("a CSV file is missing") {
    spec.series[0].csv = (dir / "missing.csv").string();
    try {
      studies::plot_png(spec, png);
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      CHECK(msg.find("missing.csv") != std::string::npos);
      CHECK(msg.find('\n') == std::string::npos);
    }
  }
  CHECK(dir_entries(dir.path) == std::vector<std::string>{"series.csv"});
}
