#include "tools/scenario_world.hpp"

#include <cstdio>

#include "robot/input_error.hpp"

namespace crossbench::tools {

std::optional<ScenarioWorld> load_scenario_world(const std::filesystem::path& file,
                                                 const std::vector<std::string>& overrides) {
  ScenarioWorld out;
  try {
    out.scenario = load_scenario(file, overrides);
    out.world.emplace(sim::World::build(out.scenario.world, out.scenario.seed));
  } catch (const robot::InputError& e) {
    std::fprintf(stderr, "crossbench: invalid input:\n");
    for (const auto& p : e.problems()) std::fprintf(stderr, "  %s\n", p.to_string().c_str());
    return std::nullopt;
  }
  return out;
}

}  // namespace crossbench::tools
