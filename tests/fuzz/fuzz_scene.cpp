// Scene YAML and --set overrides. The input is the scene's text; lines after
// a line "#--set" are overrides (key.path=value), as on the command line.
#include <string>
#include <vector>
#include "geometry/scene.hpp"
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  if (const auto at = text.find("\n#--set\n"); at != std::string::npos) {
    std::string rest = text.substr(at + 8);
    text.resize(at + 1);
    std::size_t b = 0;
    while (b < rest.size()) {
      const std::size_t e = rest.find('\n', b);
      overrides.push_back(rest.substr(b, e == std::string::npos ? std::string::npos : e - b));
      if (e == std::string::npos) break;
      b = e + 1;
    }
  }
  const auto file = slosh_fuzz::write_input("scene.yaml", text);
  slosh_fuzz::under_contract([&] { (void)geometry::load_scene(file, overrides); });
  return 0;
}
