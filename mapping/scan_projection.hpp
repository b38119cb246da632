#pragma once
// Turns laser slices into beams in the map frame: each return is placed with the base pose
// of its own time (from the pose buffer), the robot's own body and mixed pixels are filtered
// out, and no-returns are dropped (a range of 0 says nothing about where the beam went).
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "mapping/mixed_pixel_filter.hpp"
#include "mapping/mount_calibration.hpp"
#include "mapping/pose_buffer.hpp"
#include "mapping/self_filter.hpp"
#include "robot/messages.hpp"

namespace crossbench::mapping {

// What the autonomy knows about one of its scanners.
struct SensorMount {
  std::string name;  // LaserScan::frame
  Eigen::Isometry3d T_base_sensor = Eigen::Isometry3d::Identity();
  double range_sigma_m = 0.025;    // one standard deviation of a range
  double angle_sigma_rad = 0.001;  // beam direction uncertainty (divergence, encoder)
  int neighbour_stride = 1;  // pulses back to a pulse's spatial neighbour (channels for multi-beam)
  // A rotating mount's encoder characteristic, taken out of every return's angles.
  struct Correction {
    MountGeometry mount;
    MountCharacteristic characteristic;
  };
  std::optional<Correction> correction;
};

struct Beam {
  Eigen::Vector3f origin;  // sensor position at the return's time, map frame
  Eigen::Vector3f end;     // the return, map frame
  // Heights above the robot's ground plane (the plane of its wheel contacts, tilted with the
  // robot) of origin and end; the 2D occupancy map classifies returns by these.
  float origin_height = 0.f;
  float end_height = 0.f;
  float height_sigma = 0.f;  // standard deviation of end.z against the surface hit
};

struct ProjectionStats {
  std::uint64_t returns = 0;     // beams produced
  std::uint64_t no_returns = 0;  // range 0
  std::uint64_t self_hits = 0;   // on the robot's own body
  std::uint64_t mixed_pixels = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t unknown_sensor = 0;  // slices of a sensor without a mount
  std::uint64_t no_pose = 0;         // slices before the first pose
};

class ScanProjection {
 public:
  // `ground_z_base`: height of the wheel contact plane in the base frame; `surface_slope`:
  // the terrain slope (tan) assumed when turning a return's errors into a height spread.
  ScanProjection(std::vector<SensorMount> mounts, SelfFilter self_filter, double ground_z_base,
                 double max_range_m, double surface_slope = 0.0,
                 const MixedPixelFilterConfig& mixed_pixels = {});
  // Appends the beams of one slice.
  void project(const robot::LaserScan& scan, const PoseBuffer& poses, std::vector<Beam>& out);
  const ProjectionStats& stats() const { return stats_; }
  const std::vector<SensorMount>& mounts() const { return mounts_; }

 private:
  std::vector<SensorMount> mounts_;
  std::vector<MixedPixelFilter> mixed_pixel_filters_;  // one a mount
  std::vector<std::uint8_t> keep_;
  SelfFilter self_filter_;
  double ground_z_base_;
  double max_range_m_;
  double slope2_;
  ProjectionStats stats_;
};

}  // namespace crossbench::mapping
