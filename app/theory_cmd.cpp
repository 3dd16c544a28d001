// slosh theory: linear potential-flow pressures of a rolling scene's probes.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <fmt/format.h>

#include "commands.hpp"
#include "studies/linear_roll.hpp"
#include "subcommand.hpp"

namespace slosh {

namespace {

struct TheoryArgs {
  std::string scene, case_name, csv;
  std::vector<std::string> overrides;
  int modes = 60;
  double damping = 0.0;
};

void add_theory_options(CLI::App& sub, TheoryArgs& a) {
  add_scene_argument(sub, a.scene, "scene or study YAML file (a rolling tank filled to a depth)");
  add_case_option(sub, a.case_name);
  add_set_option(sub, a.overrides);
  sub.add_option("--modes", a.modes, "natural modes kept")->check(CLI::PositiveNumber);
  sub.add_option("--damping", a.damping, "modal damping ratio zeta of every mode (0: none; docs/validation.md)")
      ->check(CLI::Range(0.0, 0.99));
  sub.add_option("--csv", a.csv, "also write t and each probe's pressure here");
}

// The theory's input from a rolling scene filled to a depth; throws for any other.
studies::LinearRollInput roll_input(const geometry::Scene& s, int modes, double damping) {
  if (s.motion.type != geometry::MotionKind::roll)
    throw std::invalid_argument(
        fmt::format("motion.type = {}: linear roll theory needs 'roll'", geometry::to_string(s.motion.type)));
  if (!s.fluid.depth)
    throw std::invalid_argument("fluid.depth: linear roll theory needs a filling depth, not fluid blocks");
  if (s.motion.ramp > 0)
    throw std::invalid_argument(fmt::format(
        "motion.ramp = {}: the linear theory here is the impulsive start from rest; it does not model a ramp",
        s.motion.ramp));
  if (!s.baffles.empty())
    fmt::print(stderr, "slosh theory: the scene's {} baffle(s) are ignored: the theory is of the bare tank\n",
               s.baffles.size());
  studies::LinearRollInput in;
  in.length = s.tank.length;
  in.height = s.tank.height;
  in.depth = *s.fluid.depth;
  in.theta0_deg = s.motion.amplitude_deg;
  in.omega = s.motion.omega;
  in.phase_deg = s.motion.phase_deg;
  if (s.motion.centre) {
    in.centre_x = (*s.motion.centre)[0];
    in.centre_y = (*s.motion.centre)[1];
  } else {
    in.centre_x = s.tank.length / 2;
    in.centre_y = s.tank.height / 2;
  }
  in.g = s.physics.g;
  in.rho = s.physics.rho0;
  in.t_end = s.time.end;
  in.modes = modes;
  in.damping = damping;
  return in;
}

// t and each probe's pressure, every tenth sample. Written only once it is
// complete: no half file on a bad path.
void write_theory_csv(const studies::LinearRollResult& r, const std::string& csv) {
  const std::filesystem::path tmp = csv + ".partial";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error(fmt::format("--csv {}: cannot write", csv));
    f << "t";
    for (const auto& p : r.probes) f << "," << p.name;
    for (const auto& p : r.probes) f << "," << p.name << "_steady";
    f << "\n";
    for (std::size_t k = 0; k < r.t.size(); k += 10) {
      f << fmt::format("{:.5f}", r.t[k]);
      for (const auto& p : r.probes) f << fmt::format(",{:.3f}", p.p[k]);
      for (const auto& p : r.probes) f << fmt::format(",{:.3f}", p.p_steady[k]);
      f << "\n";
    }
    if (!f) throw std::runtime_error(fmt::format("--csv {}: write failed", csv));
  }
  std::filesystem::rename(tmp, csv);
}

void print_theory(const studies::LinearRollInput& in, const studies::LinearRollResult& r) {
  const double w1 = studies::natural_frequency(in);
  fmt::print("linear potential-flow roll response ({} modes, modal damping ratio {}): theta0 {} deg, omega {} rad/s "
             "(omega_1 = {:.3f}), D = {} m, {} s\n",
             in.modes, in.damping, in.theta0_deg, in.omega, w1, in.depth, in.t_end);
  fmt::print("  from rest: the impulsive start, as the SPH scenes start; steady: the periodic state a long forcing "
             "settles to once damping has removed the free modes\n");
  if (std::abs(in.omega / w1 - 1.0) < 0.15)
    fmt::print("  near resonance: the linear response grows large (without bound undamped); the numbers are not a prediction\n");
  fmt::print("| probe | quasi-static / Pa | steady periodic max / Pa | from rest: mean of the per-period maxima / Pa | "
             "per-period maxima / Pa |\n|---|---|---|---|---|\n");
  for (const auto& p : r.probes) {
    double mean = 0;
    for (double v : p.period_max) mean += v;
    mean = p.period_max.empty() ? 0.0 : mean / static_cast<double>(p.period_max.size());
    std::string list;
    for (double v : p.period_max) list += fmt::format("{}{:.0f}", list.empty() ? "" : ", ", v);
    fmt::print("| {} | {:.0f} | {:.0f} | {:.0f} | {} |\n", p.name, p.quasi_static, p.steady_max, mean, list);
  }
}

int cmd_theory(const TheoryArgs& a) {
  const geometry::Scene s = load_scene_or_case(a.scene, a.case_name, a.overrides);
  const studies::LinearRollInput in = roll_input(s, a.modes, a.damping);
  std::vector<studies::LinearRollProbe> probes;
  for (const auto& p : s.probes) probes.push_back({p.name, p.x, p.y, {}, {}, 0.0, {}, 0.0});
  if (probes.empty()) throw std::invalid_argument("probes: the scene has none");
  const auto r = studies::linear_roll(in, probes);
  if (!a.csv.empty()) write_theory_csv(r, a.csv);
  print_theory(in, r);
  return 0;
}

}  // namespace

Subcommand theory_subcommand() {
  return make_subcommand("theory", "linear potential-flow pressures at a rolling scene's probes (no SPH)", add_theory_options, cmd_theory);
}

}  // namespace slosh
