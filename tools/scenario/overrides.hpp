#pragma once
// Command-line overrides of scenario values: `--set a.b[2].c=VALUE`, dots for keys and [i]
// for list items; VALUE is parsed as YAML, so `--set goal=[1,2]` sets a list.
#include <yaml-cpp/yaml.h>

#include <string>

#include "tools/scenario/yaml_reader.hpp"

namespace crossbench::tools {

// Applies one `PATH=VALUE` to the document; problems (bad syntax, an index past the end of a
// list) go to `diagnostics`. The path is registered so later problems name the --set.
void apply_override(YAML::Node& root, const std::string& assignment, Diagnostics& diagnostics);

}  // namespace crossbench::tools
