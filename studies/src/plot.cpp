#include "studies/plot.hpp"

#include <fmt/format.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace studies {
namespace {

namespace fs = std::filesystem;

constexpr const char* kNotFound =
    "gnuplot not found: install the Debian package gnuplot-nox (apt-get install -y gnuplot-nox)";

// A string literal for a gnuplot script: single quotes, '' for a quote inside.
std::string gp_quote(std::string_view s) {
  std::string out = "'";
  for (char ch : s) {
    if (ch == '\'') out += '\'';
    out += ch;
  }
  out += '\'';
  return out;
}

// A word for /bin/sh: single quotes, '\'' for a quote inside.
std::string sh_quote(std::string_view s) {
  std::string out = "'";
  for (char ch : s) {
    if (ch == '\'')
      out += "'\\''";
    else
      out += ch;
  }
  out += '\'';
  return out;
}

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

// "<dir>/<stem>.part<ext>": where the image is drawn until gnuplot succeeded.
fs::path part_image(const fs::path& out) {
  fs::path part = out;
  part.replace_filename(out.stem().string() + ".part" + out.extension().string());
  return part;
}

// gnuplot's output as one line: the offending command and the message,
// without the caret line pointing into it.
std::string one_line(const std::string& text) {
  std::string out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    if (line.find_first_not_of(" \t\r^") != std::string_view::npos) {
      const auto b = line.find_first_not_of(" \t");
      const auto e = line.find_last_not_of(" \t\r");
      if (!out.empty()) out += " | ";
      out += line.substr(b, e - b + 1);
    }
    pos = end + 1;
  }
  return out.empty() ? "no output" : out;
}

class TempScript {
 public:
  explicit TempScript(const std::string& content) {
    std::string tmpl = (fs::temp_directory_path() / "slosh-plot-XXXXXX").string();
    const int fd = ::mkstemp(tmpl.data());
    if (fd < 0)
      throw std::runtime_error(fmt::format("cannot create a gnuplot script '{}': {}", tmpl,
                                           std::strerror(errno)));
    path_ = tmpl;
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int err = errno;
        ::close(fd);
        remove();
        throw std::runtime_error(
            fmt::format("cannot write '{}': {}", path_.string(), std::strerror(err)));
      }
      done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) {
      const int err = errno;
      remove();
      throw std::runtime_error(
          fmt::format("cannot write '{}': {}", path_.string(), std::strerror(err)));
    }
  }
  ~TempScript() { remove(); }
  TempScript(const TempScript&) = delete;
  TempScript& operator=(const TempScript&) = delete;
  const fs::path& path() const { return path_; }

 private:
  void remove() {
    std::error_code ec;
    if (!path_.empty()) fs::remove(path_, ec);
  }
  fs::path path_;
};

struct RunResult {
  int exit_code;  // -1: killed by a signal
  std::string output;
};

RunResult run_capture(const std::string& command) {
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe)
    throw std::runtime_error(
        fmt::format("cannot run '{}': {}", command, std::strerror(errno)));
  RunResult r{0, {}};
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  if (status == -1)
    r.exit_code = -1;
  else if (WIFEXITED(status))
    r.exit_code = WEXITSTATUS(status);
  else
    r.exit_code = -1;
  return r;
}

void render(const PlotSpec& spec, const fs::path& out, const std::string& terminal) {
  check_spec(spec);
  for (const auto& s : spec.series) {
    std::ifstream probe(s.csv);
    if (!probe)
      throw std::runtime_error(fmt::format("plot '{}': cannot read '{}': {}", out.string(),
                                           s.csv, std::strerror(errno)));
  }
  const fs::path part = part_image(out);
  const TempScript script(gnuplot_script(spec, terminal, part));
  const RunResult r = run_capture("gnuplot " + sh_quote(script.path().string()) + " 2>&1");
  std::error_code ec;
  if (r.exit_code == 127) {
    fs::remove(part, ec);
    throw std::runtime_error(kNotFound);
  }
  if (r.exit_code != 0) {
    fs::remove(part, ec);
    throw std::runtime_error(
        fmt::format("gnuplot failed ({}) drawing '{}': {}",
                    r.exit_code < 0 ? std::string("killed") : fmt::format("exit {}", r.exit_code),
                    out.string(), one_line(r.output)));
  }
  if (!fs::exists(part, ec) || fs::file_size(part, ec) == 0 || ec) {
    fs::remove(part, ec);
    throw std::runtime_error(fmt::format("gnuplot wrote nothing to '{}': {}", part.string(),
                                         one_line(r.output)));
  }
  fs::rename(part, out, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(part, ignored);
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", part.string(),
                                         out.string(), ec.message()));
  }
}

}  // namespace

bool gnuplot_available() {
  return std::system("gnuplot --version >/dev/null 2>&1") == 0;
}

std::string gnuplot_script(const PlotSpec& spec, const std::string& terminal,
                           const fs::path& output) {
  check_spec(spec);
  std::string s;
  s += terminal + '\n';
  s += "set output " + gp_quote(output.string()) + '\n';
  s += "set datafile separator ','\n";
  if (!spec.title.empty()) s += "set title " + gp_quote(spec.title) + '\n';
  if (!spec.xlabel.empty()) s += "set xlabel " + gp_quote(spec.xlabel) + '\n';
  if (!spec.ylabel.empty()) s += "set ylabel " + gp_quote(spec.ylabel) + '\n';
  s += "set grid\n";
  if (spec.logx) s += "set logscale x\n";
  if (spec.logy) s += "set logscale y\n";
  for (const auto& line : spec.extra) s += line + '\n';
  s += "plot ";
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const Series& ser = spec.series[i];
    if (i) s += ", \\\n     ";
    const std::string cols = ser.using_spec.empty() ? fmt::format("{}:{}", ser.xcol, ser.ycol) : ser.using_spec;
    s += fmt::format("{} skip 1 using {} with {} {}", gp_quote(ser.csv), cols,
                     ser.style.empty() ? std::string("lines") : ser.style,
                     ser.title.empty() ? std::string("notitle") : "title " + gp_quote(ser.title));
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
