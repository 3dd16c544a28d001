// slosh bench: particle-steps per second, thread scaling, phase shares and
// memory per particle (docs/performance.md). A benchmark, not a test: it
// reports rates and ratios, and asserts nothing.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include "commands.hpp"
#include "geometry/build.hpp"
#include "geometry/scene.hpp"
#include "sph/solver.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

struct BenchArgs {
  std::string scene;
  long steps = 400;
  int repeat = 3;
  std::vector<int> threads = {1, 2};
  std::string json;
  bool scaling = false;  // also time tanks of 1e3 .. 1e6 particles
  double warm = 0.0;     // time case 1 from the state at this simulated time (s)
};

void add_bench_options(CLI::App& sub, BenchArgs& a) {
  sub.add_option("--scene", a.scene, "scene to time (default: the paper's case 1)");
  sub.add_option("--steps", a.steps, "steps per repetition")->check(CLI::PositiveNumber);
  sub.add_option("--repeat", a.repeat, "repetitions (the median is reported)")->check(CLI::PositiveNumber);
  sub.add_option("--threads-list", a.threads, "thread counts to time");
  sub.add_option("--json", a.json, "also write the results as JSON here");
  sub.add_flag("--scaling", a.scaling, "also time tanks of about 1e3 to 1e6 particles");
  sub.add_option("--warm", a.warm, "time case 1 from its sloshing state at this simulated time, s")
      ->check(CLI::NonNegativeNumber);
}

// Resident memory of this process in bytes (Linux /proc/self/statm).
double resident_bytes() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return static_cast<double>(resident) * 4096.0;
}

struct Sample {
  std::size_t particles = 0, fluid = 0;
  double rate = 0;              // median particle-steps per second
  std::vector<double> rates;
  sph::PhaseTimes share{};      // fraction of the step per phase (last repetition)
  double bytes_per_particle = 0;
};

// Time `steps` steps of the scene. With a warm state given, each repetition
// starts from a copy of it (a sloshing liquid, not the tank at rest).
Sample time_scene(const geometry::Scene& scene, int threads, long steps, int repeat, const sph::Solver* warm = nullptr) {
  omp_set_num_threads(threads);
  Sample s;
  for (int rep = 0; rep < repeat; ++rep) {
    const double before_build = resident_bytes();
    sph::Solver solver = warm ? *warm : sph::Solver(geometry::build_problem(scene));
    for (int k = 0; k < 5; ++k) solver.step();  // first sorts and page faults out of the timing
    // Memory is measured on a fresh build only: a copy of a warm state reuses freed pages.
    s.bytes_per_particle = warm ? 0.0 : (resident_bytes() - before_build) / static_cast<double>(solver.particle_count());
    s.particles = solver.particle_count();
    s.fluid = solver.fluid().size();
    const sph::PhaseTimes b = solver.phase_times();
    const double t0 = omp_get_wtime();
    for (long k = 0; k < steps; ++k) solver.step();
    const double el = omp_get_wtime() - t0;
    s.rates.push_back(static_cast<double>(steps) * static_cast<double>(s.particles) / el);
    const sph::PhaseTimes& e = solver.phase_times();
    s.share.neighbours = (e.neighbours - b.neighbours) / el;
    s.share.wall_pressure = (e.wall_pressure - b.wall_pressure) / el;
    s.share.fluid_forces = (e.fluid_forces - b.fluid_forces) / el;
    s.share.integration = (e.integration - b.integration) / el;
    s.share.shepard = (e.shepard - b.shepard) / el;
    s.share.motion = (e.motion - b.motion) / el;
  }
  std::vector<double> r = s.rates;
  std::sort(r.begin(), r.end());
  s.rate = r[r.size() / 2];
  return s;
}

nlohmann::json to_json(const Sample& s, int threads) {
  return {{"threads", threads},
          {"particles", s.particles},
          {"fluid_particles", s.fluid},
          {"fluid_particle_steps_per_second", s.rate * static_cast<double>(s.fluid) / static_cast<double>(s.particles)},
          {"particle_steps_per_second", s.rate},
          {"all_rates", s.rates},
          {"bytes_per_particle", s.bytes_per_particle},
          {"phase_share",
           {{"motion", s.share.motion},
            {"neighbours", s.share.neighbours},
            {"wall_pressure", s.share.wall_pressure},
            {"fluid_forces", s.share.fluid_forces},
            {"integration", s.share.integration},
            {"shepard", s.share.shepard}}}};
}

void print_row(const char* label, int threads, const Sample& s, double base) {
  const std::string bytes = s.bytes_per_particle > 0 ? fmt::format("{:.0f}", s.bytes_per_particle) : "-";
  std::printf("%-10s %7d %10zu %12.4g %8.2f %9s   %3.0f%% %3.0f%% %3.0f%% %3.0f%% %3.0f%% %3.0f%%\n", label, threads,
              s.particles, s.rate, base > 0 ? s.rate / base : 1.0, bytes.c_str(), 100 * s.share.motion,
              100 * s.share.neighbours, 100 * s.share.wall_pressure, 100 * s.share.fluid_forces,
              100 * s.share.integration, 100 * s.share.shepard);
  std::fflush(stdout);
}

// Case 1 at each thread count, from rest or from its sloshing state.
void time_case01(const geometry::Scene& scene, const BenchArgs& a, nlohmann::json& out) {
  std::optional<sph::Solver> warm;
  if (a.warm > 0) {
    // Advance case 1 into sloshing once; every timing starts from this state.
    warm.emplace(geometry::build_problem(scene));
    while (warm->time() < a.warm) warm->step();
    out["warm_time"] = a.warm;
  }
  double base = 0;
  for (int nt : a.threads) {
    const Sample s = time_scene(scene, nt, a.steps, a.repeat, warm ? &*warm : nullptr);
    if (base == 0) base = s.rate;
    print_row(a.warm > 0 ? "case01*" : "case01", nt, s, base);
    out["case01"].push_back(to_json(s, nt));
  }
}

// The same tank and filling at the spacing that gives about `target` particles.
geometry::Scene scaled_scene(const geometry::Scene& scene, double target) {
  geometry::Scene g = scene;
  // particles ~ (L + 8dx)(H + 8dx)/dx^2 - (L H - fluid): solve roughly for dx
  const double area = g.tank.length * g.tank.height;
  double dx = std::sqrt(area / target);
  for (int it = 0; it < 30; ++it) {
    const double n_wall = ((g.tank.length + 2 * g.tank.wall_layers * dx) * (g.tank.height + 2 * g.tank.wall_layers * dx) - area) / (dx * dx);
    const double n_fluid = g.tank.length * g.fluid.depth.value_or(0.12) / (dx * dx);
    dx *= std::sqrt((n_wall + n_fluid) / target);
  }
  g.dx = dx;
  g.time.dt = 0.9 * g.time.cfl * g.physics.h_factor * dx / g.physics.c0;
  return g;
}

// Per thread count, the scaling tanks' (fluid, dummy, seconds per step).
using CostPoints = std::vector<std::vector<std::array<double, 3>>>;

// Tanks of about 1e3 to 1e6 particles at each thread count. Steps per size
// keep each timing to a few seconds.
CostPoints time_scaling(const geometry::Scene& scene, const BenchArgs& a, nlohmann::json& out) {
  CostPoints fit(a.threads.size());
  for (double target : {1e3, 1e4, 1e5, 1e6}) {
    const geometry::Scene g = scaled_scene(scene, target);
    const long steps = std::max<long>(5, static_cast<long>(3e7 / target));
    double base_t = 0;
    for (std::size_t ti = 0; ti < a.threads.size(); ++ti) {
      const int nt = a.threads[ti];
      const Sample s = time_scene(g, nt, steps, target >= 1e6 ? 1 : a.repeat);
      const double nf = static_cast<double>(s.fluid), nw = static_cast<double>(s.particles - s.fluid);
      fit[ti].push_back({nf, nw, static_cast<double>(s.particles) / s.rate});
      if (base_t == 0) base_t = s.rate;
      print_row(fmt::format("{:.0e}", target).c_str(), nt, s, base_t);
      nlohmann::json j = to_json(s, nt);
      j["dx"] = g.dx;
      j["steps"] = steps;
      out["scaling"].push_back(j);
    }
  }
  return fit;
}

// A least-squares fit t = a N_fluid + b N_dummy, each row weighted by 1/t so
// the misfit is relative, and its worst relative misfit.
struct CostFit {
  double per_fluid = 0, per_dummy = 0, worst = 0;
};

CostFit fit_costs(const std::vector<std::array<double, 3>>& v) {
  double s00 = 0, s01 = 0, s11 = 0, r0 = 0, r1 = 0;
  for (const auto& e : v) {
    const double w = 1.0 / (e[2] * e[2]);
    s00 += w * e[0] * e[0]; s01 += w * e[0] * e[1]; s11 += w * e[1] * e[1];
    r0 += w * e[0] * e[2]; r1 += w * e[1] * e[2];
  }
  const double det = s00 * s11 - s01 * s01;
  CostFit f;
  f.per_fluid = (r0 * s11 - r1 * s01) / det;
  f.per_dummy = (s00 * r1 - s01 * r0) / det;
  for (const auto& e : v) f.worst = std::max(f.worst, std::abs(f.per_fluid * e[0] + f.per_dummy * e[1] - e[2]) / e[2]);
  return f;
}

// Is one step linear in the particle counts? The cost per particle-step from
// the smallest to the largest tank, counting all particles and fluid
// particles only, and the fit: dummies cost far less than fluid, and the
// small tanks are mostly dummies.
void report_linearity(const BenchArgs& a, const CostPoints& points, nlohmann::json& out) {
  for (std::size_t ti = 0; ti < a.threads.size(); ++ti) {
    const auto& v = points[ti];
    if (v.size() < 2) continue;
    const auto& lo = v.front();
    const auto& hi = v.back();
    const double all = (hi[2] / (hi[0] + hi[1])) / (lo[2] / (lo[0] + lo[1]));
    const double per_fluid = (hi[2] / hi[0]) / (lo[2] / lo[0]);
    const CostFit f = fit_costs(v);
    std::printf("%d threads: cost per particle-step, largest / smallest tank: %.2f (all particles), %.2f (fluid "
                "particles); step = %.3g s x N_fluid + %.3g s x N_dummy, worst misfit %.0f%%\n",
                a.threads[ti], all, per_fluid, f.per_fluid, f.per_dummy, 100 * f.worst);
    out["linear_fit"].push_back({{"threads", a.threads[ti]},
                                 {"cost_ratio_all_particles", all},
                                 {"cost_ratio_fluid_particles", per_fluid},
                                 {"seconds_per_fluid_particle_step", f.per_fluid},
                                 {"seconds_per_dummy_particle_step", f.per_dummy},
                                 {"worst_relative_misfit", f.worst}});
  }
}

int cmd_bench(const BenchArgs& a) {
  const std::string file = a.scene.empty() ? source_root() + "/studies/paper/case01.yaml" : a.scene;
  geometry::Scene scene = geometry::load_scene(file);
  scene.time.end = 1e9;  // the benchmark decides how many steps
  nlohmann::json out;
  out["scene"] = file;
  out["steps"] = a.steps;
  out["repeat"] = a.repeat;
  std::printf("%-10s %7s %10s %12s %8s %9s   phase shares: motion neighbours wall-p fluid integrate shepard\n",
              "case", "threads", "particles", "p-steps/s", "ratio", "B/part");
  time_case01(scene, a, out);
  if (a.scaling) report_linearity(a, time_scaling(scene, a, out), out);
  if (a.warm > 0) std::printf("case01*: timed from the sloshing state at t = %g s\n", a.warm);
  if (!a.json.empty()) {
    std::ofstream f(a.json);
    f << out.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

Subcommand bench_subcommand() {
  return make_subcommand("bench", "particle-steps per second on case 1 at 1 and 2 threads", add_bench_options,
                         cmd_bench);
}

}  // namespace slosh
