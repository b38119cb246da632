#include "tools/start_scan.hpp"

#include <algorithm>

#include "sim/laser/embree_scene.hpp"
#include "sim/laser/laser_model.hpp"
#include "sim/physics_world.hpp"

namespace crossbench::tools {

std::vector<StartScan> scan_from_start(const Scenario& scenario, const sim::World& world) {
  // Brakes on while the rover settles.
  sim::PhysicsWorld physics(world, scenario.robot, scenario.simulation.start_xy_yaw,
                            scenario.simulation.physics);
  physics.set_wheel_rates(std::vector<double>(scenario.robot.wheels.size(), 0.0));
  robot::TimeNs t = 0;
  while (t < robot::kNsPerSecond) physics.step(t += physics.step_ns());
  const sim::VehicleState state = physics.vehicle_state();
  sim::laser::EmbreeScene scene(world, scenario.robot);
  scene.update(t, state.T_world_base, state.wheel_angles);

  std::vector<StartScan> scans;
  for (const auto& config : scenario.simulation.lasers) {
    sim::laser::LaserModel laser(config, world.materials(), scenario.simulation.robot_material,
                                 scenario.seed);
    const Eigen::Isometry3d T_world_sensor = state.T_world_base *
                                             scenario.robot.T_base_link(config.mount_link).value() *
                                             config.T_mount_sensor;
    StartScan scan;
    scan.sensor = config.name;
    std::vector<robot::LaserReturn> returns;
    const robot::TimeNs period = config.pattern->scan_period(), step = physics.step_ns();
    scan.period_s = robot::to_seconds(period);
    for (robot::TimeNs t0 = 0; t0 < period; t0 += step) {
      returns.clear();
      laser.scan(t0, std::min(t0 + step, period), T_world_sensor, T_world_sensor, scene, 1,
                 returns);
      const std::vector<sim::laser::Ray> rays = laser.last_rays();
      const std::vector<sim::laser::Hit> hits = laser.last_hits();
      for (std::size_t i = 0; i < returns.size(); ++i) {
        const auto& ray = rays[i];
        const auto& hit = hits[i];
        const double time_s = robot::to_seconds(returns[i].stamp);
        if (returns[i].range > 0.f) {
          scan.measured.push_back(
              {ray.origin + returns[i].range * ray.direction, time_s, returns[i].intensity, 1});
        }
        if (hit.range > 0.f) {
          const std::uint8_t status = returns[i].range > 0.f ? 1 : (hit.robot ? 3 : 2);
          scan.truth.push_back({ray.origin + hit.range * ray.direction, time_s, 0.f, status});
        }
      }
    }
    scans.push_back(std::move(scan));
  }
  return scans;
}

}  // namespace crossbench::tools
