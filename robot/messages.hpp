#pragma once
// What the robot says and hears: the only data the autonomy stack sees (DESIGN.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "robot/time.hpp"

namespace crossbench::robot {

// One return of a laser pulse, as the scanner reports it.
struct LaserReturn {
  TimeNs stamp = 0;        // emission time of this pulse
  float azimuth = 0.f;     // encoder azimuth in the sensor frame [rad]
  float elevation = 0.f;   // encoder elevation in the sensor frame [rad]
  float range = 0.f;       // [m]; 0 means no return
  float intensity = 0.f;   // 0..1, relative echo strength
  std::uint32_t beam = 0;  // beam index within the scan pattern
};

// A slice of returns: what the device sends as one packet.
struct LaserScan {
  std::string sensor;  // sensor name from the scenario
  std::string frame;   // link the returns are expressed in
  TimeNs stamp = 0;    // time of the first pulse in the slice
  std::uint64_t sequence = 0;
  std::vector<LaserReturn> returns;
};

// Pose and twist of the base in the odometry frame; covariances over (x y z roll pitch yaw)
// and (vx vy vz wx wy wz) in that order, as ROS's nav_msgs/Odometry.
struct Odometry {
  TimeNs stamp = 0;
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d linear_velocity_base = Eigen::Vector3d::Zero();   // in the base frame
  Eigen::Vector3d angular_velocity_base = Eigen::Vector3d::Zero();  // in the base frame
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

// Strapdown IMU sample in the IMU frame.
struct Imu {
  TimeNs stamp = 0;
  std::string frame;
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // [rad/s]
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();    // [m/s^2], +g up when at rest
};

// Body-frame velocity command for the base.
struct DriveCommand {
  TimeNs stamp = 0;
  double linear = 0.0;   // forward speed [m/s]
  double angular = 0.0;  // yaw rate [rad/s], counter-clockwise positive
};

// Health of one sensor, as a driver would report it.
struct SensorStatus {
  enum class State { kOk, kDegraded, kFailed };
  TimeNs stamp = 0;
  std::string sensor;
  State state = State::kOk;
  std::string detail;  // human-readable reason when not ok
};

}  // namespace crossbench::robot
