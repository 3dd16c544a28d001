#include "theory_cmd.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <fmt/format.h>

#include "commands.hpp"
#include "studies/linear_roll.hpp"

namespace slosh {

void add_theory_options(CLI::App& sub, TheoryArgs& a) {
  sub.add_option("scene", a.scene, "scene or study YAML file (a rolling tank filled to a depth)")
      ->required()
      ->check(CLI::ExistingFile);
  sub.add_option("--case", a.case_name, "case of a study file");
  sub.add_option("--set", a.overrides, "override a scene key: key.path=value (repeatable)");
  sub.add_option("--modes", a.modes, "natural modes kept")->check(CLI::PositiveNumber);
  sub.add_option("--csv", a.csv, "also write t and each probe's pressure here");
}

int cmd_theory(const TheoryArgs& a) {
  const geometry::Scene s = load_scene_or_case(a.scene, a.case_name, a.overrides);
  if (s.motion.type != geometry::MotionKind::roll)
    throw std::invalid_argument(
        fmt::format("motion.type = {}: linear roll theory needs 'roll'", geometry::to_string(s.motion.type)));
  if (!s.fluid.depth)
    throw std::invalid_argument("fluid.depth: linear roll theory needs a filling depth, not fluid blocks");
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
  in.modes = a.modes;
  std::vector<studies::LinearRollProbe> probes;
  for (const auto& p : s.probes) probes.push_back({p.name, p.x, p.y, {}, {}, 0.0});
  if (probes.empty()) throw std::invalid_argument("probes: the scene has none");
  // Write the CSV only once it is complete: no half file on a bad path.
  const auto r = studies::linear_roll(in, probes);
  if (!a.csv.empty()) {
    const std::filesystem::path tmp = a.csv + ".partial";
    {
      std::ofstream f(tmp);
      if (!f) throw std::runtime_error(fmt::format("--csv {}: cannot write", a.csv));
      f << "t";
      for (const auto& p : r.probes) f << "," << p.name;
      f << "\n";
      for (std::size_t k = 0; k < r.t.size(); k += 10) {
        f << fmt::format("{:.5f}", r.t[k]);
        for (const auto& p : r.probes) f << fmt::format(",{:.3f}", p.p[k]);
        f << "\n";
      }
      if (!f) throw std::runtime_error(fmt::format("--csv {}: write failed", a.csv));
    }
    std::filesystem::rename(tmp, a.csv);
  }
  const double w1 = studies::natural_frequency(in);
  fmt::print("linear potential-flow roll response from rest, no damping ({} modes): theta0 {} deg, omega {} rad/s "
             "(omega_1 = {:.3f}), D = {} m, {} s\n",
             in.modes, in.theta0_deg, in.omega, w1, in.depth, in.t_end);
  if (std::abs(in.omega / w1 - 1.0) < 0.15)
    fmt::print("  near resonance: the undamped linear response grows without bound; the numbers are not a prediction\n");
  fmt::print("| probe | quasi-static / Pa | mean of the per-period maxima / Pa | per-period maxima / Pa |\n|---|---|---|---|\n");
  for (const auto& p : r.probes) {
    double mean = 0;
    for (double v : p.period_max) mean += v;
    mean = p.period_max.empty() ? 0.0 : mean / static_cast<double>(p.period_max.size());
    std::string list;
    for (double v : p.period_max) list += fmt::format("{}{:.0f}", list.empty() ? "" : ", ", v);
    fmt::print("| {} | {:.0f} | {:.0f} | {} |\n", p.name, p.quasi_static, mean, list);
  }
  return 0;
}

}  // namespace slosh
