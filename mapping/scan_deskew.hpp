#pragma once
// Deskewing a 3D scan for the surfel maps: a rotating or spiral scanner takes a second or so
// to close a 3D scan, and the robot moves meanwhile. Each return is placed with the pose of
// its own time (from the odometry and IMU poses in the buffer) and expressed in the sensor
// frame at one reference time, so that the scan reads as if taken from a single pose.
#include <Eigen/Geometry>
#include <vector>

#include "mapping/pose_buffer.hpp"
#include "mapping/surfel_map.hpp"
#include "robot/messages.hpp"

namespace crossbench::mapping {

struct DeskewedScan {
  robot::TimeNs reference = 0;
  Eigen::Isometry3d T_map_sensor;  // the sensor at the reference time
  // Each return with an echo: the sensor's position at its time and the return, both in the
  // reference sensor frame, and its range noise.
  std::vector<ScanBeam> beams;
};

// `range_sigma_m` is the scanner's range noise (one sigma), carried into the beams for the
// surfel map's noise model. Returns nullopt when the buffer holds no pose.
std::optional<DeskewedScan> deskew_scan(const std::vector<robot::LaserReturn>& returns,
                                        const PoseBuffer& poses,
                                        const Eigen::Isometry3d& T_base_sensor,
                                        robot::TimeNs reference, double range_sigma_m);

}  // namespace crossbench::mapping
