#include "tools/scan_command.hpp"

#include <cstdio>

#include "sim/world.hpp"
#include "tools/point_cloud_file.hpp"
#include "tools/scenario/scenario.hpp"
#include "tools/scenario_world.hpp"
#include "tools/start_scan.hpp"

namespace crossbench::tools {

namespace fs = std::filesystem;

int scan_command(const ScanOptions& options) {
  std::optional<ScenarioWorld> loaded = load_scenario_world(options.scenario, options.overrides);
  if (!loaded) return 2;
  const Scenario& scenario = loaded->scenario;
  const std::optional<sim::World>& world = loaded->world;
  if (scenario.simulation.lasers.empty()) {
    std::fprintf(stderr, "crossbench: %s has no sensors to scan with\n", options.scenario.c_str());
    return 2;
  }
  const fs::path dir =
      options.out.value_or(fs::path("runs") / (options.scenario.stem().string() + "-scan"));
  fs::create_directories(dir);

  for (const StartScan& scan : scan_from_start(scenario, *world)) {
    write_ply(dir / (scan.sensor + ".ply"), scan.measured,
              "crossbench scan: measured returns, world frame; status 1 = return");
    write_ply(dir / (scan.sensor + "_truth.ply"), scan.truth,
              "crossbench scan: true hits, world frame; status 1 = returned, 2 = no echo (dark, "
              "grazing, glitter), 3 = no echo from the robot itself");
    std::printf("%s: %zu returns of %zu true hits in one scan of %.2f s\n", scan.sensor.c_str(),
                scan.measured.size(), scan.truth.size(), scan.period_s);
  }
  std::printf("results: %s\n", fs::absolute(dir).lexically_normal().string().c_str());
  return 0;
}

}  // namespace crossbench::tools
