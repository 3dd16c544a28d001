#pragma once
// Shared helpers of the test files.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>
#include "geometry/scene.hpp"

namespace test_support {

// A fresh directory per use, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& prefix = "slosh_test_") {
    static std::atomic<int> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path = std::filesystem::temp_directory_path() /
           (prefix + std::to_string(::getpid()) + "_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path / name; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path / name;
    std::ofstream(p) << text;
    return p;
  }
};

// A small rolling tank: 0.6 x 0.4 m, 0.1 m of water, resonant roll, coarse
// (the convergence and time-step tests).
inline const std::string kSmallRollingScene = R"(
name: small
tank: {length: 0.6, height: 0.4}
fluid: {depth: 0.1}
resolution: {dx: 0.03}
time: {end: 3.0, dt: 2.5e-4}
motion: {type: roll, amplitude_deg: 8, omega: 4.97}
probes: [{name: P1, x: 0.57, y: 0.0}]
output: {snapshot_every: 0, probe_every: 1.0e-3}
)";

// Three tiny cases (about 0.5 s each): two peaks per record at omega = 8,
// one with a baffle so that baffle loads and material enter the summary.
inline const char* const kTinyStudy = R"(study: tiny
base:
  tank: {length: 0.6, height: 0.4}
  fluid: {depth: 0.12}
  resolution: {dx: 0.03}
  time: {end: 1.2, dt: 2.5e-4}
  motion: {type: roll, amplitude_deg: 8, omega: 8.0}
  probes: [{name: P1, x: 0.57, y: 0.0}, {name: P3, x: 0.6, y: 0.06}]
  output: {probe_every: 0.005}
cases:
  a: {}
  b: {motion: {amplitude_deg: 4}}
  c: {baffles: [{type: vertical, x: 0.3, height: 0.09, thickness: 0.09}]}
)";

// A scene from YAML text with key=value overrides applied (relative paths
// from the current folder), and the one-line error it gives, "" when none.
inline geometry::Scene scene_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  YAML::Node doc = YAML::Load(text);
  geometry::apply_overrides(doc, overrides);
  return geometry::parse_scene(doc, std::filesystem::current_path());
}
inline std::string scene_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    (void)scene_of(text, overrides);
  } catch (const geometry::SceneError& e) {
    return e.what();
  }
  return "";
}

// A file's bytes.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What the slosh program did: its exit status (-1: killed by a signal) and output.
struct Cli {
  int code = -1;
  std::string out, err;
};

// The slosh program with arguments, stdout and stderr captured in logs/;
// prefix goes before the program (environment assignments, or setpriv).
// `binary` is another copy of the program (one another user can reach).
inline Cli slosh_cli(const std::string& args, const std::filesystem::path& logs, const std::string& prefix = "",
                     const std::filesystem::path& binary = SLOSH_BINARY) {
  const std::filesystem::path o = logs / "stdout.txt", e = logs / "stderr.txt";
  const std::string cmd = prefix + " " + binary.string() + " " + args + " >" + o.string() + " 2>" + e.string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(o), slurp(e)};
}

// The names in a folder, sorted: what a writer left behind.
inline std::vector<std::string> dir_entries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace test_support
