// slosh theory: linear potential-flow pressures of a rolling scene's probes.
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <fmt/format.h>

#include "commands.hpp"
#include "geometry/build.hpp"
#include "geometry/sea_state.hpp"
#include "studies/events.hpp"
#include "studies/extremes.hpp"
#include "studies/linear_roll.hpp"
#include "studies/load_stats.hpp"
#include "studies/run.hpp"
#include "studies/spectrum.hpp"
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

// The theory's input from the scene (studies::linear_roll_input), with the
// command's modes and damping; the scene's baffles are said to be ignored.
studies::LinearRollInput roll_input(const geometry::Scene& s, int modes, double damping) {
  studies::LinearRollInput in = studies::linear_roll_input(s);
  if (!s.baffles.empty())
    fmt::print(stderr, "slosh theory: the scene's {} baffle(s) are ignored: the theory is of the bare tank\n",
               s.baffles.size());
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
    const bool steady = !r.probes.empty() && !r.probes[0].p_steady.empty();
    if (steady)
      for (const auto& p : r.probes) f << "," << p.name << "_steady";
    f << "\n";
    for (std::size_t k = 0; k < r.t.size(); k += 10) {
      f << fmt::format("{:.5f}", r.t[k]);
      for (const auto& p : r.probes) f << fmt::format(",{:.3f}", p.p[k]);
      if (steady)
        for (const auto& p : r.probes) f << fmt::format(",{:.3f}", p.p_steady[k]);
      f << "\n";
    }
    if (!f) throw std::runtime_error(fmt::format("--csv {}: write failed", csv));
  }
  std::filesystem::rename(tmp, csv);
}

// The same statistics as the SPH run of the scene (docs/peaks.md): its
// impact peaks over its window for a periodic roll, its impact events and
// design values for an irregular one; and the response spectrum's peak
// against the first natural frequency.
void print_statistics(const geometry::Scene& s, const studies::LinearRollInput& in,
                      const studies::LinearRollResult& r) {
  const double w1 = studies::natural_frequency(in);
  const bool irregular = s.motion.type == geometry::MotionKind::irregular;
  const double period = studies::excitation_period(s);
  if (irregular) {
    const studies::EventOptions eo = studies::event_options(s);
    const studies::ExtremeSettings xs = studies::extreme_settings(s);
    fmt::print("\nas the SPH run measures it: impact events from t = {:.3g} s (threshold mean + {} sd, separation {:.3g} s), "
               "MPM in {} h ({}), of the {} history\n",
               eo.t_min, eo.threshold_sd, eo.separation, xs.exposure_hours,
               xs.lambda == 1 ? "model scale" : fmt::format("full scale, lambda {}", xs.lambda),
               s.peak_filter_hz > 0 ? "filtered" : "raw");
    fmt::print("| probe | events | largest / Pa | Weibull MPM [95 %] / Pa | GPD MPM [95 %] / Pa |\n|---|---|---|---|---|\n");
    for (const auto& p : r.probes) {
      const studies::EventSummary ev = studies::summarise_events(r.t, p.p, eo, s.peak_filter_hz);
      const studies::EventRecord* rec = ev.record(true);
      const studies::ColumnExtremes e =
          studies::column_extremes(p.name, studies::Quantity::pressure, ev.filtered.has_value(), {*rec}, xs);
      auto mpm = [](const std::optional<studies::DesignValues>& d) {
        if (!d || !d->mpm) return std::string("-");
        return fmt::format("{:.0f} [{:.0f}, {}]", d->mpm->value, d->mpm->lo,
                           std::isfinite(d->mpm->hi) ? fmt::format("{:.0f}", d->mpm->hi) : "unbounded");
      };
      fmt::print("| {} | {} | {:.0f} | {} | {} |\n", p.name, rec->events.size(), e.max_observed,
                 e.reason.empty() ? mpm(e.weibull) : e.reason, mpm(e.gpd));
    }
  } else if (period > 0) {
    const studies::PeakSettings ps = studies::peak_settings(s);
    fmt::print("\nas the SPH run measures it: impact peaks from t = {:.3g} s, mean (max) of the {} history\n",
               ps.window_start(period), ps.filter_hz > 0 ? "filtered" : "raw");
    fmt::print("| probe | peaks | mean impact peak / Pa | max / Pa | steady-state change of the last periods |\n|---|---|---|---|---|\n");
    for (const auto& p : r.probes) {
      const studies::PeakSummary sum = studies::summarise_peaks(r.t, p.p, period, ps);
      const studies::PeakStats* st = sum.stats(true);
      fmt::print("| {} | {} | {:.0f} | {:.0f} | {} |\n", p.name, st->peaks.size(), st->mean_peak, st->max_peak,
                 sum.steady.change ? fmt::format("{:.1f} %", 100 * *sum.steady.change) : "-");
    }
  }
  // The response spectrum: where the energy sits against omega_1.
  if (r.t.size() > 64) {
    const double dt = r.t[1] - r.t[0];
    const double seg = std::min(r.t.back() / 4, std::max(20 * 2 * M_PI / w1, r.t.back() / 16));
    fmt::print("\nresponse spectrum (Welch, {:.3g} s segments): omega_1 = {:.3f} rad/s\n", seg, w1);
    fmt::print("| probe | spectral peak / (rad/s) | variance within 15 % of omega_1 |\n|---|---|---|\n");
    bool resonant = false;
    for (const auto& p : r.probes) {
      // From the window on: the start from rest is not the response to the sea.
      const double t0 = irregular ? studies::event_window_start(s) : 0.0;
      std::vector<double> x;
      for (std::size_t k = 0; k < r.t.size(); ++k)
        if (r.t[k] >= t0) x.push_back(p.p[k]);
      const studies::SpectrumEstimate e = studies::welch(x, dt, seg);
      double near = 0, all = 0;
      for (std::size_t k = 0; k < e.omega.size(); ++k) {
        all += e.density[k];
        if (std::abs(e.omega[k] / w1 - 1) < 0.15) near += e.density[k];
      }
      fmt::print("| {} | {:.3f} | {:.0f} % |\n", p.name, e.peak_omega(), all > 0 ? 100 * near / all : 0.0);
      resonant = resonant || (all > 0 && near / all > 0.5);
    }
    if (resonant && in.damping == 0 && !(in.omega > 0))
      fmt::print("  undamped, with most of the response at omega_1: nothing removes the energy the sea puts into mode 1, "
                 "so the linear response grows without bound over the record; give --damping (modal damping of "
                 "sloshing is of order 0.01-0.05) for numbers to compare\n");
  }
}

void print_theory(const geometry::Scene& s, const studies::LinearRollInput& in, const studies::LinearRollResult& r) {
  const double w1 = studies::natural_frequency(in);
  const bool sine = in.omega > 0;
  if (sine)
    fmt::print("linear potential-flow roll response ({} modes, modal damping ratio {}): theta0 {} deg, omega {} rad/s "
               "(omega_1 = {:.3f}), D = {} m, {} s{}\n",
               in.modes, in.damping, in.theta0_deg, in.omega, w1, in.depth, in.t_end,
               in.motion ? fmt::format(", ramped over {} periods", s.motion.ramp) : "");
  else
    fmt::print("linear potential-flow roll response ({} modes, modal damping ratio {}) to the scene's {} motion "
               "(omega_1 = {:.3f}), D = {} m, {} s, integrated from rest\n",
               in.modes, in.damping, geometry::to_string(s.motion.type), w1, in.depth, in.t_end);
  if (sine) {
    fmt::print("  from rest: the start the SPH scene makes{}; steady: the periodic state a long forcing "
               "settles to once damping has removed the free modes\n",
               in.motion ? " (the ramp, which leaves a free mode undamped)" : " (impulsive)");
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
  print_statistics(s, in, r);
}

int cmd_theory(const TheoryArgs& a) {
  const geometry::Scene s = load_scene_or_case(a.scene, a.case_name, a.overrides);
  const studies::LinearRollInput in = roll_input(s, a.modes, a.damping);
  std::vector<studies::LinearRollProbe> probes;
  for (const auto& p : s.probes) probes.push_back({p.name, p.x, p.y, {}, {}, 0.0, {}, 0.0});
  if (probes.empty()) throw std::invalid_argument("probes: the scene has none");
  const auto r = studies::linear_roll(in, probes);
  if (!a.csv.empty()) write_theory_csv(r, a.csv);
  print_theory(s, in, r);
  return 0;
}

}  // namespace

Subcommand theory_subcommand() {
  return make_subcommand("theory", "linear potential-flow pressures at a rolling scene's probes, any roll motion (no SPH)", add_theory_options, cmd_theory);
}

}  // namespace slosh
