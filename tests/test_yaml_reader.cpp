// The shared YAML reader (geometry/yaml_reader.hpp): typed scalars, closed
// maps and the one-line "<source>: <key.path> = <value>: <what is wrong>" errors.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "geometry/yaml_reader.hpp"
#include "support.hpp"

namespace {

using geometry::YamlMap;
using geometry::YamlReader;

struct TestError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void raise_test_error(const std::string& message) { throw TestError(message); }

const YamlReader kReader("input.yaml", raise_test_error);
const YamlReader kListing("input.yaml", raise_test_error, YamlReader::AllowedKeys::listed);

// The message of the TestError that f throws; it must be one.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const TestError& e) {
    return e.what();
  }
  FAIL("no TestError thrown");
  return "";
}

YAML::Node node(const char* text) { return YAML::Load(text); }

}  // namespace

TEST_CASE("yaml reader: numbers are whole, finite and locale independent", "[yaml]") {
  CHECK(kReader.number(node("0.024"), "t") == 0.024);
  CHECK(kReader.number(node("+1e-3"), "t") == 1e-3);
  CHECK(kReader.number(node("010"), "t") == 10.0);
  CHECK(error_of([] { kReader.number(node("long"), "tank.length"); }) ==
        "input.yaml: tank.length = 'long': expected a number");
  CHECK(error_of([] { kReader.number(node("1.5m"), "tank.length"); }) ==
        "input.yaml: tank.length = '1.5m': expected a number");
  CHECK(error_of([] { kReader.number(node(".inf"), "fluid.depth"); }) ==
        "input.yaml: fluid.depth = '.inf': expected a finite number");
  CHECK(error_of([] { kReader.number(node("[1, 2]"), "x"); }) == "input.yaml: x = [1, 2]: expected a number");
  CHECK(error_of([] { kReader.number(YAML::Node(), "time.end"); }) ==
        "input.yaml: time.end = (empty): expected a number");
}

TEST_CASE("yaml reader: integers, booleans, strings, names and words", "[yaml]") {
  CHECK(kReader.integer(node("4"), "n") == 4);
  CHECK(kReader.integer(node("1e3"), "n") == 1000);
  CHECK(error_of([] { kReader.integer(node("2.5"), "tank.wall_layers"); }) ==
        "input.yaml: tank.wall_layers = '2.5': expected an integer");
  CHECK(error_of([] { kReader.integer(node("1e12"), "n"); }) == "input.yaml: n = '1e12': expected an integer");
  CHECK(kReader.boolean(node("true"), "b"));
  CHECK(error_of([] { kReader.boolean(node("maybe"), "physics.shepard_walls"); }) ==
        "input.yaml: physics.shepard_walls = 'maybe': expected true or false");
  CHECK(kReader.string(node("''"), "s").empty());
  CHECK(error_of([] { kReader.name(node("'  '"), "name"); }) == "input.yaml: name = '  ': must not be empty");
  CHECK(kReader.word(node("worst"), "objective.combine", {"weighted", "worst"}) == "worst");
  CHECK(error_of([] { kReader.word(node("best"), "objective.combine", {"weighted", "worst"}); }) ==
        "input.yaml: objective.combine = 'best': expected one of weighted, worst");
  CHECK(error_of([] { kReader.sequence(node("{name: P1}"), "probes"); }) ==
        "input.yaml: probes = {name: P1}: expected a list");
}

TEST_CASE("yaml reader: range checks name the key and the value", "[yaml]") {
  CHECK_NOTHROW(kReader.positive("dx", 0.006));
  CHECK(error_of([] { kReader.positive("resolution.dx", -0.01); }) == "input.yaml: resolution.dx = -0.01: must be > 0");
  CHECK(error_of([] { kReader.positive("resolution.dx", 0); }) == "input.yaml: resolution.dx = 0: must be > 0");
  CHECK_NOTHROW(kReader.positive("w", 0, true));
  CHECK(error_of([] { kReader.positive("w", -1, true); }) == "input.yaml: w = -1: must be >= 0");
}

TEST_CASE("yaml reader: a map has a closed set of keys, each once", "[yaml]") {
  const YAML::Node doc = node("tank: {length: 1.2, wall_layers: 4}\n");
  const YamlMap top(kReader, doc, "", {"tank", "fluid"});
  CHECK_FALSE(top.has("fluid"));
  const YamlMap tank(kReader, top.required("tank"), top.path("tank"), {"length", "height", "wall_layers"});
  double length = 0, height = 0.6;
  int layers = 0;
  tank.read("length", length);
  tank.read("height", height);  // absent: keeps its default
  tank.read("wall_layers", layers);
  CHECK(length == 1.2);
  CHECK(height == 0.6);
  CHECK(layers == 4);
  CHECK(tank.path("length") == "tank.length");

  CHECK(error_of([&] { (void)top.required("fluid"); }) == "input.yaml: missing 'fluid'");
  CHECK(error_of([&] { (void)tank.required("height"); }) == "input.yaml: tank: missing 'height'");
  CHECK(error_of([] { YamlMap m(kReader, node("{lenght: 1}"), "tank", {"length"}); }) ==
        "input.yaml: unknown key 'tank.lenght'");
  CHECK(error_of([] { YamlMap m(kListing, node("{lenght: 1}"), "tank", {"length", "height"}); }) ==
        "input.yaml: unknown key 'tank.lenght' (length, height)");
  CHECK(error_of([] { YamlMap m(kReader, node("{length: 1, length: 2}"), "tank", {"length"}); }) ==
        "input.yaml: duplicate key 'tank.length'");
  CHECK(error_of([] { YamlMap m(kReader, node("[1, 2]"), "", {"length"}); }) ==
        "input.yaml: (top level) = [1, 2]: expected a map");
  CHECK(error_of([&] {
          const YamlMap m(kReader, node("{length: x}"), "tank", {"length"});
          m.read("length", length);
        }) == "input.yaml: tank.length = 'x': expected a number");
}

TEST_CASE("yaml reader: every message is one line", "[yaml]") {
  CHECK(error_of([] { kReader.fail("a\nb\rc"); }) == "input.yaml: a b c");
  CHECK(geometry::item_path("probes", 2) == "probes[2]");
  CHECK(geometry::key_path("", "tank") == "tank");
  CHECK(geometry::shown(YAML::Node(std::string(100, 'x'))).size() == 60);  // long values are cut
}

TEST_CASE("yaml reader: a file that cannot be read or parsed names the file and the line", "[yaml]") {
  test_support::TempDir dir;
  const auto missing = dir / "none.yaml";
  CHECK(error_of([&] { kReader.load_file(missing); }) == "input.yaml: cannot open '" + missing.string() + "'");
  const auto bad = dir.write("bad.yaml", "a: 1\nb: [1, 2\n");
  const std::string msg = error_of([&] { kReader.load_file(bad); });
  CHECK_THAT(msg, Catch::StartsWith("input.yaml: " + bad.string() + ":") && Catch::Contains("YAML syntax error"));
  CHECK(msg.find('\n') == std::string::npos);
  CHECK(kReader.load_file(dir.write("ok.yaml", "a: 1\n"))["a"].as<int>() == 1);
}
