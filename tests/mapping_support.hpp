#pragma once
// A scanner on a parked rover: the simulator's laser model over a world, feeding the maps
// through robot messages only, as the closed loop does. The rover stands where it is put, so
// a map's expected content follows from the world's geometry alone.
#include <cmath>
#include <functional>
#include <vector>

#include "mapping/map_builder.hpp"
#include "robot/robot_model.hpp"
#include "sim/laser/embree_scene.hpp"
#include "sim/laser/laser_model.hpp"
#include "sim/world.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {

inline constexpr double kAxleHeight = 0.17;  // the rover's base origin above flat ground

inline Eigen::Isometry3d base_pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

struct ScanRig {
  ScanRig(const sim::WorldConfig& world_config, sim::laser::LaserConfig laser_config)
      : world(sim::World::build(world_config, 1)),
        rover(load_rover()),
        scene(world, rover),
        laser_config(laser_config),
        laser(laser_config, world.materials(), sim::Material{"robot", 0.5, 0.0, 0.5, 1.4}, 7) {}

  mapping::SensorMount mount() const {
    mapping::SensorMount m;
    m.name = laser_config.name;
    m.T_base_sensor =
        rover.T_base_link(laser_config.mount_link).value() * laser_config.T_mount_sensor;
    m.range_sigma_m = laser_config.noise ? laser_config.sigma_near_m : 0.005;
    return m;
  }

  // Scans for `seconds` from `T_world_base` in slices of `slice_s`; the odometry frame is
  // the world frame with no error. Returns the returns of every slice, in order.
  std::vector<robot::LaserScan> scan(const Eigen::Isometry3d& T_world_base, double seconds,
                                     double slice_s = 0.008) {
    scene.update(now, T_world_base, std::vector<double>(rover.wheels.size(), 0.0));
    const Eigen::Isometry3d T_world_sensor = T_world_base *
                                             rover.T_base_link(laser_config.mount_link).value() *
                                             laser_config.T_mount_sensor;
    std::vector<robot::LaserScan> slices;
    const robot::TimeNs end = now + robot::from_seconds(seconds);
    const robot::TimeNs step = robot::from_seconds(slice_s);
    for (; now < end; now += step) {
      robot::LaserScan s;
      s.sensor = s.frame = laser_config.name;
      s.stamp = now;
      s.sequence = sequence++;
      laser.scan(now, now + step, T_world_sensor, T_world_sensor, scene, 1, s.returns);
      slices.push_back(std::move(s));
    }
    return slices;
  }

  robot::Odometry odometry(const Eigen::Isometry3d& T_world_base) const {
    robot::Odometry o;
    o.stamp = now;
    o.T_odom_base = T_world_base;
    return o;
  }

  // Parks the rover at `T_world_base` and feeds `seconds` of scans to the maps.
  void feed(mapping::MapBuilder& maps, const Eigen::Isometry3d& T_world_base, double seconds) {
    maps.on_odometry(odometry(T_world_base));
    for (const auto& slice : scan(T_world_base, seconds)) maps.on_laser_scan(slice);
    maps.on_odometry(odometry(T_world_base));
    maps.update_composites();
  }

  // Turns the rover on the spot at (x, y, z) through `turns` full turns in `seconds`, scanning
  // all the while, with per-slice poses and odometry as a turning robot would give them.
  // `observe` sees each slice with the base poses at its start and end. Returns the sensor
  // positions of every slice.
  std::vector<Eigen::Vector3d> feed_turning(
      mapping::MapBuilder& maps, double x, double y, double z, double seconds, double turns,
      const std::function<void(const robot::LaserScan&, const Eigen::Isometry3d&,
                               const Eigen::Isometry3d&)>& observe = {},
      double slice_s = 0.008) {
    const double rate = turns * 2 * M_PI / seconds;
    const robot::TimeNs start = now, step = robot::from_seconds(slice_s);
    const auto pose_at = [&](robot::TimeNs t) {
      return base_pose(x, y, z, rate * robot::to_seconds(t - start));
    };
    const Eigen::Isometry3d T_base_sensor =
        rover.T_base_link(laser_config.mount_link).value() * laser_config.T_mount_sensor;
    std::vector<Eigen::Vector3d> sensors;
    maps.on_odometry(odometry_at(now, pose_at(now)));
    for (; now < start + robot::from_seconds(seconds); now += step) {
      const Eigen::Isometry3d T0 = pose_at(now), T1 = pose_at(now + step);
      scene.update(now, T0, std::vector<double>(rover.wheels.size(), 0.0));
      robot::LaserScan s;
      s.sensor = s.frame = laser_config.name;
      s.stamp = now;
      s.sequence = sequence++;
      laser.scan(now, now + step, T0 * T_base_sensor, T1 * T_base_sensor, scene, 1, s.returns);
      maps.on_odometry(odometry_at(now + step, T1));
      maps.on_laser_scan(s);
      if (observe) observe(s, T0, T1);
      sensors.push_back((T0 * T_base_sensor).translation());
    }
    maps.update_composites();
    return sensors;
  }

  static robot::Odometry odometry_at(robot::TimeNs t, const Eigen::Isometry3d& T_world_base) {
    robot::Odometry o;
    o.stamp = t;
    o.T_odom_base = T_world_base;
    return o;
  }

  sim::World world;
  robot::RobotModel rover;
  sim::laser::EmbreeScene scene;
  sim::laser::LaserConfig laser_config;
  sim::laser::LaserModel laser;
  robot::TimeNs now = 0;
  std::uint64_t sequence = 0;
};

}  // namespace crossbench::test
