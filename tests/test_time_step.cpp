// The adaptive time step rule (sph/time_step.hpp): which criterion sets the step.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <string>
#include "geometry/scene.hpp"
#include "studies/run.hpp"
#include "support.hpp"

namespace {

const std::string kScene = test_support::kSmallRollingScene;

}  // namespace

TEST_CASE("adaptive step: the viscous criterion holds a strongly viscous scene", "[time_step][adaptive]") {
  auto run = [](double alpha) {
    geometry::Scene s = geometry::parse_scene(YAML::Load(kScene), ".");
    s.time.dt = 0.0;
    s.time.end = 0.05;
    s.physics.alpha = alpha;
    studies::RunOptions ro;
    ro.progress = false;
    return studies::run_scene(s, ro).summary;
  };
  const auto weak = run(0.03), strong = run(8.0);
  CHECK(weak["dt_limited_by"]["viscous"] == 0);
  CHECK(weak["dt_limited_by"]["cfl"].get<long>() > 0);
  // dt_v = viscous_cfl h^2 / (alpha h c / 8) = h / (alpha c): below the CFL step 0.2 h / c once alpha > 5.
  CHECK(strong["dt_limited_by"]["viscous"].get<long>() > 0);
  CHECK(strong["dt_range"][1].get<double>() < weak["dt_range"][0].get<double>());
}
