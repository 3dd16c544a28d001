// The Table 2 study (the cases without baffles) beyond Table 3: every case's
// impact structure and wall loads, and its history figures.
#include <cmath>
#include <fmt/format.h>
#include "report_parts.hpp"

namespace studies::paper {

std::string impact_structure_table(const StudySummary& s, bool filtered) {
  std::string md = "\n### Impact structure and wall loads of every case\n\n";
  md += "The paper: at resonance P3 shows a single first peak, then double peaks at each impact; off resonance one "
        "smooth peak per impact; at 50% and 70% filling the double peak disappears and the peaks grow with filling. "
        "An impact is double when a second maximum stands clear of the first (docs/peaks.md).\n\n";
  const std::string kind = filtered ? "filtered" : "raw";
  md += md_row({"case", "θ0 / °", "ω / (rad·s⁻¹)", "filling", "status", "P3 impacts", "of them double (" + kind + ")",
                "P3 mean peak / Pa", "right-wall force mean peak / (N/m)", "bottom force mean peak / (N/m)"}) +
        md_rule(10);
  const std::string pre = filtered ? "_filtered" : "";
  for (const auto& r : s.rows) {
    const std::string name = r.value("case", std::string());
    if (!finished(r)) {
      md += md_row({name, "-", "-", "-", r.value("status", std::string()), "-", "-", "-", "-", "-"});
      continue;
    }
    auto cell = [&](const std::string& key) {
      const auto v = num(r, key);
      return v ? no_decimals(*v) : std::string("-");
    };
    md += md_row({name, shortest(num(r, "amplitude_deg").value_or(NAN)), shortest(num(r, "omega").value_or(NAN)),
                  num(r, "filling") ? fmt::format("{:.0f}%", 100 * *num(r, "filling")) : "-",
                  r.value("status", std::string()), cell("P3" + pre + "_peaks"), cell("P3" + pre + "_double_peaks"),
                  cell("P3" + pre + "_mean_peak"), cell("right" + pre + "_mean_peak"),
                  cell("bottom" + pre + "_mean_peak")});
  }
  return md;
}

std::string table2_figures(Writer& w, const StudySummary& s, const std::string& kind) {
  std::string md = "\n### P3 histories (" + kind + ")\n\n";
  for (double th : {4.0, 8.0}) {
    std::vector<std::string> cases;
    for (const PaperT3& p : kTable3)
      if (p.theta == th) cases.push_back(p.name);
    const auto fig = history_figure(
        w, s, "table2", cases, "probes.csv", "P3",
        fmt::format("P3 pressure, 30% filling, theta0 = {:g} deg ({})", th, kind), "p [Pa]",
        fmt::format("table2_p3_{:g}deg.png", th), [&](const std::string& c) {
          const json* r = s.row(c);
          return fmt::format("case {}, omega = {:g} rad/s", case_number(c), r ? num(*r, "omega").value_or(NAN) : NAN);
        });
    if (fig) md += fmt::format("![P3, {:g} deg]({})\n\n", th, *fig);
  }
  const auto fig = history_figure(w, s, "table2", {"case06", "case08", "case09"}, "loads.csv", "right",
                                  "Right-bulkhead force at resonance, 30/50/70% filling (" + kind + ")", "F [N/m]",
                                  "table2_right_filling.png", [&](const std::string& c) {
                                    const json* r = s.row(c);
                                    const auto f = r ? num(*r, "filling") : std::nullopt;
                                    return fmt::format("case {}, {:.0f}% filling", case_number(c), f ? 100 * *f : NAN);
                                  });
  if (fig) md += fmt::format("![right-bulkhead force by filling]({})\n\n", *fig);
  return md;
}

}  // namespace studies::paper
