#include "tradeoff_words.hpp"

#include <map>
#include <fmt/format.h>

namespace slosh::pages {

namespace {

std::string baffle_words(const geometry::Baffle& b) {
  const std::map<std::string, double> p(b.params.begin(), b.params.end());
  const auto has = [&](const char* k) { return p.count(k) > 0; };
  const std::string at = has("x") ? fmt::format(" at x = {} m", num(p.at("x"))) : "";
  if (b.type == "vertical" && has("height")) return fmt::format("vertical plate {} m high{}", num(p.at("height")), at);
  if (b.type == "T" && has("height") && has("top_width"))
    return fmt::format("T baffle {} m high with a {} m wide top{}", num(p.at("height")), num(p.at("top_width")), at);
  // The other types' parameters are many and differ: named as the scene file names them.
  std::string s;
  for (const auto& [k, v] : b.params)
    if (k != "x" && k.find("thickness") == std::string::npos) s += fmt::format("{}{} {} m", s.empty() ? "" : ", ", k, num(v));
  return fmt::format("{} baffle{}{}", b.type, s.empty() ? "" : " (" + s + ")", at);
}

// A ratio column's quantity ("base/P1" -> "P1 pressure", with its
// excitation when there are several).
std::string ratio_words(const std::string& key, std::size_t excitations) {
  const auto slash = key.find('/');
  const std::string ex = slash == std::string::npos ? "" : key.substr(0, slash);
  const std::string q = slash == std::string::npos ? key : key.substr(slash + 1);
  static const std::map<std::string, std::string> loads = {
      {"left", "left-wall load"},           {"right", "right-wall load"},        {"bottom", "bottom load"},
      {"top", "roof load"},                 {"baffle_fx", "baffle load, across"}, {"baffle_fy", "baffle load, up"}};
  const std::string what = loads.count(q) ? loads.at(q) : q + " pressure";
  return excitations > 1 && !ex.empty() ? fmt::format("{} ({})", what, ex) : what;
}

std::string score_meaning(const json& front) {
  const std::string combine = front.value("combine", "");
  if (combine == "design") return "the design value: the largest single load ratio over every excitation";
  return front["excitations"].size() > 1
             ? fmt::format("the {} of the excitations' scores", combine == "worst" ? "worst" : "weighted mean")
             : "the weighted mean of the load ratios";
}

}  // namespace

std::string tank_words(const geometry::Scene& s) {
  const std::string filling = s.fluid.depth ? fmt::format("{} % filling", num(100.0 * *s.fluid.depth / s.tank.height))
                                            : fmt::format("{} blocks of fluid", s.fluid.blocks.size());
  return fmt::format("{} m x {} m tank, {}", num(s.tank.length), num(s.tank.height), filling);
}

std::string motion_words(const geometry::MotionSpec& m) {
  switch (m.type) {
    case geometry::MotionKind::roll: return fmt::format("roll {} deg at {} rad/s", num(m.amplitude_deg), num(m.omega));
    case geometry::MotionKind::sway: return fmt::format("sway {} m at {} rad/s", num(m.amplitude), num(m.omega));
    case geometry::MotionKind::table: return fmt::format("the motion of {}", m.file.filename().string());
    case geometry::MotionKind::irregular: {
      const geometry::IrregularSpec& irr = m.irregular;
      const char* dof = irr.dof == sph::MotionDof::roll ? "roll" : "sway";
      if (irr.form == geometry::IrregularForm::motion_spectrum)
        return fmt::format("irregular {}, significant amplitude {} {}, peak period {} s", dof,
                           num(irr.significant_amplitude), irr.dof == sph::MotionDof::roll ? "deg" : "m",
                           num(irr.peak_period));
      return fmt::format("irregular roll in a sea of Hs {} m, Tp {} s", num(irr.hs), num(irr.peak_period));
    }
    case geometry::MotionKind::none: break;
  }
  return "at rest";
}


std::string layout_words(const geometry::Scene& s) {
  std::string out;
  for (const auto& b : s.baffles) out += (out.empty() ? "" : " and ") + baffle_words(b);
  return out.empty() ? "no baffle" : out;
}

std::string found_by(const json& front, const json& point) {
  const std::string source = point.value("source", "");
  if (source == "paper") return fmt::format("compared: the paper's {}", point.value("label", "design"));
  if (source != "design") return fmt::format("{} {}", source, point.value("label", ""));
  const std::string family = point.value("family", "");
  for (const auto& b : front["budgets"])
    for (const auto& n : b["history"])
      if (n == point["journal_n"]) return fmt::format("searched: the {} search under budget {}", family, b["label"].get<std::string>());
  return fmt::format("searched: a {} search", family);
}

std::string source_words(const json& point) {
  const std::string source = point.value("source", "");
  if (source == "design") return "search";
  return point.contains("label") ? fmt::format("{} {}", source, point["label"].get<std::string>()) : source;
}

std::vector<html::Column> design_columns(const std::vector<std::string>& ratios, std::size_t excitations) {
  std::vector<html::Column> c = {{"rank", ""},
                                 {"entry", "journal_n"},
                                 {"found by", "source"},
                                 {"family", "family"},
                                 {"parameters (heights in D)", "params"},
                                 {"plate [m²/m]", "material_area"},
                                 {"score, search dx", "objective"}};
  for (const auto& r : ratios) c.push_back({ratio_words(r, excitations) + " / bare tank", r + " ratio"});
  for (html::Column x : {html::Column{"score, fine dx", "fine_objective"}, {"± uncertainty", "uncertainty"},
                         {"uncertainty from", "uncertainty_source"}, {"solver time [s]", "seconds"}, {"status", "status"},
                         {"guard moves", "guarded"}, {"on front", "on_front"}, {"recommended for", "recommended_for"}})
    c.push_back(x);
  return c;
}

std::vector<html::Term> design_glossary(const json& front) {
  return {{"rank", "by the score at the search dx; designs whose scores differ by less than their combined uncertainty "
                   "sqrt(u_a² + u_b²) share a rank (\"3=\")"},
          {"entry", "the design's journal entry (journal.jsonl; journal_n in the CSV files)"},
          {"found by", "search: found by a family's search; paper caseNN: one of the paper's designs, compared in the same scene"},
          {"parameters", "the family's parameters as searched: heights in D (the filling depth), lengths in m"},
          {"plate", "plate material: the plates' cross-section per metre of tank width, m²/m"},
          {"score", fmt::format("{}, at the search dx {} m; the bare tank scores 1, lower is better", score_meaning(front),
                                num(front["search_dx"]))},
          {"... / bare tank", "the design's mean impact peak of that pressure or load divided by the bare tank's (docs/optimize.md)"},
          {"score, fine dx", fmt::format("the score re-run at the fine dx {} m", num(front["fine_dx"]))},
          {"± uncertainty", "the resolution error: |fine - search score| of a re-run design (fine-search), the RMS of those "
                            "for the others (estimated); one run per design, so the run-to-run spread is not in it"},
          {"solver time", "search and fine runs together"},
          {"guard moves", "particles the solid guard moved (docs/solver.md)"},
          {"shaded rows", "designs on the front: no design has less plate and a lower score"}};
}

std::vector<html::Column> answer_columns(const json& front) {
  return {{"budget", ""},
          {"plate allowed [m²/m]", ""},
          {"recommended design", ""},
          {"found by", ""},
          {"plate used [m²/m]", "material_area"},
          {"score ± uncertainty", "objective ± uncertainty"},
          {"load reduction [%]", ""},
          {fmt::format("score at the fine dx {} m", num(front["fine_dx"])), "fine_objective"}};
}

std::vector<html::Term> answer_glossary(const json& front) {
  return {{"budget", "the plate material allowed, named after the paper's case with that much plate or given as a number"},
          {"recommended design", "the best-scoring design within the budget, found under any budget; positions from the "
                                 "left wall, heights from the bottom"},
          {"score", fmt::format("{} at the search dx {} m: the bare tank scores 1, lower is better", score_meaning(front),
                                num(front["search_dx"]))},
          {"± uncertainty", "the score's resolution error: |fine - search score| for a design re-run at the fine dx, the RMS "
                            "of those for one that was not"},
          {"load reduction", "100 (1 - score): how much less load than the bare tank, in per cent"}};
}

}  // namespace slosh::pages
