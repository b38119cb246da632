#include "tools/validate_command.hpp"

#include <algorithm>
#include <cstdio>

#include "robot/input_error.hpp"
#include "sim/world.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::tools {

int validate_command(const ValidateOptions& options) {
  int invalid = 0;
  for (const auto& file : options.files) {
    std::vector<robot::InputProblem> problems;
    try {
      const Scenario scenario = load_scenario(file, options.overrides);
      // Terrain files and meshes are read only when the world is built.
      sim::World::build(scenario.world, scenario.seed);
    } catch (const robot::InputError& e) {
      problems = e.problems();
    }
    if (problems.empty()) {
      std::printf("%s: valid\n", file.string().c_str());
      continue;
    }
    ++invalid;
    std::stable_sort(problems.begin(), problems.end(),
                     [](const auto& a, const auto& b) { return a.line < b.line; });
    std::printf("%s: %zu problem%s\n", file.string().c_str(), problems.size(),
                problems.size() == 1 ? "" : "s");
    for (const auto& p : problems) {
      // Problems found while building the world may not know their file.
      robot::InputProblem named = p;
      if (named.file.empty()) named.file = file.string();
      std::printf("  %s\n", named.to_string().c_str());
    }
  }
  if (options.files.size() > 1)
    std::printf("%zu of %zu files valid\n", options.files.size() - invalid, options.files.size());
  return invalid == 0 ? 0 : 1;
}

}  // namespace crossbench::tools
