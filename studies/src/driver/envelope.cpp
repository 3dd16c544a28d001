#include "studies/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <fmt/format.h>
#include "geometry/yaml_reader.hpp"
#include "sph/csv.hpp"
#include "sph/io.hpp"
#include "studies/extremes_report.hpp"
#include "studies/linear_roll.hpp"

namespace studies {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

[[noreturn]] void raise(const std::string& message) { throw StudyFileError(message); }

geometry::YamlReader reader_of(const Study& st) {
  return geometry::YamlReader("study: " + st.file.string(), raise, geometry::YamlReader::AllowedKeys::listed);
}

bool is_load(const std::string& q) { return q == "left" || q == "right" || q == "bottom" || q == "top"; }

// The finished runs' summaries, each read once however many terms and
// designs divide by it (the bare tank's runs serve every design).
class Summaries {
 public:
  // The summary of a finished, completed run; null with `why` otherwise.
  const nlohmann::json* get(const fs::path& run, std::string& why) {
    auto it = cache_.find(run);
    if (it == cache_.end()) it = cache_.emplace(run, read(run)).first;
    if (!it->second.why.empty()) why = it->second.why;
    return it->second.why.empty() ? &it->second.summary : nullptr;
  }

 private:
  struct Entry {
    nlohmann::json summary;
    std::string why;
  };
  static Entry read(const fs::path& run) {
    const fs::path f = run / "summary.json";
    const std::string name = run.filename().string();
    if (!fs::exists(f)) return {{}, fmt::format("{}: not run", name)};
    Entry e;
    try {
      std::ifstream in(f);
      e.summary = nlohmann::json::parse(in);
    } catch (const std::exception& x) {
      return {{}, fmt::format("{}: unreadable summary.json ({})", name, x.what())};
    }
    if (e.summary.value("status", "") != "completed") e.why = fmt::format("{}: {}", name, e.summary.value("status", "unfinished"));
    return e;
  }
  std::map<fs::path, Entry> cache_;
};

// The load of one quantity in a finished run: its mean impact peak, or for an
// irregular run its GPD most probable maximum (`extreme` set); none when the
// run is missing, unfinished or unstable, or lacks it (why in `why`).
std::optional<double> run_load(Summaries& summaries, const fs::path& run, const std::string& q, const std::string& peaks,
                               std::string& why, bool& extreme) {
  const nlohmann::json* s = summaries.get(run, why);
  if (!s) return std::nullopt;
  const std::string name = run.filename().string();
  if (s->contains("extremes") && (*s)["extremes"].is_object()) {
    extreme = true;
    const auto mpm = gpd_mpm(*s, q);
    if (!mpm) why = fmt::format("{}: no extreme-value fit of '{}'", name, q);
    return mpm;
  }
  const char* group = is_load(q) ? "loads" : "probes";
  if (!s->contains(group) || !(*s)[group].contains(q)) {
    why = fmt::format("{}: no {} '{}'", name, group, q);
    return std::nullopt;
  }
  const nlohmann::json& e = peaks == "filtered" ? (*s)[group][q]["filtered"] : (*s)[group][q];
  if (!e.contains("mean_peak") || !e["mean_peak"].is_number()) {
    why = fmt::format("{}: '{}' has no impact peaks", name, q);
    return std::nullopt;
  }
  return e["mean_peak"].get<double>();
}

// The run folders of one case: itself, or its replicas <case>.rNN.
std::vector<fs::path> runs_of(const fs::path& dir, const std::string& name) {
  if (fs::exists(dir / name / "summary.json")) return {dir / name};
  std::vector<fs::path> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string f = e.path().filename().string();
      if (e.is_directory() && f.size() > name.size() + 2 && f.compare(0, name.size() + 2, name + ".r") == 0 &&
          std::all_of(f.begin() + static_cast<long>(name.size()) + 2, f.end(), [](char c) { return c >= '0' && c <= '9'; }))
        out.push_back(e.path());
    }
  std::sort(out.begin(), out.end());
  if (out.empty()) out.push_back(dir / name);  // reported as not run
  return out;
}

// Mean over the runs of a case (the score of replica means, as the optimizer
// scores an ensemble); none if any run lacks it.
std::optional<double> case_mean(Summaries& summaries, const fs::path& dir, const std::string& name, const std::string& q,
                                const std::string& peaks, int& samples, std::string& why, bool& extreme) {
  const auto runs = runs_of(dir, name);
  double sum = 0;
  for (const auto& r : runs) {
    const auto v = run_load(summaries, r, q, peaks, why, extreme);
    if (!v) return std::nullopt;
    sum += *v;
  }
  samples = static_cast<int>(runs.size());
  return sum / static_cast<double>(runs.size());
}

std::string num(double v) { return fmt::format("{:.6g}", v); }

}  // namespace

LinearLook linear_look(const geometry::Scene& s, double damping) {
  LinearLook out;
  if (s.motion.type != geometry::MotionKind::roll || !s.fluid.depth || !(s.motion.omega > 0)) return out;
  // Only the steady solution of the sine is read: the scene's motion (a
  // ramp) is not integrated.
  LinearRollInput in = linear_roll_input(s);
  in.motion = nullptr;
  in.damping = damping;
  in.t_end = 2 * M_PI / s.motion.omega;  // one period: p_steady is sampled over it
  in.modes = 20;
  // The right wall from the bottom to the still-water level, 21 points.
  constexpr int kPoints = 21;
  std::vector<LinearRollProbe> wall(kPoints);
  for (int k = 0; k < kPoints; ++k) {
    wall[k].name = fmt::format("w{}", k);
    wall[k].x = s.tank.length;
    wall[k].y = k == kPoints - 1 ? in.depth : in.depth * k / (kPoints - 1);
  }
  const LinearRollResult r = linear_roll(in, wall);
  out.run_up = r.probes.back().steady_max / (in.rho * in.g);
  // The force of the steady pressure over the wetted wall (trapezoid), less
  // the hydrostatic force at rest: what a roll adds to the right-wall load.
  const double hydrostatic = 0.5 * in.rho * in.g * in.depth * in.depth;
  const double dy = in.depth / (kPoints - 1);
  double largest = -INFINITY;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    double f = 0;
    for (int k = 0; k < kPoints; ++k) f += (k == 0 || k == kPoints - 1 ? 0.5 : 1.0) * r.probes[k].p_steady[i] * dy;
    largest = std::max(largest, f);
  }
  out.wall_force = largest - hydrostatic;
  return out;
}

bool EnvelopeSpec::kept(const std::string& condition) const {
  for (const auto& c : screen)
    if (c.condition == condition) return c.kept;
  return true;
}

std::optional<EnvelopeSpec> read_envelope(const Study& st) {
  if (!st.envelope || st.envelope.IsNull()) return std::nullopt;
  const geometry::YamlReader rd = reader_of(st);
  const YAML::Node e = st.envelope;
  if (!e.IsMap()) rd.bad_type("envelope", e, "a map (bare, terms, combine, peaks)");
  const geometry::YamlMap m(rd, e, "envelope", {"bare", "terms", "combine", "peaks", "screen"});
  EnvelopeSpec spec;
  spec.bare = rd.name(m.required("bare"), "envelope.bare");
  if (std::find(st.designs.begin(), st.designs.end(), spec.bare) == st.designs.end())
    rd.fail(fmt::format("envelope.bare = '{}': no such case (cases: {})", spec.bare, fmt::join(st.designs, ", ")));
  if (m.has("combine")) spec.combine = rd.word(m.get("combine"), "envelope.combine", {"weighted", "worst", "design"});
  if (m.has("peaks")) spec.peaks = rd.word(m.get("peaks"), "envelope.peaks", {"filtered", "raw"});
  const YAML::Node terms = m.required("terms");
  if (!terms.IsMap() || terms.size() == 0)
    rd.bad_type("envelope.terms", terms, "a map QUANTITY: weight (probe names, left, right, bottom, top)");
  for (const auto& kv : terms) {
    const std::string q = kv.first.Scalar();
    const double w = rd.number(kv.second, "envelope.terms." + q);
    rd.positive("envelope.terms." + q, w);
    spec.terms.emplace_back(q, w);
  }
  if (m.has("screen")) {
    const geometry::YamlMap sc(rd, m.get("screen"), "envelope.screen", {"below", "damping"});
    spec.screen_below = rd.number(sc.required("below"), "envelope.screen.below");
    if (!(spec.screen_below >= 0 && spec.screen_below < 1))
      rd.bad_value("envelope.screen.below", spec.screen_below, "must be a fraction of the largest linear wall force in [0, 1)");
    if (sc.has("damping")) spec.screen_damping = rd.number(sc.get("damping"), "envelope.screen.damping");
    if (!(spec.screen_damping > 0 && spec.screen_damping < 1))
      rd.bad_value("envelope.screen.damping", spec.screen_damping, "must be a damping ratio in (0, 1)");
  }
  // Each condition of the bare case: the term is there, and a probe is wet at rest.
  for (std::size_t i = 0; i < st.case_names.size(); ++i) {
    if (st.designs[st.design_of[i]] != spec.bare) continue;
    const YAML::Node doc = case_document(st, st.case_names[i]);
    if (doc["baffles"] && doc["baffles"].IsSequence() && doc["baffles"].size() > 0)
      rd.fail(fmt::format("envelope.bare = '{}': the reference must have no baffles", spec.bare));
    const double depth = st.resolved[i].depth;
    for (const auto& [q, w] : spec.terms) {
      if (is_load(q)) continue;
      bool found = false;
      if (doc["probes"] && doc["probes"].IsSequence())
        for (const auto& p : doc["probes"]) {
          if (!p["name"] || p["name"].Scalar() != q) continue;
          found = true;
          const double y = p["y"] ? rd.number(p["y"], "probes.y") : 0.0;
          if (const std::string why =
                  dry_probe_problem("envelope.terms." + q, y, st.conditions[st.condition_of[i]].name, depth);
              !why.empty())
            rd.fail(why);
        }
      if (!found) rd.fail(fmt::format("envelope.terms.{}: no probe or load of that name (loads: left, right, bottom, top)", q));
    }
  }
  if (spec.screen_below > 0) {
    double largest = 0;
    for (std::size_t i = 0; i < st.case_names.size(); ++i) {
      if (st.designs[st.design_of[i]] != spec.bare) continue;
      geometry::Scene bare;
      try {
        bare = load_study_case(st, st.case_names[i]);
      } catch (const geometry::SceneError& err) {
        rd.fail(fmt::format("envelope.screen: condition {}: {}", st.conditions[st.condition_of[i]].name, err.what()));
      }
      const LinearLook look = linear_look(bare, spec.screen_damping);
      spec.screen.push_back({st.conditions[st.condition_of[i]].name, look.run_up, look.wall_force, 1.0, true});
      if (std::isfinite(look.wall_force)) largest = std::max(largest, look.wall_force);
    }
    for (auto& c : spec.screen) {
      if (!std::isfinite(c.wall_force)) continue;
      c.fraction = largest > 0 ? c.wall_force / largest : 1.0;
      c.kept = c.fraction >= spec.screen_below;
    }
  }
  return spec;
}

EnvelopeTable envelope_table(const Study& st, const EnvelopeSpec& spec, const fs::path& dir) {
  EnvelopeTable t;
  Summaries summaries;
  t.spec = spec;
  // The cases are design-major: the bare case's entries are one block.
  const std::size_t bare = static_cast<std::size_t>(std::find(st.designs.begin(), st.designs.end(), spec.bare) -
                                                    st.designs.begin());
  for (std::size_t c = 0; c < st.conditions.size(); ++c) {
    // The resolved values of the bare case's entry (the same tank for every design).
    const ResolvedCondition& r = st.resolved.at(bare * st.conditions.size() + c);
    EnvelopeCondition ec{st.conditions[c].name, st.conditions[c].weight, r.depth, r.filling, r.omega, r.omega_1,
                         r.motion_type, std::nullopt, std::nullopt, std::nullopt, spec.kept(st.conditions[c].name)};
    for (const auto& k : spec.screen)
      if (k.condition == ec.name && std::isfinite(k.wall_force)) {
        ec.run_up = k.run_up;
        ec.wall_force = k.wall_force;
        ec.screen_fraction = k.fraction;
      }
    t.conditions.push_back(ec);
  }
  const double wsum_terms = [&] {
    double s = 0;
    for (const auto& [q, w] : spec.terms) s += w;
    return s;
  }();
  for (const std::string& design : st.designs) {
    if (design == spec.bare) continue;
    EnvelopeDesign d;
    d.name = design;
    double wsum = 0, total = 0, worst = -INFINITY;
    bool complete = true;
    for (const Condition& c : st.conditions) {
      EnvelopeCell cell;
      cell.condition = c.name;
      const std::string dn = condition_case_name(design, c.name), bn = condition_case_name(spec.bare, c.name);
      double sum = 0;
      if (!spec.kept(c.name)) {
        for (const auto& k : spec.screen)
          if (k.condition == c.name)
            cell.missing = fmt::format("screened out: linear roll force on the right wall {} N/m, {} of the largest "
                                       "(envelope.screen.below {})",
                                       num(k.wall_force), num(k.fraction), num(spec.screen_below));
        d.cells.push_back(std::move(cell));
        continue;
      }
      for (const auto& [q, w] : spec.terms) {
        int nd = 0, nb = 0;
        const auto vd = case_mean(summaries, dir, dn, q, spec.peaks, nd, cell.missing, cell.extreme);
        if (!vd) break;
        const auto vb = case_mean(summaries, dir, bn, q, spec.peaks, nb, cell.missing, cell.extreme);
        if (!vb) break;
        if (!(*vb > 0)) {
          cell.missing = fmt::format("{}: the bare tank's '{}' is {}: nothing to normalise by", bn, q, num(*vb));
          break;
        }
        const double ratio = *vd / *vb;
        cell.ratios.emplace_back(q, ratio);
        sum += w * ratio;
        cell.samples = nd;
      }
      if (cell.missing.empty()) {
        // Only a whole cell counts: a ratio read before a missing one does not.
        for (const auto& [q, ratio] : cell.ratios) {
          if (ratio > 1) d.above_bare = true;
          if (!d.design_value || ratio > *d.design_value) {
            d.design_value = ratio;
            d.design_value_at = c.name + "/" + q;
          }
        }
        cell.score = sum / wsum_terms;
        total += c.weight * *cell.score;
        wsum += c.weight;
        if (*cell.score > worst) {
          worst = *cell.score;
          d.worst_condition = c.name;
        }
        if (*cell.score > 1) d.above_bare = true;
      } else {
        cell.ratios.clear();
        complete = false;
      }
      d.cells.push_back(std::move(cell));
      // (a screened-out condition is left out of the combination: continue above)
    }
    if (complete && wsum > 0) {
      d.weighted = total / wsum;
      d.worst = worst;
    } else {
      d.design_value.reset();
      d.design_value_at.clear();
    }
    t.designs.push_back(std::move(d));
  }
  for (std::size_t c = 0; c < st.conditions.size(); ++c) {
    std::string best;
    double v = INFINITY;
    for (const auto& d : t.designs)
      if (d.cells[c].score && *d.cells[c].score < v) {
        v = *d.cells[c].score;
        best = d.name;
      }
    t.best.push_back(best);
  }
  return t;
}

ojson envelope_json(const EnvelopeTable& t) {
  ojson j;
  j["bare"] = t.spec.bare;
  j["terms"] = ojson::object();
  for (const auto& [q, w] : t.spec.terms) j["terms"][q] = w;
  j["combine"] = t.spec.combine;
  j["peaks"] = t.spec.peaks;
  j["conditions"] = ojson::array();
  for (std::size_t c = 0; c < t.conditions.size(); ++c) {
    const auto& k = t.conditions[c];
    ojson cj = {{"name", k.name}, {"weight", k.weight},       {"depth", k.depth},   {"filling", k.filling},
                {"motion", k.motion_type}, {"omega", k.omega}, {"omega_1", k.omega_1}};
    cj["omega_ratio"] = k.omega_1 > 0 && k.omega > 0 ? ojson(k.omega / k.omega_1) : ojson(nullptr);
    cj["best"] = t.best[c].empty() ? ojson(nullptr) : ojson(t.best[c]);
    cj["linear_run_up"] = k.run_up ? ojson(*k.run_up) : ojson(nullptr);
    cj["linear_wall_force"] = k.wall_force ? ojson(*k.wall_force) : ojson(nullptr);
    cj["screen_fraction"] = k.screen_fraction ? ojson(*k.screen_fraction) : ojson(nullptr);
    cj["run"] = k.kept;
    j["conditions"].push_back(cj);
  }
  j["designs"] = ojson::array();
  for (const auto& d : t.designs) {
    ojson dj = {{"name", d.name}};
    dj["weighted"] = d.weighted ? ojson(*d.weighted) : ojson(nullptr);
    dj["worst"] = d.worst ? ojson(*d.worst) : ojson(nullptr);
    const std::optional<double>& ranked =
        t.spec.combine == "worst" ? d.worst : t.spec.combine == "design" ? d.design_value : d.weighted;
    dj["score"] = ranked ? ojson(*ranked) : ojson(nullptr);
    dj["design_value"] = d.design_value ? ojson(*d.design_value) : ojson(nullptr);
    dj["design_value_at"] = d.design_value_at.empty() ? ojson(nullptr) : ojson(d.design_value_at);
    dj["worst_condition"] = d.worst_condition.empty() ? ojson(nullptr) : ojson(d.worst_condition);
    dj["above_bare"] = d.above_bare;
    dj["cells"] = ojson::array();
    for (const auto& c : d.cells) {
      ojson cj = {{"condition", c.condition}};
      cj["score"] = c.score ? ojson(*c.score) : ojson(nullptr);
      cj["ratios"] = ojson::object();
      for (const auto& [q, r] : c.ratios) cj["ratios"][q] = r;
      cj["samples"] = c.samples;
      cj["measure"] = c.extreme ? "gpd_mpm" : "mean_peak";
      if (!c.missing.empty()) cj["missing"] = c.missing;
      dj["cells"].push_back(cj);
    }
    j["designs"].push_back(dj);
  }
  return j;
}

void write_envelope(const EnvelopeTable& t, const fs::path& dir) {
  sph::io::write_text_atomic(dir / "envelope.json", envelope_json(t).dump(2) + "\n");
  std::ostringstream csv;
  csv << "design,condition,filling,depth,omega,omega_ratio,weight,score";
  for (const auto& [q, w] : t.spec.terms) csv << "," << q << "_ratio";
  csv << ",samples,missing\n";
  for (const auto& d : t.designs)
    for (std::size_t c = 0; c < d.cells.size(); ++c) {
      const auto& k = t.conditions[c];
      const auto& cell = d.cells[c];
      csv << sph::io::csv_text(d.name) << "," << sph::io::csv_text(k.name) << "," << num(k.filling) << "," << num(k.depth) << "," << num(k.omega) << ","
          << (k.omega_1 > 0 && k.omega > 0 ? num(k.omega / k.omega_1) : "") << "," << num(k.weight) << ","
          << (cell.score ? fmt::format("{:.17g}", *cell.score) : "");
      for (const auto& term : t.spec.terms) {
        // By name, not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
        const auto& q = term.first;
        const auto it = std::find_if(cell.ratios.begin(), cell.ratios.end(), [&](const auto& p) { return p.first == q; });
        csv << "," << (it != cell.ratios.end() ? fmt::format("{:.17g}", it->second) : "");
      }
      csv << "," << cell.samples << "," << sph::io::csv_text(cell.missing) << "\n";
    }
  sph::io::write_text_atomic(dir / "envelope.csv", csv.str());
}

}  // namespace studies
