#pragma once
// The report's map-making pipeline on robot messages alone: odometry poses go into a pose
// buffer; each laser slice is deskewed into beams and inserted into the local occupancy and
// elevation maps; every `projection_period_s` of scan time the occluded heights are filled,
// the local crossability is updated, the local maps are projected into the composite ones
// (with the pose's uncertainty) and the local maps scroll to the robot. The composite
// crossability is evaluated when it is read.
#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "mapping/crossability.hpp"
#include "mapping/elevation_map.hpp"
#include "mapping/occupancy_map.hpp"
#include "mapping/point_map.hpp"
#include "mapping/pose_buffer.hpp"
#include "mapping/scan_projection.hpp"
#include "robot/messages.hpp"
#include "robot/robot_model.hpp"

namespace crossbench::mapping {

struct MappingConfig {
  OccupancyConfig occupancy;
  ElevationConfig elevation;
  CrossabilityLimits limits;
  double self_filter_margin_m = 0.05;
  MixedPixelFilterConfig mixed_pixels;  // max_angle_rad 0: none dropped
  double max_range_m = 60.0;            // returns beyond are dropped
  // Terrain slope (tan) assumed in a return's height spread: sideways errors on a slope are
  // height errors. 0.58 is 30 deg, about the steepest ground worth mapping finely.
  double noise_surface_slope = 0.58;
  double projection_period_s = 0.1;
  double point_map_voxel_m = 0.1;  // 0: no point-cloud map
};

// Wheel-contact plane height in the base frame: the lowest wheel bottom.
double ground_height_in_base(const robot::RobotModel& robot);

class MapBuilder {
 public:
  // The map frame is the odometry frame; `start_xy` centres the composite maps.
  MapBuilder(const MappingConfig& config, const robot::RobotModel& robot,
             std::vector<SensorMount> mounts, const Eigen::Vector2d& start_xy);

  void on_odometry(const robot::Odometry& odometry);
  void on_laser_scan(const robot::LaserScan& scan);
  // Projects whatever the local maps hold now (also called every projection period).
  void update_composites();
  // The poses jumped into a corrected map frame (a localization's loop closure): the local
  // maps, built on the poses before, would hold every surface twice, the correction apart
  // (on slam_loop seed 5 a 0.68 m, 0.21 m high jump walled the goal in). They start again
  // empty about the robot, after a last projection into the composites (which keep what
  // was made); the poses buffered for deskewing move with the correction.
  void restart_local_maps(const Eigen::Isometry3d& T_corrected_map);

  const LocalOccupancyMap& local_occupancy() const { return local_occupancy_; }
  const CompositeOccupancyMap& composite_occupancy() const { return composite_occupancy_; }
  const LocalElevationMap& local_elevation() const { return local_elevation_; }
  const CompositeElevationMap& composite_elevation() const { return composite_elevation_; }
  // Both crossability maps are evaluated when read: the closed loop plans on its own coarser
  // grid, so only pictures, reports and tests read them, and rarely.
  const CrossabilityMap& local_crossability();
  const CrossabilityMap& composite_crossability();
  // Every return so far, merged per voxel; nullptr when the config keeps none.
  const PointMap* point_map() const { return point_map_ ? &*point_map_ : nullptr; }
  const ProjectionStats& projection_stats() const { return projection_.stats(); }
  const MappingConfig& config() const { return config_; }

 private:
  MappingConfig config_;
  PoseBuffer poses_;
  ScanProjection projection_;
  LocalOccupancyMap local_occupancy_;
  CompositeOccupancyMap composite_occupancy_;
  LocalElevationMap local_elevation_;
  CompositeElevationMap composite_elevation_;
  CrossabilityMap local_crossability_;
  CrossabilityMap composite_crossability_;
  std::optional<PointMap> point_map_;
  std::vector<Beam> beams_;
  robot::TimeNs last_projection_ = 0;
  bool projected_once_ = false;
};

}  // namespace crossbench::mapping
