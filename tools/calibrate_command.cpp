#include "tools/calibrate_command.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "mapping/mount_calibration.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"
#include "tools/scenario/scenario.hpp"
#include "tools/scenario_world.hpp"

namespace crossbench::tools {
namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr double kSettle_s = 1.0;  // the rover settles onto its wheels before it looks

// Stands still and keeps one scanner's returns after the settling second.
class StandStill : public robot::Autonomy {
 public:
  explicit StandStill(std::string sensor) : sensor_(std::move(sensor)) {}
  std::string name() const override { return "stand_still"; }
  void start(const robot::MissionGoal&) override {}
  void on_laser_scan(const robot::LaserScan& scan) override {
    if (scan.sensor != sensor_) return;
    for (const auto& r : scan.returns)
      if (r.stamp >= robot::from_seconds(kSettle_s)) returns_.push_back(r);
  }
  robot::DriveCommand command(robot::TimeNs now) override { return {now, 0.0, 0.0}; }
  const std::vector<robot::LaserReturn>& returns() const { return returns_; }

 private:
  std::string sensor_;
  std::vector<robot::LaserReturn> returns_;
};

}  // namespace

int calibrate_command(const CalibrateOptions& options) {
  std::optional<ScenarioWorld> loaded = load_scenario_world(options.scenario, options.overrides);
  if (!loaded) return 2;
  const Scenario& scenario = loaded->scenario;
  const std::optional<sim::World>& world = loaded->world;
  const SensorGeometry* chosen = nullptr;
  for (const auto& g : scenario.sensor_geometry)
    if (g.rotating_mount && (!options.sensor || *options.sensor == g.name) && !chosen) chosen = &g;
  if (!chosen) {
    std::fprintf(stderr, "crossbench: %s has no rotating scanner%s to calibrate\n",
                 options.scenario.c_str(),
                 options.sensor ? (" named '" + *options.sensor + "'").c_str() : "");
    return 2;
  }
  const mapping::MountGeometry mount = chosen->mount;

  sim::SimulatorConfig config = scenario.simulation;
  const double duration_s = kSettle_s + options.turns / mount.rev_per_s + 0.05;
  config.mission.time_limit_s = duration_s;
  sim::Simulator simulator(*world, scenario.robot, config);
  StandStill still(chosen->name);
  simulator.run(still);

  mapping::MountCalibration result;
  try {
    result = mapping::calibrate_mount(still.returns(), mount);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "crossbench: %s\n", e.what());
    return 1;
  }
  const auto& c = result.characteristic;
  std::ofstream out(options.out);
  out << "# crossbench calibrate " << options.scenario.string() << ": the mount characteristic of "
      << chosen->name << ", estimated from " << options.turns << " turns of its returns ("
      << still.returns().size() << ") with the rover standing at the start.\n"
      << "# delta(phi) = a1 sin phi + b1 cos phi + a2 sin 2phi + b2 cos 2phi, phi the mount "
         "angle;\n"
      << "# the even harmonics (a2, b2) move both passes of the fan alike and cannot be seen from\n"
      << "# the scans: they are 0. Name this file in the sensor: `calibration: FILE`.\n";
  char line[256];
  std::snprintf(line, sizeof line, "sensor: %s\ncharacteristic_deg: [%.6f, %.6f, %.6f, %.6f]\n",
                chosen->name.c_str(), c[0] * kDeg, c[1] * kDeg, c[2] * kDeg, c[3] * kDeg);
  out << line;
  std::snprintf(line, sizeof line,
                "sigma_deg: [%.6f, %.6f]\nmatches: %zu\nrms_before_mm: %.2f\nrms_after_mm: %.2f\n",
                std::sqrt(result.covariance(0, 0)) * kDeg,
                std::sqrt(result.covariance(1, 1)) * kDeg, result.matches,
                1e3 * result.rms_before_m, 1e3 * result.rms_after_m);
  out << line;
  if (!out) {
    std::fprintf(stderr, "crossbench: cannot write %s\n", options.out.c_str());
    return 2;
  }
  std::printf(
      "%s: a1 %.4f deg, b1 %.4f deg (sigma %.4f, %.4f) from %zu matched returns; "
      "their distance to the other pass %.1f mm before, %.1f mm after\n",
      options.out.c_str(), c[0] * kDeg, c[1] * kDeg, std::sqrt(result.covariance(0, 0)) * kDeg,
      std::sqrt(result.covariance(1, 1)) * kDeg, result.matches, 1e3 * result.rms_before_m,
      1e3 * result.rms_after_m);
  return 0;
}

}  // namespace crossbench::tools
