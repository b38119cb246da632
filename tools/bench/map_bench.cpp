// Map benchmark: one revolution of the spiral scanner (about 2000 returns) and one 3D scan
// of the rotating UTM-30 (about 43,000) inserted into all the maps of Mapping I (local 2D
// occupancy, local elevation with occlusion fill; projection into the composite ones; the
// crossability maps are evaluated when read, so a second variant reads both every unit),
// against OctoMap inserting the same returns, slice by slice from each slice's sensor
// origin, in the same run. Maps at 5 cm; local 24 m, composite 100 m square.
// The rover drives at 0.5 m/s over rough terrain with rocks and boxes; returns were
// recorded beforehand, so only the maps are timed.
#include <benchmark/benchmark.h>

#include <octomap/OcTree.h>
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "mapping/map_builder.hpp"
#include "robot/robot_model.hpp"
#include "sim/laser/embree_scene.hpp"
#include "sim/laser/laser_model.hpp"
#include "sim/random_stream.hpp"
#include "sim/world.hpp"
#include "tools/bench/bench_main.hpp"

namespace {

using namespace crossbench;

struct Slice {
  robot::LaserScan scan;
  robot::Odometry odometry_start, odometry_end;
  Eigen::Vector3d sensor_origin;
};

// A unit is what the issue times: a revolution of the spiral, a 3D scan of the UTM.
struct Recording {
  std::string sensor;
  mapping::SensorMount mount;
  std::vector<std::vector<Slice>> units;
  std::size_t returns = 0;
};

sim::World make_world() {
  sim::WorldConfig config;
  config.terrain.size_x_m = 60.0;
  config.terrain.size_y_m = 60.0;
  config.terrain.resolution_m = 0.1;
  config.terrain.generators.push_back(sim::FractalTerrain{0.1, 0.8, 0.4, 16.0});
  config.terrain.generators.push_back(sim::RockTerrain{600, 0.08, 0.3, 0.6});
  const sim::RandomStream random(1, "bench.boxes");
  for (int i = 0; i < 60; ++i) {
    sim::ObjectConfig o;
    o.box_size = Eigen::Vector3d(0.4 + random.uniform(3 * i), 0.4 + random.uniform(3 * i + 1),
                                 0.3 + random.uniform(3 * i + 2));
    o.position = Eigen::Vector3d(random.uniform(2 * i + 100, -28.0, 28.0),
                                 random.uniform(2 * i + 101, 3.0, 28.0) * (i % 2 ? 1 : -1), 0.0);
    config.objects.push_back(o);
  }
  return sim::World::build(config, 1);
}

struct Fixture {
  Fixture()
      : world(make_world()),
        rover(robot::load_robot_model(std::string(CROSSBENCH_SOURCE_DIR) +
                                      "/robot/models/field_rover.urdf")),
        scene(world, rover) {
    record(sim::laser::helpmate_spiral(), 0.08, 60, spiral);
    record(sim::laser::rotating_utm30(), 1.0, 6, utm);
  }

  Eigen::Isometry3d pose_at(double t) const {
    const double x = -15.0 + 0.5 * t;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(x, 0.0, world.terrain().height(x, 0.0) + 0.17);
    return T;
  }

  void record(sim::laser::LaserConfig config, double unit_s, int units, Recording& out) {
    sim::laser::LaserModel laser(config, world.materials(),
                                 sim::Material{"robot", 0.5, 0, 0.5, 1.4}, 1);
    out.sensor = config.name;
    out.mount.name = config.name;
    out.mount.T_base_sensor = rover.T_base_link(config.mount_link).value() * config.T_mount_sensor;
    out.mount.range_sigma_m = config.sigma_near_m;
    const robot::TimeNs slice = config.pattern->slice_period();
    const robot::TimeNs unit = robot::from_seconds(unit_s);
    robot::TimeNs t = 0;
    for (int u = 0; u < units; ++u) {
      out.units.emplace_back();
      for (; t < (u + 1) * unit; t += slice) {
        const Eigen::Isometry3d T0 = pose_at(robot::to_seconds(t)),
                                T1 = pose_at(robot::to_seconds(t + slice));
        scene.update(t, T0, std::vector<double>(rover.wheels.size(), 0.0));
        Slice s;
        s.scan.sensor = s.scan.frame = config.name;
        s.scan.stamp = t;
        laser.scan(t, t + slice, T0 * out.mount.T_base_sensor, T1 * out.mount.T_base_sensor, scene,
                   1, s.scan.returns);
        s.odometry_start.stamp = t;
        s.odometry_start.T_odom_base = T0;
        s.odometry_end.stamp = t + slice;
        s.odometry_end.T_odom_base = T1;
        s.sensor_origin = (T0 * out.mount.T_base_sensor).translation();
        for (const auto& r : s.scan.returns) out.returns += r.range > 0.f;
        out.units.back().push_back(std::move(s));
      }
    }
  }

  sim::World world;
  robot::RobotModel rover;
  sim::laser::EmbreeScene scene;
  Recording spiral, utm;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

const Recording& recording(const benchmark::State& state) {
  return state.range(0) == 0 ? fixture().spiral : fixture().utm;
}

void BM_Maps(benchmark::State& state) {
  const Recording& rec = recording(state);
  mapping::MappingConfig config;
  config.projection_period_s = 1e9;  // projected once per unit, below
  std::unique_ptr<mapping::MapBuilder> maps;
  std::size_t next = rec.units.size();
  for (auto _ : state) {
    if (next == rec.units.size()) {  // the drive is over: start again with empty maps
      state.PauseTiming();
      maps = std::make_unique<mapping::MapBuilder>(config, fixture().rover, std::vector{rec.mount},
                                                   fixture().pose_at(0).translation().head<2>());
      next = 0;
      state.ResumeTiming();
    }
    for (const Slice& s : rec.units[next]) {
      maps->on_odometry(s.odometry_start);
      maps->on_odometry(s.odometry_end);
      maps->on_laser_scan(s.scan);
    }
    maps->update_composites();
    if (state.range(1)) {  // read every unit: evaluated now
      maps->local_crossability();
      maps->composite_crossability();
    }
    ++next;
  }
  state.counters["returns_per_unit"] = static_cast<double>(rec.returns) / rec.units.size();
  state.SetLabel(std::string(rec.sensor == "spiral" ? "spiral revolution" : "utm30 3D scan") +
                 (state.range(1) ? ", crossability read" : ""));
}

void BM_OctoMap(benchmark::State& state) {
  const Recording& rec = recording(state);
  std::unique_ptr<octomap::OcTree> tree;
  std::size_t next = rec.units.size();
  for (auto _ : state) {
    if (next == rec.units.size()) {
      state.PauseTiming();
      tree = std::make_unique<octomap::OcTree>(0.05);
      next = 0;
      state.ResumeTiming();
    }
    for (const Slice& s : rec.units[next]) {
      const Eigen::Isometry3d T = s.odometry_start.T_odom_base * rec.mount.T_base_sensor;
      octomap::Pointcloud cloud;
      for (const auto& r : s.scan.returns) {
        if (!(r.range > 0.f)) continue;
        const double ce = std::cos(r.elevation);
        const Eigen::Vector3d p =
            T * (Eigen::Vector3d(ce * std::cos(r.azimuth), ce * std::sin(r.azimuth),
                                 std::sin(r.elevation)) *
                 double(r.range));
        cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                        static_cast<float>(p.z()));
      }
      const octomap::point3d origin(static_cast<float>(s.sensor_origin.x()),
                                    static_cast<float>(s.sensor_origin.y()),
                                    static_cast<float>(s.sensor_origin.z()));
      tree->insertPointCloud(cloud, origin, 30.0);
    }
    ++next;
  }
  state.SetLabel(rec.sensor == "spiral" ? "spiral revolution" : "utm30 3D scan");
}

BENCHMARK(BM_Maps)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK(BM_OctoMap)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      time_[r.benchmark_name()] = r.GetAdjustedRealTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const Fixture& f = fixture();
    std::printf("\nrough terrain 60 x 60 m, 600 rocks, 60 boxes; rover at 0.5 m/s; maps at 5 cm\n");
    for (const char* arg : {"0", "1"}) {
      const Recording& rec = std::string(arg) == "0" ? f.spiral : f.utm;
      const double maps = time_[std::string("BM_Maps/") + arg + "/0/min_time:2.000"];
      const double read = time_[std::string("BM_Maps/") + arg + "/1/min_time:2.000"];
      const double octo = time_[std::string("BM_OctoMap/") + arg + "/min_time:2.000"];
      std::printf(
          "%s: %.0f returns per unit; all maps %.2f ms (%.2f ms reading both crossability "
          "maps every unit), OctoMap %.2f ms: %.1fx\n",
          rec.sensor.c_str(), double(rec.returns) / rec.units.size(), maps, read, octo,
          maps > 0 ? octo / maps : 0.0);
    }
  }

 private:
  std::map<std::string, double> time_;
};

}  // namespace

int main(int argc, char** argv) {
  RatioReporter reporter;
  return crossbench::bench::run_benchmarks(argc, argv, reporter);
}
