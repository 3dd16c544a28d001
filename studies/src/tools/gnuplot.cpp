#include "studies/gnuplot.hpp"

#include <fmt/format.h>
#include "sph/io.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace studies {
namespace {

namespace fs = std::filesystem;

constexpr const char* kNotFound =
    "gnuplot not found: install the Debian package gnuplot-nox (apt-get install -y gnuplot-nox)";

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

// The script in a file of its own, removed when done.
class TempScript {
 public:
  explicit TempScript(const std::string& content) {
    std::string tmpl = (fs::temp_directory_path() / "slosh-gnuplot-XXXXXX").string();
    const int fd = ::mkstemp(tmpl.data());
    if (fd < 0)
      throw std::runtime_error(fmt::format("cannot create a gnuplot script '{}': {}", tmpl, std::strerror(errno)));
    path_ = tmpl;
    if (const int err = sph::io::write_all(fd, content)) {
      ::close(fd);
      remove();
      throw std::runtime_error(fmt::format("cannot write '{}': {}", path_.string(), std::strerror(err)));
    }
    if (::close(fd) != 0) {
      const int err = errno;
      remove();
      throw std::runtime_error(fmt::format("cannot write '{}': {}", path_.string(), std::strerror(err)));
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

struct Finished {
  int exit_code;  // -1: killed by a signal
  std::string output;
};

Finished run_capture(const std::string& command) {
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error(fmt::format("cannot run '{}': {}", command, std::strerror(errno)));
  Finished r{0, {}};
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

std::string gnuplot_string(std::string_view s) {
  std::string out = "'";
  for (char ch : s) {
    if (ch == '\'') out += '\'';
    out += ch;
  }
  out += '\'';
  return out;
}

std::string shell_word(std::string_view s) {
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

fs::path gnuplot_part_path(const fs::path& image) {
  fs::path part = image;
  part.replace_filename(image.stem().string() + ".part" + image.extension().string());
  return part;
}

void run_gnuplot(const std::string& script, const fs::path& image) {
  const fs::path part = gnuplot_part_path(image);
  const TempScript file(script);
  const Finished r = run_capture("gnuplot " + shell_word(file.path().string()) + " 2>&1");
  std::error_code ec;
  if (r.exit_code == 127) {
    fs::remove(part, ec);
    throw std::runtime_error(kNotFound);
  }
  if (r.exit_code != 0) {
    fs::remove(part, ec);
    throw std::runtime_error(fmt::format("gnuplot failed ({}) drawing '{}': {}",
                                         r.exit_code < 0 ? std::string("killed") : fmt::format("exit {}", r.exit_code),
                                         image.string(), one_line(r.output)));
  }
  if (!fs::exists(part, ec) || fs::file_size(part, ec) == 0 || ec) {
    fs::remove(part, ec);
    throw std::runtime_error(fmt::format("gnuplot wrote nothing to '{}': {}", part.string(), one_line(r.output)));
  }
  fs::rename(part, image, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(part, ignored);
    throw std::runtime_error(
        fmt::format("cannot rename '{}' to '{}': {}", part.string(), image.string(), ec.message()));
  }
}

bool gnuplot_available() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

}  // namespace studies
