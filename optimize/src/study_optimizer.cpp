// The study's optimizer section and the penalties the optimizer is handed.
#include <fmt/format.h>
#include "study_reader.hpp"

namespace optimize::detail {

void read_optimizer(const Reader& rd, const YAML::Node& root, OptimizationStudy& st) {
  if (root["optimizer"]) {
    const YAML::Node o = root["optimizer"];
    rd.keys(o, "optimizer", {"algorithm", "max_evals", "max_calls", "starts", "seed", "xtol", "ftol", "initial_step",
                             "population", "polish", "repair_slope", "batch", "initial"});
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
    whole("batch", lo.batch, 1);
    whole("initial", lo.initial, 0);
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
  // Only the surrogate search proposes several designs at once or starts
  // from a space-filling design: elsewhere the keys would be silently idle.
  if (st.optimizer.algorithm != "gp" && root["optimizer"]) {
    for (const char* k : {"batch", "initial"})
      if (root["optimizer"][k])
        rd.fail(fmt::format("optimizer.{} = {}: only optimizer.algorithm = 'gp' takes it (this study's is '{}')", k,
                            k == std::string("batch") ? st.optimizer.batch : st.optimizer.initial,
                            st.optimizer.algorithm));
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

}  // namespace optimize::detail
