// Figures of one history column of several cases of a study, drawn from
// their run folders: both tables' history figures.
#include <exception>
#include <fmt/format.h>
#include "report_parts.hpp"
#include "sph/io.hpp"
#include "studies/peaks.hpp"
#include "studies/plot.hpp"
#include "studies/study_runner.hpp"

namespace studies::paper {

namespace {

// A history column of a case folder with its low-pass filtered copy, written
// as data/<tag>_<case>_<column>.csv (t, raw, filtered) for gnuplot.
std::optional<fs::path> history_csv(Writer& w, const StudySummary& s, const std::string& tag, const std::string& name,
                                    const std::string& file, const std::string& column) {
  const json* row = s.row(name);
  if (!row || !finished(*row)) return std::nullopt;
  // An ensemble is drawn by its first completed member: one history, named
  // in the figure's data file; its spread is in the tables.
  fs::path dir = s.dir / name;
  if (const auto m = s.members.find(name); m != s.members.end())
    for (const json& r : m->second)
      if (r.value("status", std::string()) == "completed") {
        dir = s.dir / r.value("case", name);
        break;
      }
  History h;
  try {
    h = read_history(dir / file);
  } catch (const std::exception& e) {
    w.note(fmt::format("figure data: {}", e.what()));
    return std::nullopt;
  }
  const auto* v = h.column(column);
  if (!v || h.t.size() < 3) {
    w.note(fmt::format("figure data: {} has no column {}", (dir / file).string(), column));
    return std::nullopt;
  }
  const double dt = (h.t.back() - h.t.front()) / static_cast<double>(h.t.size() - 1);
  const std::vector<double> f = lowpass(*v, dt, num(*row, "filter_hz").value_or(0.0));
  std::string out = "t,raw,filtered\n";
  for (std::size_t i = 0; i < h.t.size(); ++i) out += fmt::format("{},{},{}\n", h.t[i], (*v)[i], f[i]);
  fs::create_directories(w.opt.out / "data");
  const fs::path rel = fs::path("data") / fmt::format("{}_{}_{}.csv", tag, name, column);
  sph::io::write_text_atomic(w.opt.out / rel, out);
  return w.opt.out / rel;
}

}  // namespace

std::optional<std::string> history_figure(Writer& w, const StudySummary& s, const std::string& tag,
                                          const std::vector<std::string>& cases, const std::string& file,
                                          const std::string& column, const std::string& title,
                                          const std::string& ylabel, const std::string& png,
                                          const std::function<std::string(const std::string&)>& label) {
  PlotSpec spec;
  spec.title = title;
  spec.xlabel = "t [s]";
  spec.ylabel = ylabel;
  spec.width = 1200;
  for (const auto& c : cases) {
    const auto csv = history_csv(w, s, tag, c, file, column);
    if (!csv) continue;
    spec.series.push_back({csv->string(), 1, w.opt.filtered ? 3 : 2, label(c), "lines lw 1.5"});
  }
  if (spec.series.empty()) return std::nullopt;
  try {
    plot_png(spec, w.opt.out / png);
  } catch (const std::exception& e) {
    w.note(fmt::format("figure {}: {}", png, e.what()));
    return std::nullopt;
  }
  w.res.files.push_back(w.opt.out / png);
  return png;
}

}  // namespace studies::paper
