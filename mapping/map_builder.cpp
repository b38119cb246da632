#include "mapping/map_builder.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::mapping {

double ground_height_in_base(const robot::RobotModel& robot) {
  double z = 0.0;
  bool first = true;
  for (const auto& w : robot.wheels) {
    const double bottom = w.position_base.z() - w.radius;
    z = first ? bottom : std::min(z, bottom);
    first = false;
  }
  return z;
}

MapBuilder::MapBuilder(const MappingConfig& config, const robot::RobotModel& robot,
                       std::vector<SensorMount> mounts, const Eigen::Vector2d& start_xy)
    : config_(config),
      projection_(std::move(mounts), SelfFilter(robot, config.self_filter_margin_m),
                  ground_height_in_base(robot), config.max_range_m, config.noise_surface_slope,
                  config.mixed_pixels),
      local_occupancy_(config.occupancy, start_xy),
      composite_occupancy_(config.occupancy, start_xy),
      local_elevation_(config.elevation, start_xy),
      composite_elevation_(config.elevation, start_xy),
      local_crossability_(local_elevation_.grid().window, config.limits),
      composite_crossability_(composite_elevation_.grid().window, config.limits) {
  if (config.point_map_voxel_m > 0.0) point_map_.emplace(config.point_map_voxel_m);
}

void MapBuilder::on_odometry(const robot::Odometry& odometry) {
  StampedPose pose;
  pose.stamp = odometry.stamp;
  pose.T_map_base = odometry.T_odom_base;
  const auto& c = odometry.pose_covariance;  // x y z roll pitch yaw
  pose.covariance_xy_yaw << c(0, 0), c(0, 1), c(0, 5), c(1, 0), c(1, 1), c(1, 5), c(5, 0), c(5, 1),
      c(5, 5);
  poses_.add(pose);
}

void MapBuilder::on_laser_scan(const robot::LaserScan& scan) {
  beams_.clear();
  projection_.project(scan, poses_, beams_);
  local_occupancy_.insert(beams_);
  local_elevation_.insert(beams_);
  if (point_map_) point_map_->insert(beams_);
  const robot::TimeNs period = static_cast<robot::TimeNs>(config_.projection_period_s * 1e9);
  if (!projected_once_) {
    last_projection_ = scan.stamp;
    projected_once_ = true;
  }
  if (scan.stamp - last_projection_ >= period) {
    update_composites();
    last_projection_ = scan.stamp;
  }
}

void MapBuilder::update_composites() {
  if (poses_.empty()) return;
  const StampedPose& pose = poses_.latest();
  const Eigen::Vector2d robot_xy = pose.T_map_base.translation().head<2>();
  local_elevation_.fill_occluded(robot_xy);
  local_crossability_.mark(local_elevation_.grid(), local_elevation_.take_changes());
  composite_occupancy_.project(local_occupancy_, robot_xy, pose.covariance_xy_yaw);
  composite_elevation_.project(local_elevation_);
  composite_crossability_.mark(composite_elevation_.grid(), composite_elevation_.take_changes());
  local_occupancy_.move_to(robot_xy);
  local_elevation_.move_to(robot_xy);
}

void MapBuilder::restart_local_maps(const Eigen::Isometry3d& T_corrected_map) {
  if (poses_.empty()) return;  // nothing mapped yet
  update_composites();
  poses_.correct(T_corrected_map);
  const Eigen::Vector2d robot_xy = poses_.latest().T_map_base.translation().head<2>();
  local_occupancy_ = LocalOccupancyMap(config_.occupancy, robot_xy);
  local_elevation_ = LocalElevationMap(config_.elevation, robot_xy);
  local_crossability_ = CrossabilityMap(local_elevation_.grid().window, config_.limits);
}

const CrossabilityMap& MapBuilder::local_crossability() {
  local_crossability_.refresh(local_elevation_.grid());
  return local_crossability_;
}

const CrossabilityMap& MapBuilder::composite_crossability() {
  composite_crossability_.refresh(composite_elevation_.grid());
  return composite_crossability_;
}

}  // namespace crossbench::mapping
