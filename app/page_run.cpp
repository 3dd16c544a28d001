// The run page (slosh run's folder): the run, its impact peaks, its histories
// and its last snapshot.
#include <fmt/format.h>
#include "commands.hpp"
#include "report_pages.hpp"

namespace slosh::pages {

using html::Row;

void run_page(Report& r) {
  const json s = read_json(r.dir / "summary.json");
  r.page = html::Page(fmt::format("Run {}", s.value("scene", "")));
  r.page.h2("The run", "answer");
  r.page.para(fmt::format("Status {}; {} particles ({} fluid), {} steps to t = {} s in {} s ({} particle-steps/s at {} "
                          "threads); motion {}.",
                          s.value("status", ""), s.value("particles", 0), s.value("fluid_particles", 0), s.value("steps", 0),
                          num(s.value("t_end", 0.0)), num(s.value("wall_seconds", 0.0)),
                          num(s.value("particle_steps_per_second", 0.0)), s.value("threads", 0), s.value("motion", "")),
              "answer");
  std::vector<Row> rows;
  for (const char* group : {"probes", "loads"})
    if (s.contains(group))
      for (const auto& [name, pk] : s[group].items()) {
        if (!pk.is_object() || !pk.contains("filtered")) continue;
        const json& f = pk["filtered"];
        Row row;
        row.cells = {{name, ""}, {std::to_string(f["peaks"].size()), "num"}, ncell(f.value("mean_peak", json(nullptr))),
                     ncell(f.value("max_peak", json(nullptr))), ncell(f.value("largest", json(nullptr)))};
        rows.push_back(row);
      }
  r.page.h2("Impact peaks (filtered, docs/peaks.md)", "peaks");
  r.page.table({"history", "peaks", "mean_peak", "max_peak", "largest"}, rows, "peaks");
  r.picture("histories.png", "P1, P3, the right wall and the bottom (grey: none to compare with).",
            [&](const fs::path& out) { draw_histories(r.dir, fs::path(), s.value("scene", "run"), out); });
  if (const fs::path snap = phase_snapshot(r.dir); !snap.empty())
    r.picture("snapshot.png", "Particles coloured by pressure.", [&](const fs::path& out) { draw_snapshot_png(snap, out, 1200); });
  provenance(r, nullptr, {fmt::format("scene hash {}", s.value("scene_hash", ""))});
}

}  // namespace slosh::pages
