// Physics benchmark: the real-time factor of a 60 s drive on rough terrain, without the
// laser, for the bench's rigid-body rover (chassis + four hinge-motor wheels), side by side
// with Bullet's own btRaycastVehicle on the same heightfield as the baseline: the cheapest
// vehicle model Bullet offers, with no tyre contacts at all.
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/Vehicle/btRaycastVehicle.h>
#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "robot/autonomy.hpp"
#include "robot/robot_model.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"
#include "tools/bench/bench_main.hpp"

namespace {

using namespace crossbench;

constexpr double kDriveSeconds = 60.0;
constexpr double kSpeed = 0.8;     // [m/s]
constexpr double kYawRate = 0.25;  // [rad/s]: a 3.2 m circle that stays on the terrain

const sim::World& rough_world() {
  static const sim::World world = [] {
    sim::WorldConfig config;
    config.terrain.size_x_m = 40.0;
    config.terrain.size_y_m = 40.0;
    config.terrain.resolution_m = 0.1;
    config.terrain.generators.push_back(sim::FractalTerrain{0.06, 0.8, 0.4, 16.0});
    config.terrain.generators.push_back(sim::RockTerrain{200, 0.08, 0.2, 0.5});
    return sim::World::build(config, 1);
  }();
  return world;
}

class ConstantDrive : public robot::Autonomy {
 public:
  std::string name() const override { return "constant"; }
  void start(const robot::MissionGoal&) override {}
  robot::DriveCommand command(robot::TimeNs now) override { return {now, kSpeed, kYawRate}; }
};

void BM_RigidBodyRover(benchmark::State& state) {
  const robot::RobotModel rover = robot::load_robot_model(std::string(CROSSBENCH_SOURCE_DIR) +
                                                          "/robot/models/field_rover.urdf");
  sim::SimulatorConfig config;
  config.mission.time_limit_s = kDriveSeconds;
  config.verdicts.stuck_time_s = 1e9;
  config.verdicts.tip_over_limit = 3.0;
  double distance = 0.0;
  for (auto _ : state) {
    state.PauseTiming();  // building the Bullet world is not part of driving
    sim::Simulator simulator(rough_world(), rover, config);
    ConstantDrive drive;
    state.ResumeTiming();
    distance = simulator.run(drive).metrics.distance_m;
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(kDriveSeconds * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] = benchmark::Counter(
      kDriveSeconds * config.physics.rate_hz * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["distance_m"] = distance;
}

// Bullet's raycast vehicle with the rover's mass and wheel layout, on the same heights.
void BM_RaycastVehicleBaseline(benchmark::State& state) {
  const sim::Heightfield& hf = rough_world().terrain();
  const double rate = sim::PhysicsConfig{}.rate_hz, dt = 1.0 / rate;
  const int steps = static_cast<int>(kDriveSeconds * rate);
  double distance = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    btDefaultCollisionConfiguration collision;
    btCollisionDispatcher dispatcher(&collision);
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &collision);
    world.setGravity(btVector3(0, 0, -9.81));
    const auto [lo, hi] = std::minmax_element(hf.data().begin(), hf.data().end());
    btHeightfieldTerrainShape terrain(hf.nx(), hf.ny(), hf.data().data(), *lo, *hi, 2, true);
    terrain.setLocalScaling(btVector3(hf.resolution(), hf.resolution(), 1));
    btRigidBody ground(0, nullptr, &terrain);
    ground.setWorldTransform(
        btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.5 * (*lo + *hi))));
    world.addRigidBody(&ground);
    btBoxShape box(btVector3(0.4, 0.3, 0.1));
    btCompoundShape chassis_shape;
    chassis_shape.addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, 0.13)),
                                &box);
    btVector3 inertia;
    box.calculateLocalInertia(48, inertia);
    // Suspension of 0.15 m that sags 4 cm under the rover's weight (Bullet scales the
    // stiffness by the chassis mass: g / (4 k) = 0.04 m), so the chassis rides clear.
    constexpr double kRest = 0.15;
    const double z0 = hf.height(0, 0) + 0.17 + kRest;
    btDefaultMotionState motion(btTransform(btQuaternion::getIdentity(), btVector3(0, 0, z0)));
    btRigidBody chassis(
        btRigidBody::btRigidBodyConstructionInfo(48, &motion, &chassis_shape, inertia));
    chassis.setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(&chassis);
    btRaycastVehicle::btVehicleTuning tuning;
    tuning.m_suspensionStiffness = 60.0;
    tuning.m_suspensionDamping = 2.0 * 0.3 * std::sqrt(60.0);
    tuning.m_suspensionCompression = tuning.m_suspensionDamping;
    btDefaultVehicleRaycaster raycaster(&world);
    btRaycastVehicle vehicle(tuning, &chassis, &raycaster);
    vehicle.setCoordinateSystem(1, 2, 0);  // right = y, up = z, forward = x
    world.addVehicle(&vehicle);
    for (double x : {0.28, -0.28}) {
      for (double y : {0.37, -0.37}) {
        vehicle.addWheel(btVector3(x, y, 0.0), btVector3(0, 0, -1), btVector3(0, -1, 0), kRest,
                         0.17, tuning, x > 0);
      }
    }
    state.ResumeTiming();
    const btVector3 start = chassis.getWorldTransform().getOrigin();
    for (int i = 0; i < steps; ++i) {
      // Same circle as the rover: steer the front wheels for the curvature, a speed loop
      // on the engine force.
      const double v = vehicle.getCurrentSpeedKmHour() / 3.6;
      const double force = std::clamp(400.0 * (kSpeed - v), -400.0, 400.0);
      for (int w = 0; w < 4; ++w) vehicle.applyEngineForce(force, w);
      vehicle.setSteeringValue(std::atan(0.56 * kYawRate / kSpeed), 0);
      vehicle.setSteeringValue(std::atan(0.56 * kYawRate / kSpeed), 1);
      world.stepSimulation(dt, 0, dt);
    }
    distance = (chassis.getWorldTransform().getOrigin() - start).length();
    world.removeVehicle(&vehicle);
    world.removeRigidBody(&chassis);
    world.removeRigidBody(&ground);
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(kDriveSeconds * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["end_offset_m"] = distance;
}

BENCHMARK(BM_RaycastVehicleBaseline)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_RigidBodyRover)->Unit(benchmark::kMillisecond)->Iterations(3);

// Prints the cost ratio of the rover against the baseline measured in this same run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) seconds_[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    double rover = 0, baseline = 0;
    for (const auto& [name, t] : seconds_) {
      if (name.find("RigidBodyRover") != std::string::npos) rover = t;
      if (name.find("RaycastVehicleBaseline") != std::string::npos) baseline = t;
    }
    if (rover > 0 && baseline > 0) {
      std::printf(
          "\nrigid-body rover costs %.2fx Bullet's raycast vehicle on the same terrain (same "
          "run)\n",
          rover / baseline);
    }
  }

 private:
  std::map<std::string, double> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  RatioReporter reporter;
  return crossbench::bench::run_benchmarks(argc, argv, reporter);
}
