// The resolved-scene record and hash that decide when a finished run is reused.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <string>
#include "geometry/scene.hpp"
#include "studies/scene_record.hpp"

namespace {

geometry::Scene scene_of(const std::string& text) { return geometry::parse_scene(YAML::Load(text), "."); }

}  // namespace

TEST_CASE("scene_record: defaults written out or left implicit give the same hash", "[scene_record]") {
  const auto a = scene_of("name: s\ntank: {length: 1.2, height: 0.6}\nfluid: {depth: 0.12}\nresolution: {dx: 0.02}\n");
  const auto b = scene_of(
      "name: s\nresolution: {dx: 0.02}\nfluid: {depth: 0.12}\ntank: {height: 0.6, length: 1.2, wall_layers: 4}\n"
      "physics: {c0: 25, gamma: 7}\n");
  CHECK(studies::scene_hash(a) == studies::scene_hash(b));
  CHECK(studies::scene_hash(a).size() == 16);
}

TEST_CASE("scene_record: any change that affects the run changes the hash", "[scene_record]") {
  const std::string base = "name: s\nfluid: {depth: 0.12}\nresolution: {dx: 0.02}\n";
  const auto h0 = studies::scene_hash(scene_of(base));
  CHECK(studies::scene_hash(scene_of(base + "physics: {alpha: 0.04}\n")) != h0);
  CHECK(studies::scene_hash(scene_of("name: s\nfluid: {depth: 0.12}\nresolution: {dx: 0.021}\n")) != h0);
  CHECK(studies::scene_hash(scene_of(base + "motion: {type: roll, amplitude_deg: 8, omega: 3.357}\n")) != h0);
  CHECK(studies::scene_hash(scene_of(base + "baffles: [{type: vertical, x: 0.6, height: 0.1, thickness: 0.06}]\n")) !=
        h0);
  CHECK(studies::scene_hash(scene_of(base + "time: {end: 2.0}\n")) != h0);
}
