// End-to-end checks of the slosh program: what an engineer sees for good and bad input.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string err, out;
};

fs::path tmpdir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("slosh-cli-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

Result slosh(const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string(SLOSH_BINARY) + " " + args + " >" + (dir / "stdout.txt").string() + " 2>" +
                          (dir / "stderr.txt").string();
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(dir / "stderr.txt"), slurp(dir / "stdout.txt")};
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
}

const char* kSmallScene = R"(
tank: {length: 0.6, height: 0.4}
fluid: {depth: 0.12}
resolution: {dx: 0.02}
time: {end: 0.3, dt: 1.5e-4}
motion: {type: roll, amplitude_deg: 5, omega: 4.0}
probes: [{name: P1, x: 0.57, y: 0.0}, {name: P3, x: 0.6, y: 0.1}]
gauges: [{name: G1, x: 0.05}]
output: {snapshot_every: 0.1, formats: [vtp, csv], probe_every: 0.005}
)";

}  // namespace

TEST_CASE("cli: run writes complete outputs and a summary", "[cli]") {
  const fs::path d = tmpdir("run");
  write(d / "s.yaml", kSmallScene);
  const Result r = slosh("run " + (d / "s.yaml").string() + " --out " + (d / "out").string() + " --no-progress", d);
  INFO(r.err);
  REQUIRE(r.code == 0);
  for (const char* f : {"probes.csv", "gauges.csv", "loads.csv", "summary.json", "snapshots/particles.pvd",
                        "snapshots/snap_00000.vtp", "snapshots/snap_00000.csv"})
    CHECK(fs::exists(d / "out" / f));
  for (const auto& e : fs::recursive_directory_iterator(d / "out")) CHECK(e.path().extension() != ".part");
  const std::string probes = slurp(d / "out" / "probes.csv");
  CHECK(probes.rfind("t,P1,P3\n", 0) == 0);
  CHECK(slurp(d / "out" / "loads.csv").rfind("t,left,right,bottom,top\n", 0) == 0);
  CHECK(slurp(d / "out" / "snapshots" / "snap_00000.csv").rfind("x,y,vx,vy,rho,p,kind\n", 0) == 0);
  const auto s = nlohmann::json::parse(slurp(d / "out" / "summary.json"));
  for (const char* k : {"particles", "steps", "wall_seconds", "particle_steps_per_second", "status"})
    CHECK(s.contains(k));
  CHECK(s["status"] == "completed");
  CHECK(s["steps"].get<long>() >= 2000);
  // The largest fluid speed: the rolling tank carries the water (the walls
  // move at ~0.04 m/s 0.3 s in), far below the c0 / 10 the weakly
  // compressible model assumes.
  const auto& h = s["health"];
  CHECK(h["max_speed"].get<double>() > 0.005);
  CHECK(h["max_speed_over_c0"].get<double>() < 0.1);
  CHECK(h["max_speed_over_c0"].get<double>() == Approx(h["max_speed"].get<double>() / 25.0));
  fs::remove_all(d);
}

TEST_CASE("cli: a malformed scene is one line naming the field, with no output", "[cli]") {
  const fs::path d = tmpdir("bad");
  std::string bad = kSmallScene;
  bad.replace(bad.find("dx: 0.02"), 8, "dx: -0.02");
  write(d / "bad.yaml", bad);
  const Result r = slosh("run " + (d / "bad.yaml").string() + " --out " + (d / "out").string(), d);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Catch::Contains("resolution.dx") && Catch::Contains("-0.02"));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}

TEST_CASE("cli: an oversized time step and an unknown --set key are refused", "[cli]") {
  const fs::path d = tmpdir("dt");
  write(d / "s.yaml", kSmallScene);
  Result r = slosh("run " + (d / "s.yaml").string() + " --out " + (d / "out").string() + " --set time.dt=1e-3", d);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Catch::Contains("time.dt") && Catch::Contains("CFL"));
  r = slosh("run " + (d / "s.yaml").string() + " --out " + (d / "out").string() + " --set tank.lenght=2", d);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Catch::Contains("tank.lenght"));
  CHECK_FALSE(fs::exists(d / "out"));
  fs::remove_all(d);
}

TEST_CASE("cli: an unwritable output folder is refused before any work", "[cli]") {
  const fs::path d = tmpdir("unwritable");
  write(d / "s.yaml", kSmallScene);
  write(d / "afile", "x");
  const Result r = slosh("run " + (d / "s.yaml").string() + " --out " + (d / "afile" / "out").string(), d);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Catch::Contains("output folder"));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  fs::remove_all(d);
}

TEST_CASE("cli: peaks re-measures a finished run at other cut-offs", "[cli][peaks]") {
  const fs::path d = tmpdir("peaks");
  // One impact per 1 s period: a 0.02 s spike of 1000 Pa on a 100 Pa base at
  // t = 0.5, 1.5, 2.5, 3.5 s, and a smooth column that no filter changes much.
  std::string probes = "t,P3,Q\n", loads = "t,right\n";
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * 1e-3, ph = t - std::floor(t);
    const double spike = std::abs(ph - 0.5) < 0.01 ? 1000.0 : 100.0;
    probes += fmt::format("{},{},{}\n", t, spike, 100.0 + 50.0 * std::sin(2 * M_PI * (t - 0.25)));
    loads += fmt::format("{},{}\n", t, 0.0);
  }
  write(d / "probes.csv", probes);
  write(d / "loads.csv", loads);
  write(d / "summary.json", R"({"excitation_period": 1.0})");
  const auto r = slosh("peaks " + d.string() + " --column P3 Q --filter-hz 0 5", d);
  INFO(r.err << r.out);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("| P3 | raw | 1000 | 1000, 1000, 1000, 1000 |"));
  CHECK_THAT(r.out, Catch::Contains("| Q | raw | 150 |"));
  // a 20 ms spike through a 5 Hz filter keeps a small fraction of its height
  CHECK_THAT(r.out, !Catch::Contains("| P3 | 5 Hz | 1000 |"));
  const auto bad = slosh("peaks " + d.string() + " --column nope", d);
  CHECK(bad.code != 0);
  CHECK_THAT(bad.err, Catch::Contains("--column nope"));
}
