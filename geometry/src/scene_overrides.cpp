// Command-line overrides (--set key.path=value) of a scene document.
#include "scene_parts.hpp"

#include <yaml-cpp/yaml.h>
#include <fmt/format.h>

namespace geometry::scene_parts {

std::vector<std::string> split_key(const std::string& key, const std::string& override_text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part(trim(std::string_view(key).substr(start, dot == std::string::npos ? std::string::npos : dot - start)));
    if (part.empty()) fail(fmt::format("override '{}': empty key component (expected key.path=value)", override_text));
    parts.push_back(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// Walks (creating maps where setting) to the parent of the last key. Nodes are
// passed by value: yaml-cpp's Node::operator= would overwrite the referenced
// node instead of rebinding, so recursion keeps each level's handle separate.
void set_path(YAML::Node node, const std::vector<std::string>& parts, std::size_t i, const YAML::Node& value,
              const std::string& override_text) {
  const std::string& key = parts[i];
  const std::string so_far = fmt::format("{}", fmt::join(parts.begin(), parts.begin() + static_cast<std::ptrdiff_t>(i) + 1, "."));
  if (i + 1 == parts.size()) {
    if (value.IsNull()) {
      node.remove(key);
    } else {
      node[key] = value;
    }
    return;
  }
  const YAML::Node& cnode = node;  // const lookup: no placeholder entry for a missing key
  const YAML::Node existing = cnode[key];
  if (!existing || existing.IsNull()) {
    if (value.IsNull()) return;  // removing below a missing map: nothing to do
    node[key] = YAML::Node(YAML::NodeType::Map);
  } else if (!existing.IsMap()) {
    fail(fmt::format("override '{}': '{}' is not a map", override_text, so_far));
  }
  set_path(node[key], parts, i + 1, value, override_text);
}

}  // namespace geometry::scene_parts
