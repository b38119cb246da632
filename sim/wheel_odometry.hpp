#pragma once
// Dead reckoning as a rover's base controller does it: distance from the wheel joint angles
// (so wheel slip becomes drift), heading from the gyro or from the wheels, and the pitch of
// the IMU (gyro and accelerometer, complementary-filtered) to split each step of travel
// into its horizontal and vertical parts, so that climbing a slope does not overshoot.
#include <Eigen/Geometry>
#include <vector>

#include "robot/messages.hpp"
#include "robot/robot_model.hpp"

namespace crossbench::sim {

struct OdometryConfig {
  double rate_hz = 40.0;
  // Skid-steer wheels slip sideways in every turn, so the wheel-derived yaw is poor; real
  // skid-steer rovers take heading from the gyro. `wheels` uses the effective track below.
  enum class Heading { kGyro, kWheels };
  Heading heading = Heading::kGyro;
  double track_scale = 1.0;               // effective track / geometric track, for kWheels
  double translation_sigma_per_m = 0.02;  // growth of the reported position std-dev
  double yaw_sigma_per_rad = 0.02;        // growth of the reported yaw std-dev per rad turned
  double yaw_sigma_per_s = 5e-5;          // gyro bias residual [rad/s]
  // Pitch filter: the accelerometer's gravity direction corrects the integrated gyro with
  // this time constant, long enough that braking and bumps do not tilt the estimate.
  double tilt_time_constant_s = 1.0;
};

class WheelOdometry {
 public:
  // The odometry frame is the world frame at t = 0: the pose starts at the start pose; its
  // roll and pitch come from the IMU (levelled on the first sample, then gyro and gravity).
  WheelOdometry(const robot::RobotModel& robot, const OdometryConfig& config,
                const Eigen::Vector3d& start_xy_yaw, double start_z);

  // Integrates the gyro's yaw rate since the last call and tracks the pitch and roll.
  void add_imu(const robot::Imu& imu, const Eigen::Matrix3d& R_base_imu);
  // Advances with the wheel joint angles measured at `stamp` and returns the message.
  robot::Odometry update(robot::TimeNs stamp, const std::vector<double>& wheel_angles);

 private:
  const robot::RobotModel& robot_;
  OdometryConfig config_;
  double x_, y_, yaw_, z_;
  std::vector<double> last_angles_;
  robot::TimeNs last_stamp_ = 0;
  robot::TimeNs last_gyro_stamp_ = -1;
  double gyro_yaw_ = 0.0;  // accumulated since the last update
  double pitch_ = 0.0;     // nose up positive [rad]
  double roll_ = 0.0;      // left side up positive [rad]
  bool pitch_known_ = false;
  double forward_speed_ = 0.0;         // from the wheels [m/s]
  double forward_acceleration_ = 0.0;  // [m/s^2]
  double distance_ = 0.0, turned_ = 0.0;
  double track_ = 0.0;
};

}  // namespace crossbench::sim
