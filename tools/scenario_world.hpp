#pragma once
// What the commands that look at a world without running it (scan, preview, calibrate) start
// with: the scenario and its built world, or every problem printed to stderr.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/world.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::tools {

struct ScenarioWorld {
  Scenario scenario;
  std::optional<sim::World> world;  // always set when returned
};

// nullopt after printing "crossbench: invalid input:" and each problem.
std::optional<ScenarioWorld> load_scenario_world(const std::filesystem::path& file,
                                                 const std::vector<std::string>& overrides);

}  // namespace crossbench::tools
