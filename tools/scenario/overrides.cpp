#include "tools/scenario/overrides.hpp"

#include <cctype>
#include <variant>
#include <vector>

namespace crossbench::tools {
namespace {

using Step = std::variant<std::string, std::size_t>;

bool all_digits(const std::string& s) {
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return !s.empty();
}

// "a.b[2].c" -> {"a", "b", 2, "c"}; nullopt-like empty result on bad syntax.
bool parse_path(const std::string& path, std::vector<Step>& steps) {
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) return false;
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (!all_digits(digits)) return false;
      steps.emplace_back(static_cast<std::size_t>(std::stoul(digits)));
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end - i);
    if (key.empty()) return false;
    steps.emplace_back(key);
    i = end == std::string::npos ? path.size() : end;
    if (i < path.size() && path[i] == '.') ++i;
  }
  return !steps.empty();
}

// The path of the first `count` steps, as it is written.
std::string written(const std::vector<Step>& steps, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) {
    if (const auto* key = std::get_if<std::string>(&steps[i])) {
      if (!out.empty()) out += '.';
      out += *key;
    } else {
      out += '[';
      out += std::to_string(std::get<std::size_t>(steps[i]));
      out += ']';
    }
  }
  return out;
}

}  // namespace

void apply_override(YAML::Node& root, const std::string& assignment, Diagnostics& diagnostics) {
  const std::size_t eq = assignment.find('=');
  std::vector<Step> steps;
  const std::string path = eq == std::string::npos ? assignment : assignment.substr(0, eq);
  const auto fail = [&](const std::string& message) {
    diagnostics.add({"--set " + assignment, 0, 0, path, message});
  };
  if (eq == std::string::npos || !parse_path(path, steps)) {
    fail("expected --set PATH=VALUE, PATH made of keys joined by dots and [i] list indices");
    return;
  }
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    fail("value is not valid YAML: " + e.msg);
    return;
  }
  // yaml-cpp nodes are handles: walking with copies edits the document in place.
  YAML::Node node = root;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const bool last = i + 1 == steps.size();
    if (const auto* key = std::get_if<std::string>(&steps[i])) {
      if (node.IsDefined() && !node.IsNull() && !node.IsMap()) {
        const std::string above = i == 0 ? "the scenario" : written(steps, i);
        if (node.IsSequence()) {
          // `sensors.0.noise` for `sensors[0].noise`: say how a list item is written.
          std::string item = above;
          item += '[';
          item += all_digits(*key) ? *key : std::string("i");
          item += ']';
          fail("'" + *key + "' is a key, but " + above + " is a list (" +
               std::to_string(node.size()) + (node.size() == 1 ? " item" : " items") +
               "): an item is " + item);
        } else {
          fail("'" + *key + "' is a key, but " + above + " is a single value, not a map");
        }
        return;
      }
      if (last) {
        node[*key] = value;
      } else {
        node.reset(node[*key]);  // reset rebinds the handle; = would overwrite the node
      }
    } else {
      const std::size_t index = std::get<std::size_t>(steps[i]);
      if (!node.IsSequence() || index >= node.size()) {
        fail("index [" + std::to_string(index) + "] is past the end of the list (" +
             std::to_string(node.IsSequence() ? node.size() : 0) + " items)");
        return;
      }
      if (last) {
        node[index] = value;
      } else {
        node.reset(node[index]);
      }
    }
  }
  diagnostics.add_override(path, assignment);
}

}  // namespace crossbench::tools
