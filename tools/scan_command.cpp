#include "tools/scan_command.hpp"

#include <cstdio>

#include "robot/input_error.hpp"
#include "sim/laser/embree_scene.hpp"
#include "sim/laser/laser_model.hpp"
#include "sim/physics_world.hpp"
#include "sim/world.hpp"
#include "tools/point_cloud_file.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::tools {

namespace fs = std::filesystem;

int scan_command(const ScanOptions& options) {
  Scenario scenario;
  std::optional<sim::World> world;
  try {
    scenario = load_scenario(options.scenario, options.overrides);
    world.emplace(sim::World::build(scenario.world, scenario.seed));
  } catch (const robot::InputError& e) {
    std::fprintf(stderr, "crossbench: invalid input:\n");
    for (const auto& p : e.problems()) std::fprintf(stderr, "  %s\n", p.to_string().c_str());
    return 2;
  }
  if (scenario.simulation.lasers.empty()) {
    std::fprintf(stderr, "crossbench: %s has no sensors to scan with\n", options.scenario.c_str());
    return 2;
  }
  const fs::path dir =
      options.out.value_or(fs::path("runs") / (options.scenario.stem().string() + "-scan"));
  fs::create_directories(dir);

  // Let the rover settle onto the ground for a second, brakes on, before it looks.
  sim::PhysicsWorld physics(*world, scenario.robot, scenario.simulation.start_xy_yaw,
                            scenario.simulation.physics);
  physics.set_wheel_rates(std::vector<double>(scenario.robot.wheels.size(), 0.0));
  robot::TimeNs t = 0;
  while (t < robot::kNsPerSecond) physics.step(t += physics.step_ns());
  const sim::VehicleState state = physics.vehicle_state();
  sim::laser::EmbreeScene scene(*world, scenario.robot);
  scene.update(t, state.T_world_base, state.wheel_angles);

  for (const auto& config : scenario.simulation.lasers) {
    sim::laser::LaserModel laser(config, world->materials(), scenario.simulation.robot_material,
                                 scenario.seed);
    const Eigen::Isometry3d T_world_sensor = state.T_world_base *
                                             scenario.robot.T_base_link(config.mount_link).value() *
                                             config.T_mount_sensor;
    std::vector<CloudPoint> measured, truth;
    std::vector<robot::LaserReturn> returns;
    const robot::TimeNs period = config.pattern->scan_period(), step = physics.step_ns();
    for (robot::TimeNs t0 = 0; t0 < period; t0 += step) {
      returns.clear();
      laser.scan(t0, std::min(t0 + step, period), T_world_sensor, T_world_sensor, scene, 1,
                 returns);
      for (std::size_t i = 0; i < returns.size(); ++i) {
        const auto& ray = laser.last_rays()[i];
        const auto& hit = laser.last_hits()[i];
        const double time_s = robot::to_seconds(returns[i].stamp);
        if (returns[i].range > 0.f) {
          measured.push_back(
              {ray.origin + returns[i].range * ray.direction, time_s, returns[i].intensity, 1});
        }
        if (hit.range > 0.f) {
          const std::uint8_t status = returns[i].range > 0.f ? 1 : (hit.robot ? 3 : 2);
          truth.push_back({ray.origin + hit.range * ray.direction, time_s, 0.f, status});
        }
      }
    }
    write_ply(dir / (config.name + ".ply"), measured,
              "crossbench scan: measured returns, world frame; status 1 = return");
    write_ply(dir / (config.name + "_truth.ply"), truth,
              "crossbench scan: true hits, world frame; status 1 = returned, 2 = no echo (dark, "
              "grazing, glitter), "
              "3 = no echo from the robot itself");
    std::printf("%s: %zu returns of %zu true hits in one scan of %.2f s\n", config.name.c_str(),
                measured.size(), truth.size(), robot::to_seconds(period));
  }
  std::printf("results: %s\n", fs::absolute(dir).lexically_normal().string().c_str());
  return 0;
}

}  // namespace crossbench::tools
