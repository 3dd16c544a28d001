// Optimization study files: reading and checking them. The driver that runs
// one is in driver.cpp.
#include "optimize/study.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <fmt/format.h>
#include "geometry/baffle.hpp"
#include "geometry/layout.hpp"
#include "geometry/yaml_reader.hpp"
#include "studies/run.hpp"
#include "studies/study_file.hpp"

namespace optimize {

namespace fs = std::filesystem;

YAML::Node ScenePlan::document(Fidelity f, std::size_t e) const {
  const YAML::Node& level = f == Fidelity::search ? search_scene : fine_scene;
  YAML::Node over = level && level.IsMap() ? YAML::Clone(level) : YAML::Node(YAML::NodeType::Map);
  over["name"] = name + "-" + excitation_names.at(e);
  over["resolution"]["dx"] = fmt::format("{}", dx(f));
  const YAML::Node& t = f == Fidelity::search ? search_time : fine_time;
  if (t && t.IsMap() && t.size() > 0) over["time"] = YAML::Clone(t);
  const YAML::Node& m = excitation_motion.at(e);
  if (m && m.IsMap() && m.size() > 0) over["motion"] = YAML::Clone(m);
  return studies::merge_documents(base, over);
}

std::vector<geometry::BaffleSpec> ScenePlan::as_run(std::vector<geometry::BaffleSpec> baffles, Fidelity f) const {
  if (min_layers <= 0) return baffles;
  const double t_run = min_layers * dx(f);
  // 'thinnest' is thin by request: it stays.
  auto thicken = [&](std::optional<geometry::Thickness>& t, double given_default) {
    if (t && t->thinnest) return;
    if ((t ? t->value : given_default) < t_run) t = geometry::Thickness{t_run};
  };
  for (geometry::BaffleSpec& b : baffles) {
    thicken(b.thickness, geometry::kPlateThickness);
    if (b.top_thickness) thicken(b.top_thickness, geometry::kPlateThickness);
    if (b.plates)
      for (geometry::LinePlate& p : *b.plates)
        if (p.thickness && *p.thickness < t_run) p.thickness = t_run;
  }
  return baffles;
}

geometry::Scene ScenePlan::scene(const std::vector<geometry::BaffleSpec>& baffles, Fidelity f, std::size_t e) const {
  return geometry::with_baffles(geometry::parse_scene(document(f, e), base_dir), as_run(baffles, f));
}

YAML::Node ScenePlan::scene_document(const std::vector<geometry::BaffleSpec>& baffles, Fidelity f, std::size_t e) const {
  YAML::Node doc = document(f, e);
  if (!baffles.empty()) {
    YAML::Node list = geometry::baffles_yaml(as_run(baffles, f));
    list.SetStyle(YAML::EmitterStyle::Flow);
    doc["baffles"] = list;
  }
  return doc;
}

bool is_tradeoff_file(const fs::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && static_cast<bool>(root["optimization"]) && static_cast<bool>(root["tradeoff"]);
  } catch (const YAML::Exception&) {
    return false;
  }
}

bool is_optimization_file(const fs::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && static_cast<bool>(root["optimization"]);
  } catch (const YAML::Exception&) {
    return false;
  }
}

namespace {

[[noreturn]] void raise_study_error(const std::string& message) { throw StudyError(message); }

// The shared reader (geometry/yaml_reader.hpp) under the names the study's
// reading uses. Messages: "<file>: <key> = <value>: <what is wrong>", one line.
class Reader {
 public:
  explicit Reader(std::string file)
      : yaml_(std::move(file), raise_study_error, geometry::YamlReader::AllowedKeys::listed) {}

  [[noreturn]] void fail(std::string msg) const { yaml_.fail(std::move(msg)); }
  static std::string show(const YAML::Node& n) { return geometry::shown(n); }
  void keys(const YAML::Node& n, const std::string& path, std::initializer_list<const char*> allowed) const {
    yaml_.check_keys(n, path, allowed);
  }
  double number(const YAML::Node& n, const std::string& path) const { return yaml_.number(n, path); }
  int integer(const YAML::Node& n, const std::string& path) const { return yaml_.integer(n, path); }
  std::string text(const YAML::Node& n, const std::string& path) const { return yaml_.name(n, path); }
  std::string word(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const {
    return yaml_.word(n, path, allowed);
  }
  void positive(double v, const std::string& path, bool zero_ok = false) const { yaml_.positive(path, v, zero_ok); }

 private:
  geometry::YamlReader yaml_;
};

bool plain_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

void read_space(const Reader& rd, const YAML::Node& n, const std::string& where, OptimizationStudy& st) {
  rd.keys(n, where, {"family", "params", "fixed", "wall", "plates"});
  if (!n["family"]) rd.fail(fmt::format("{}: missing 'family' ({})", where, fmt::join(family_names(), ", ")));
  const std::string family = rd.text(n["family"], where + ".family");
  std::vector<std::string> plates;
  if (n["plates"]) {
    if (!n["plates"].IsSequence()) rd.fail(fmt::format("{}.plates = {}: expected a list of vertical/horizontal", where, Reader::show(n["plates"])));
    for (std::size_t k = 0; k < n["plates"].size(); ++k)
      plates.push_back(rd.text(n["plates"][k], fmt::format("{}.plates[{}]", where, k)));
  }
  const std::string wall = n["wall"] ? rd.text(n["wall"], where + ".wall") : "both";
  std::vector<Param> free;
  if (!n["params"]) rd.fail(fmt::format("{}: missing 'params' (the free parameters, name: [min, max])", where));
  if (!n["params"].IsMap()) rd.fail(fmt::format("{}.params = {}: expected a map name: [min, max]", where, Reader::show(n["params"])));
  for (const auto& kv : n["params"]) {
    const std::string name = kv.first.Scalar();
    const std::string key = fmt::format("{}.params.{}", where, name);
    const YAML::Node v = kv.second;
    Param p;
    p.name = name;
    if (v.IsSequence()) {
      if (v.size() != 2) rd.fail(fmt::format("{} = {}: expected [min, max]", key, Reader::show(v)));
      p.lo = rd.number(v[0], key + "[0]");
      p.hi = rd.number(v[1], key + "[1]");
      p.start = 0.5 * (p.lo + p.hi);
    } else if (v.IsMap()) {
      rd.keys(v, key, {"min", "max", "start"});
      if (!v["min"] || !v["max"]) rd.fail(fmt::format("{}: needs min and max", key));
      p.lo = rd.number(v["min"], key + ".min");
      p.hi = rd.number(v["max"], key + ".max");
      p.start = v["start"] ? rd.number(v["start"], key + ".start") : 0.5 * (p.lo + p.hi);
    } else {
      rd.fail(fmt::format("{} = {}: expected [min, max] or {{min, max, start}}", key, Reader::show(v)));
    }
    free.push_back(p);
  }
  std::map<std::string, double> fixed;
  if (n["fixed"]) {
    if (!n["fixed"].IsMap()) rd.fail(fmt::format("{}.fixed = {}: expected a map name: value", where, Reader::show(n["fixed"])));
    for (const auto& kv : n["fixed"])
      fixed[kv.first.Scalar()] = rd.number(kv.second, fmt::format("{}.fixed.{}", where, kv.first.Scalar()));
  }
  try {
    st.spaces.push_back(make_space(family, std::move(free), std::move(fixed), wall, plates, where));
  } catch (const StudyError& e) {
    rd.fail(e.what());
  }
}

}  // namespace

namespace {

// The study file with its overrides applied, its top-level keys checked.
YAML::Node load_root(const Reader& rd, const fs::path& file, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw StudyError(fmt::format("{}: cannot open", file.string()));
  } catch (const YAML::Exception& e) {
    rd.fail(fmt::format("{}:{}: YAML syntax error: {}", e.mark.line + 1, e.mark.column + 1, e.msg));
  }
  try {
    geometry::apply_overrides(root, overrides);
  } catch (const geometry::SceneError& e) {
    std::string m = e.what();
    if (m.rfind("scene: ", 0) == 0) m = m.substr(7);
    rd.fail(m);
  }
  if (!root.IsMap()) rd.fail("expected a map with the keys of an optimization study (docs/optimize.md)");
  rd.keys(root, "", {"optimization", "description", "base", "resolution", "time", "fine_time", "search_scene",
                     "fine_scene", "excitations",
                     "objective", "design", "constraints", "optimizer", "penalty", "compare", "output", "tradeoff"});
  return root;
}

void read_name(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (!root["optimization"]) rd.fail("missing 'optimization' (the study's name)");
  st.name = rd.text(root["optimization"], "optimization");
  if (!plain_name(st.name)) rd.fail(fmt::format("optimization = '{}': use letters, digits, '_', '-' or '.'", st.name));
  if (root["description"]) st.description = rd.text(root["description"], "description");
}

// The base scene: the scene every design is put into.
void read_base(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  const fs::path dir = fs::absolute(st.file).parent_path();
  ScenePlan& plan = st.plan;
  plan.name = st.name;
  plan.base_dir = dir;
  if (!root["base"] || !root["base"].IsMap()) rd.fail("base: missing or not a map (the scene every design is put into)");
  YAML::Node base = YAML::Clone(root["base"]);
  if (base["from"]) {
    const std::string from_text = rd.text(base["from"], "base.from");
    fs::path from = from_text;
    if (from.is_relative()) from = dir / from;
    std::error_code ec;
    if (!fs::is_regular_file(from, ec)) rd.fail(fmt::format("base.from = '{}': file not found ({})", from_text, from.string()));
    YAML::Node doc;
    try {
      if (studies::is_study_file(from)) {
        if (!base["case"]) rd.fail(fmt::format("base.from = '{}' is a study file: give base.case", from_text));
        const studies::Study s = studies::load_study(from);
        doc = studies::case_document(s, rd.text(base["case"], "base.case"));
      } else {
        if (base["case"]) rd.fail(fmt::format("base.case: '{}' is a scene file, not a study", from_text));
        doc = YAML::LoadFile(from.string());
      }
    } catch (const geometry::InputError& e) {
      rd.fail(fmt::format("base.from = '{}': {}", from_text, e.what()));
    } catch (const YAML::Exception& e) {
      rd.fail(fmt::format("base.from = '{}': {}", from_text, e.msg));
    }
    base.remove("from");
    base.remove("case");
    base = studies::merge_documents(doc, base);
    plan.base_dir = fs::absolute(from).parent_path();
  }
  base.remove("baffles");  // each design brings its own
  base.remove("name");
  // Snapshots cost time and disk and no evaluation reads them; best.yaml gets
  // the base's output keys back.
  st.run_output = base["output"] ? YAML::Clone(base["output"]) : YAML::Node();
  base["output"]["snapshot_every"] = 0;
  plan.base = base;
}

void read_resolution(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  ScenePlan& plan = st.plan;
  if (root["resolution"]) {
    const YAML::Node r = root["resolution"];
    rd.keys(r, "resolution", {"dx", "fine_dx", "rerun_best", "min_layers"});
    if (r["min_layers"]) plan.min_layers = rd.integer(r["min_layers"], "resolution.min_layers");
    if (r["dx"]) plan.search_dx = rd.number(r["dx"], "resolution.dx");
    if (r["fine_dx"] && !r["fine_dx"].IsNull()) plan.fine_dx = rd.number(r["fine_dx"], "resolution.fine_dx");
    if (r["rerun_best"]) st.rerun_best = rd.integer(r["rerun_best"], "resolution.rerun_best");
  }
  if (plan.search_dx == 0.0) {
    const YAML::Node bd = plan.base["resolution"]["dx"];
    plan.search_dx = bd ? rd.number(bd, "base.resolution.dx") : geometry::Scene{}.dx;
  }
  rd.positive(plan.search_dx, "resolution.dx");
  if (plan.fine_dx != 0.0) {
    rd.positive(plan.fine_dx, "resolution.fine_dx");
    if (plan.fine_dx >= plan.search_dx)
      rd.fail(fmt::format("resolution.fine_dx = {}: not finer than the search dx {}", plan.fine_dx, plan.search_dx));
  }
  if (plan.min_layers < 0 || plan.min_layers > 20)
    rd.fail(fmt::format("resolution.min_layers = {}: must be in 0 .. 20", plan.min_layers));
  if (st.rerun_best < 0) rd.fail(fmt::format("resolution.rerun_best = {}: must be >= 0", st.rerun_best));
  if (plan.fine_dx == 0.0) st.rerun_best = 0;
}

// The time and scene keys of each fidelity.
void read_levels(const Reader& rd, const YAML::Node& root, ScenePlan& plan) {
  for (const char* k : {"time", "fine_time"})
    if (root[k] && !root[k].IsMap()) rd.fail(fmt::format("{} = {}: expected a map of scene time keys", k, Reader::show(root[k])));
  for (const char* k : {"search_scene", "fine_scene"}) {
    const YAML::Node n = root[k];
    if (!n) continue;
    if (!n.IsMap()) rd.fail(fmt::format("{} = {}: expected a map of scene keys", k, Reader::show(n)));
    for (const auto& kv : n)
      for (const char* own : {"resolution", "time", "baffles", "name", "motion"})
        if (kv.first.Scalar() == own)
          rd.fail(fmt::format("{}.{}: set by the study itself (resolution.*, time, fine_time, design, excitations)", k, own));
  }
  plan.search_scene = root["search_scene"] ? YAML::Clone(root["search_scene"]) : YAML::Node(YAML::NodeType::Map);
  plan.fine_scene = root["fine_scene"] ? YAML::Clone(root["fine_scene"]) : YAML::Node(YAML::NodeType::Map);
  plan.search_time = root["time"] ? YAML::Clone(root["time"]) : YAML::Node(YAML::NodeType::Map);
  plan.fine_time = root["fine_time"] ? YAML::Clone(root["fine_time"]) : YAML::Clone(plan.search_time);
}

void read_excitations(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  ScenePlan& plan = st.plan;
  // A trade-off may list its excitations under tradeoff: (the same keys).
  const bool in_tradeoff = root["tradeoff"] && root["tradeoff"].IsMap() && root["tradeoff"]["excitations"];
  if (in_tradeoff && root["excitations"])
    rd.fail("tradeoff.excitations: the excitations are given twice (also as 'excitations'); keep one");
  const std::string key = in_tradeoff ? "tradeoff.excitations" : "excitations";
  if (root["excitations"] || in_tradeoff) {
    const YAML::Node ex = in_tradeoff ? root["tradeoff"]["excitations"] : root["excitations"];
    if (!ex.IsSequence() || ex.size() == 0) rd.fail(fmt::format("{} = {}: expected a non-empty list", key, Reader::show(ex)));
    for (std::size_t i = 0; i < ex.size(); ++i) {
      const std::string where = fmt::format("{}[{}]", key, i);
      rd.keys(ex[i], where, {"name", "weight", "motion"});
      if (!ex[i]["name"]) rd.fail(where + ": missing 'name'");
      const std::string nm = rd.text(ex[i]["name"], where + ".name");
      if (!plain_name(nm) || nm.find('/') != std::string::npos)
        rd.fail(fmt::format("{}.name = '{}': use letters, digits, '_', '-' or '.'", where, nm));
      if (std::find(plan.excitation_names.begin(), plan.excitation_names.end(), nm) != plan.excitation_names.end())
        rd.fail(fmt::format("{}.name = '{}': listed twice", where, nm));
      const double w = ex[i]["weight"] ? rd.number(ex[i]["weight"], where + ".weight") : 1.0;
      rd.positive(w, where + ".weight");
      if (ex[i]["motion"] && !ex[i]["motion"].IsMap())
        rd.fail(fmt::format("{}.motion = {}: expected a map of scene motion keys", where, Reader::show(ex[i]["motion"])));
      plan.excitation_names.push_back(nm);
      plan.excitation_motion.push_back(ex[i]["motion"] ? YAML::Clone(ex[i]["motion"]) : YAML::Node(YAML::NodeType::Map));
      st.objective.excitations.push_back({nm, w});
    }
  } else {
    plan.excitation_names = {"base"};
    plan.excitation_motion = {YAML::Node(YAML::NodeType::Map)};
    st.objective.excitations = {{"base", 1.0}};
  }
}

// The bare tank at both resolutions: the base scene must hold. Returns the
// search scene of the first excitation, and sets the contexts from it.
geometry::Scene check_bare_tank(const Reader& rd, OptimizationStudy& st) {
  const ScenePlan& plan = st.plan;
  geometry::Scene bare;
  for (Fidelity f : {Fidelity::search, Fidelity::fine}) {
    if (f == Fidelity::fine && plan.fine_dx == 0.0) continue;
    for (std::size_t e = 0; e < plan.excitation_names.size(); ++e) {
      geometry::Scene s;
      try {
        s = plan.scene({}, f, e);
      } catch (const geometry::SceneError& err) {
        rd.fail(fmt::format("the base scene at the {} dx ({}), excitation {}: {}", to_string(f),
                            f == Fidelity::search ? plan.search_dx : plan.fine_dx, plan.excitation_names[e], err.what()));
      }
      if (studies::excitation_period(s) <= 0)
        rd.fail(fmt::format("excitation {}: motion type '{}' has no period; impact peaks are counted per excitation "
                            "period (roll or sway with omega > 0)",
                            plan.excitation_names[e], geometry::to_string(s.motion.type)));
      if (!s.fluid.depth) rd.fail("base: fluid.depth is needed (design heights are fractions of the filling depth)");
      if (f == Fidelity::search && e == 0) {
        bare = s;
        st.context = context_of(s);
        st.context.min_layers = plan.min_layers;
        if (plan.min_layers > 0 && plan.min_layers * s.dx < geometry::min_plate_thickness(s.dx, s.physics.h_factor))
          rd.fail(fmt::format("resolution.min_layers = {}: a stand-in {} spacings thick is thinner than the least "
                              "this dx represents ({:.3g} dx); use at least 3",
                              plan.min_layers, plan.min_layers,
                              geometry::min_plate_thickness(1.0, s.physics.h_factor)));
      }
      if (f == Fidelity::fine && e == 0) {
        st.fine_context = context_of(s);
        st.fine_context.min_layers = plan.min_layers;
      }
    }
  }

  return bare;
}

void read_objective(const Reader& rd, const YAML::Node& root, const geometry::Scene& bare, OptimizationStudy& st) {
  {
    if (!root["objective"]) rd.fail("missing 'objective' (terms: {QUANTITY: weight, ...})");
    const YAML::Node o = root["objective"];
    rd.keys(o, "objective", {"terms", "combine", "peaks"});
    if (o["combine"]) st.objective.combine = rd.word(o["combine"], "objective.combine", {"weighted", "worst"});
    if (o["peaks"]) st.peaks = rd.word(o["peaks"], "objective.peaks", {"filtered", "raw"});
    if (!o["terms"] || !o["terms"].IsMap() || o["terms"].size() == 0)
      rd.fail("objective.terms: expected a map QUANTITY: weight (probe names, left, right, bottom, top, baffle_fx, baffle_fy)");
    std::vector<std::string> known;
    for (const auto& p : bare.probes) known.push_back(p.name);
    for (const char* w : {"left", "right", "bottom", "top", "baffle_fx", "baffle_fy"}) known.push_back(w);
    double wsum = 0.0;
    for (const auto& kv : o["terms"]) {
      const std::string q = kv.first.Scalar();
      const std::string key = "objective.terms." + q;
      if (std::find(known.begin(), known.end(), q) == known.end())
        rd.fail(fmt::format("{}: no probe or load of that name ({})", key, fmt::join(known, ", ")));
      const double w = rd.number(kv.second, key);
      rd.positive(w, key, true);
      if (q != "baffle_fx" && q != "baffle_fy") wsum += w;
      // A baffle load has no bare-tank value; it is scaled by the wall load
      // of the same direction.
      const std::string norm = q == "baffle_fx" ? "right" : q == "baffle_fy" ? "bottom" : "";
      st.objective.terms.push_back({q, w, norm});
    }
    if (!(wsum > 0)) rd.fail("objective.terms: the weights of the terms the bare tank has (all but baffle_fx, baffle_fy) sum to 0");
  }
}

void read_design(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (!root["design"]) rd.fail("missing 'design' (family, params, fixed)");
  if (root["design"].IsSequence()) {
    if (root["design"].size() == 0) rd.fail("design = []: give at least one family");
    for (std::size_t i = 0; i < root["design"].size(); ++i) read_space(rd, root["design"][i], fmt::format("design[{}]", i), st);
  } else {
    read_space(rd, root["design"], "design", st);
  }
}

// The designs to compare with (before constraints: a budget may name one).
void read_compare(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  const ScenePlan& plan = st.plan;
  const fs::path dir = fs::absolute(st.file).parent_path();
  if (root["compare"]) {
    const YAML::Node c = root["compare"];
    rd.keys(c, "compare", {"study", "cases", "fine_cases"});
    if (!c["study"] || !c["cases"]) rd.fail("compare: needs 'study' (a study file) and 'cases' (a list of its cases)");
    const std::string stext = rd.text(c["study"], "compare.study");
    fs::path sfile = stext;
    if (sfile.is_relative()) sfile = dir / sfile;
    studies::Study cs;
    try {
      cs = studies::load_study(sfile);
    } catch (const geometry::InputError& e) {
      rd.fail(fmt::format("compare.study = '{}': {}", stext, e.what()));
    }
    if (!c["cases"].IsSequence()) rd.fail(fmt::format("compare.cases = {}: expected a list of case names", Reader::show(c["cases"])));
    std::set<std::string> fine_set;
    const bool fine_given = static_cast<bool>(c["fine_cases"]);
    if (fine_given) {
      if (!c["fine_cases"].IsSequence())
        rd.fail(fmt::format("compare.fine_cases = {}: expected a list of case names", Reader::show(c["fine_cases"])));
      for (std::size_t k = 0; k < c["fine_cases"].size(); ++k)
        fine_set.insert(rd.text(c["fine_cases"][k], fmt::format("compare.fine_cases[{}]", k)));
    }
    for (std::size_t k = 0; k < c["cases"].size(); ++k) {
      const std::string key = fmt::format("compare.cases[{}]", k);
      CompareCase cc;
      cc.name = rd.text(c["cases"][k], key);
      YAML::Node doc;
      try {
        doc = studies::case_document(cs, cc.name);
      } catch (const geometry::InputError& e) {
        rd.fail(fmt::format("{} = '{}': {}", key, cc.name, e.what()));
      }
      cc.baffles = doc["baffles"] ? YAML::Clone(doc["baffles"]) : YAML::Node(YAML::NodeType::Sequence);
      if (!cc.baffles.IsSequence() || cc.baffles.size() == 0)
        rd.fail(fmt::format("{} = '{}': the case has no baffles to compare with", key, cc.name));
      cc.family = cc.baffles.size() == 1 && cc.baffles[0]["type"] ? cc.baffles[0]["type"].Scalar() : "mixed";
      cc.fine = plan.fine_dx > 0 && (!fine_given || fine_set.count(cc.name));
      // Plates (for the material) from a parse at a dx fine enough for any
      // plate: a design too thin for the search dx is still a layout, and its
      // evaluation records that it cannot be represented there.
      try {
        // The plates as designed, not their stand-ins.
        YAML::Node doc = plan.document(Fidelity::search, 0);
        doc["resolution"]["dx"] = 0.001;
        doc["time"]["dt"] = "adaptive";
        const geometry::Scene parsed =
            geometry::with_baffles(geometry::parse_scene(doc, plan.base_dir), geometry::read_baffles(cc.baffles));
        cc.layout = given_layout(cc.family, cc.baffles, parsed);
      } catch (const geometry::SceneError& e) {
        rd.fail(fmt::format("{} = '{}': its baffles do not fit this study's scene: {}", key, cc.name, e.what()));
      }
      cc.layout.family = cc.family;
      st.compare.push_back(std::move(cc));
    }
    for (const auto& n : fine_set)
      if (std::none_of(st.compare.begin(), st.compare.end(), [&](const CompareCase& x) { return x.name == n; }))
        rd.fail(fmt::format("compare.fine_cases: '{}' is not in compare.cases", n));
  }
}

void read_constraints(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (root["constraints"]) {
    const YAML::Node c = root["constraints"];
    rd.keys(c, "constraints", {"material_area", "material_length", "wall_clearance", "roof_clearance",
                               "bottom_clearance", "plate_clearance", "probe_clearance", "min_thickness",
                               "min_length", "tolerance"});
    auto budget = [&](const char* k, bool area) -> double {
      const YAML::Node v = c[k];
      if (!v || v.IsNull()) return 0.0;
      const std::string key = std::string("constraints.") + k;
      if (v.IsScalar()) {
        // A compared case's name: "the same material as the paper's case 10".
        for (const auto& cc : st.compare)
          if (cc.name == v.Scalar()) {
            const MaterialUse m = material_of(cc.layout);
            return area ? m.area : m.length;
          }
      }
      if (v.IsScalar() && !v.Scalar().empty() && std::isalpha(static_cast<unsigned char>(v.Scalar()[0])))
        rd.fail(fmt::format("{} = '{}': neither a number nor a case of compare.cases", key, v.Scalar()));
      const double x = rd.number(v, key);
      rd.positive(x, key);
      return x;
    };
    st.constraints.material_area = budget("material_area", true);
    st.constraints.material_length = budget("material_length", false);
    auto length = [&](const char* k, double& out) {
      if (!c[k]) return;
      out = rd.number(c[k], std::string("constraints.") + k);
      rd.positive(out, std::string("constraints.") + k, true);
    };
    length("wall_clearance", st.constraints.wall_clearance);
    length("roof_clearance", st.constraints.roof_clearance);
    length("bottom_clearance", st.constraints.bottom_clearance);
    length("plate_clearance", st.constraints.plate_clearance);
    length("probe_clearance", st.constraints.probe_clearance);
    length("min_thickness", st.constraints.min_thickness);
    length("min_length", st.constraints.min_length);
    length("tolerance", st.constraints.tolerance);
  }
}

void read_optimizer(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (root["optimizer"]) {
    const YAML::Node o = root["optimizer"];
    rd.keys(o, "optimizer", {"algorithm", "max_evals", "max_calls", "starts", "seed", "xtol", "ftol", "initial_step",
                             "population", "polish", "repair_slope"});
    LoopOptions& lo = st.optimizer;
    if (o["algorithm"]) {
      const std::string a = rd.text(o["algorithm"], "optimizer.algorithm");
      const auto& names = algorithm_names();
      if (std::find(names.begin(), names.end(), a) == names.end())
        rd.fail(fmt::format("optimizer.algorithm = '{}': unknown algorithm ({})", a, fmt::join(names, ", ")));
      lo.algorithm = a;
    }
    auto whole = [&](const char* k, int& out, int least) {
      if (!o[k]) return;
      out = rd.integer(o[k], std::string("optimizer.") + k);
      if (out < least) rd.fail(fmt::format("optimizer.{} = {}: must be >= {}", k, out, least));
    };
    whole("max_evals", lo.max_evals, 1);
    whole("max_calls", lo.max_calls, 0);
    whole("starts", lo.starts, 1);
    whole("population", lo.population, 0);
    int seed = static_cast<int>(lo.seed);
    whole("seed", seed, 0);
    lo.seed = static_cast<unsigned>(seed);
    auto frac = [&](const char* k, double& out, double lo_, double hi_, bool lo_open) {
      if (!o[k]) return;
      out = rd.number(o[k], std::string("optimizer.") + k);
      if ((lo_open ? out <= lo_ : out < lo_) || out > hi_)
        rd.fail(fmt::format("optimizer.{} = {}: must be in {}{}, {}]", k, out, lo_open ? "(" : "[", lo_, hi_));
    };
    frac("xtol", lo.xtol, 0.0, 1.0, true);
    frac("ftol", lo.ftol, 0.0, 1e9, false);
    frac("initial_step", lo.initial_step, 0.0, 1.0, true);
    frac("polish", lo.polish, 0.0, 0.9, false);
    frac("repair_slope", lo.repair_slope, 0.0, 1e9, true);
  }
  if (st.optimizer.algorithm == "bobyqa")
    for (std::size_t i = 0; i < st.spaces.size(); ++i)
      if (st.spaces[i].size() < 2)
        rd.fail(fmt::format("optimizer.algorithm = 'bobyqa': needs at least 2 free parameters (family {} has {}); use "
                            "cobyla or sbplx",
                            st.spaces[i].family, st.spaces[i].size()));
}

void read_penalty(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (root["penalty"]) {
    const YAML::Node p = root["penalty"];
    rd.keys(p, "penalty", {"infeasible", "slope", "failed"});
    if (p["infeasible"]) st.penalty.infeasible = rd.number(p["infeasible"], "penalty.infeasible");
    if (p["slope"]) st.penalty.slope = rd.number(p["slope"], "penalty.slope");
    if (p["failed"]) st.penalty.failed = rd.number(p["failed"], "penalty.failed");
    rd.positive(st.penalty.infeasible, "penalty.infeasible");
    rd.positive(st.penalty.slope, "penalty.slope", true);
    rd.positive(st.penalty.failed, "penalty.failed");
  }
}

void check_feasible(const Reader& rd, const OptimizationStudy& st) {
  // A design space with no feasible point is a study that cannot work (a
  // fixed thickness below what the search dx represents, bounds that put every
  // plate through the roof): refuse it before the bare tank costs a run.
  for (std::size_t i = 0; i < st.spaces.size(); ++i) {
    const DesignSpace& sp = st.spaces[i];
    if (const auto w0 = no_feasible_start(sp, st.optimizer.seed, st.context, st.constraints)) {
      const std::string where = st.spaces.size() > 1 ? fmt::format("design[{}]", i) : "design";
      rd.fail(fmt::format("{} ({}): no feasible design among the start point and 200 random points at dx = {}; "
                          "the start point fails {} = {:.3g}: {}",
                          where, sp.family, st.context.dx, w0->name, w0->value, w0->detail));
    }
  }
}

// The trade-off's material budgets: numbers (m^2/m) or compared cases'
// names, as a list or as {from, to, points} (evenly spaced). The study's
// feasibility check then runs under the largest budget.
void read_tradeoff(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (!root["tradeoff"]) return;
  const YAML::Node t = root["tradeoff"];
  if (!t.IsMap()) rd.fail(fmt::format("tradeoff = {}: expected a map (material, excitations, fine)", Reader::show(t)));
  rd.keys(t, "tradeoff", {"material", "excitations", "fine"});
  if (root["constraints"] && root["constraints"]["material_area"])
    rd.fail("constraints.material_area: a trade-off sweeps the material budget (tradeoff.material); remove it");
  TradeoffSpec spec;
  auto budget = [&](const YAML::Node& v, const std::string& key) -> Budget {
    if (v.IsScalar() && !v.Scalar().empty() && std::isalpha(static_cast<unsigned char>(v.Scalar()[0]))) {
      for (const auto& cc : st.compare)
        if (cc.name == v.Scalar()) return {cc.name, material_of(cc.layout).area};
      rd.fail(fmt::format("{} = '{}': neither a number (m^2/m) nor a case of compare.cases", key, v.Scalar()));
    }
    const double x = rd.number(v, key);
    rd.positive(x, key);
    return {fmt::format("{:.4g}", x), x};
  };
  const YAML::Node m = t["material"];
  if (!m) rd.fail("tradeoff.material: missing (a list of budgets in m^2/m or case names, or {from, to, points})");
  if (m.IsSequence()) {
    if (m.size() == 0) rd.fail("tradeoff.material = []: give at least one budget");
    for (std::size_t i = 0; i < m.size(); ++i) spec.budgets.push_back(budget(m[i], fmt::format("tradeoff.material[{}]", i)));
  } else if (m.IsMap()) {
    rd.keys(m, "tradeoff.material", {"from", "to", "points"});
    if (!m["from"] || !m["to"] || !m["points"]) rd.fail("tradeoff.material: a range needs from, to and points");
    const Budget a = budget(m["from"], "tradeoff.material.from"), b = budget(m["to"], "tradeoff.material.to");
    const int n = rd.integer(m["points"], "tradeoff.material.points");
    if (n < 2 || n > 50) rd.fail(fmt::format("tradeoff.material.points = {}: must be in [2, 50]", n));
    if (!(b.area > a.area))
      rd.fail(fmt::format("tradeoff.material: to ({} = {:.5g}) must be above from ({} = {:.5g})", b.label, b.area, a.label, a.area));
    for (int i = 0; i < n; ++i) {
      if (i == 0) spec.budgets.push_back(a);
      else if (i == n - 1) spec.budgets.push_back(b);
      else {
        const double x = a.area + (b.area - a.area) * i / (n - 1);
        spec.budgets.push_back({fmt::format("{:.4g}", x), x});
      }
    }
  } else {
    rd.fail(fmt::format("tradeoff.material = {}: expected a list or {{from, to, points}}", Reader::show(m)));
  }
  std::sort(spec.budgets.begin(), spec.budgets.end(), [](const Budget& x, const Budget& y) { return x.area < y.area; });
  for (std::size_t i = 1; i < spec.budgets.size(); ++i)
    if (spec.budgets[i].area <= spec.budgets[i - 1].area * (1 + 1e-9))
      rd.fail(fmt::format("tradeoff.material: budgets {} and {} are the same ({:.5g} m^2/m)", spec.budgets[i - 1].label,
                          spec.budgets[i].label, spec.budgets[i].area));
  if (t["fine"]) spec.fine = rd.word(t["fine"], "tradeoff.fine", {"budgets", "front", "none"});
  if (st.plan.fine_dx == 0.0) spec.fine = "none";
  st.constraints.material_area = spec.budgets.back().area;
  st.tradeoff = spec;
}

void read_output(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (root["output"]) {
    rd.keys(root["output"], "output", {"keep_runs"});
    if (root["output"]["keep_runs"])
      st.keep_runs = rd.word(root["output"]["keep_runs"], "output.keep_runs", {"none", "fine", "all"});
  }
}

}  // namespace

OptimizationStudy load_optimization_study(const fs::path& file, const std::vector<std::string>& overrides) {
  const Reader rd(file.string());
  const YAML::Node root = load_root(rd, file, overrides);
  OptimizationStudy st;
  st.file = file;
  st.document = YAML::Clone(root);
  read_name(rd, root, st);
  read_base(rd, root, st);
  read_resolution(rd, root, st);
  read_levels(rd, root, st.plan);
  read_excitations(rd, root, st);
  const geometry::Scene bare = check_bare_tank(rd, st);
  read_objective(rd, root, bare, st);
  read_design(rd, root, st);
  read_compare(rd, root, st);
  read_constraints(rd, root, st);
  read_tradeoff(rd, root, st);
  read_optimizer(rd, root, st);
  read_penalty(rd, root, st);
  check_feasible(rd, st);
  read_output(rd, root, st);
  return st;
}

}  // namespace optimize
