#include "sim/wheel_odometry.hpp"

#include <cmath>
#include <utility>

namespace crossbench::sim {

WheelOdometry::WheelOdometry(const robot::RobotModel& robot, const OdometryConfig& config,
                             const Eigen::Vector3d& start_xy_yaw, double start_z)
    : robot_(robot),
      config_(config),
      x_(start_xy_yaw.x()),
      y_(start_xy_yaw.y()),
      yaw_(start_xy_yaw.z()),
      z_(start_z),
      track_(robot.track_width() * config.track_scale) {}

void WheelOdometry::add_imu(const robot::Imu& imu, const Eigen::Matrix3d& R_base_imu) {
  const Eigen::Vector3d rate = R_base_imu * imu.angular_velocity;
  const Eigen::Vector3d force = R_base_imu * imu.specific_force;
  // At rest the specific force is gravity's reaction, its x part g sin(nose-up pitch);
  // driving adds the forward acceleration, which the wheels tell. Samples whose magnitude
  // is far from g (bumps, impacts) say little about the tilt and are not used.
  // Turning adds the centripetal v w to the left; the wheels and the gyro tell that too.
  const Eigen::Vector3d reaction(force.x() - forward_acceleration_,
                                 force.y() - forward_speed_ * rate.z(), force.z());
  constexpr double kGravity = 9.81, kGate = 1.0;  // [m/s^2]
  // Wheel-derived acceleration is a second difference of joint angles: when it is large (a
  // wheel spinning up, slipping) it cannot be trusted to take the drive out of the force.
  const bool usable =
      std::abs(reaction.norm() - kGravity) < kGate && std::abs(forward_acceleration_) < kGate;
  if (last_gyro_stamp_ >= 0) {
    // Holds each rate until the next sample (what a driver loop integrating callbacks does).
    const double dt = robot::to_seconds(imu.stamp - last_gyro_stamp_);
    // Gravity's reaction in the base frame turns against the body's rotation. Tracking the
    // vector rather than Euler angles keeps a rover turning while rolled from tilting its pitch.
    up_ -= rate.cross(up_) * dt;
    // The yaw rate from the body rates (ZYX Euler kinematics, theta the nose-down pitch).
    const double sp = std::sin(roll_), cp = std::cos(roll_);
    gyro_yaw_ += (rate.y() * sp + rate.z() * cp) / std::cos(pitch_) * dt;
    // The accelerometer corrects the vector, not the angles: the mean of a vibrating
    // accelerometer's per-sample angles is biased (a noisy y widens hypot(y, z)), which read
    // the ramp's 15 deg as 14.5; the mean of the vectors is not.
    if (robot::to_seconds(imu.stamp) < config_.levelling_s) {
      // Levelling, the wheels held: gravity is the plain mean of every sample so far, the
      // gate's rejects included. The chassis starts and ends it at rest, so its accelerations
      // (the drop onto its wheels, the impact, 30 ms of ringing, the jitter on rough ground)
      // sum to nothing, while a gate would keep the ringing and drop the impact.
      tilt_memory_s_ += dt;
      up_ += (dt / tilt_memory_s_) * (force - up_);
      levelled_s_ = std::min(config_.rest_weight * tilt_memory_s_, config_.tilt_time_constant_s);
    } else if (usable) {
      // Until the filter has seen a time constant of samples, each usable sample weighs as
      // much as those before it together (a plain mean): with levelling_s = 0, the rover
      // levels itself from its first samples instead of decaying from level over tens of s.
      if (levelled_s_ > 0.0) tilt_memory_s_ = std::exchange(levelled_s_, 0.0);
      tilt_memory_s_ = std::min(tilt_memory_s_ + dt, config_.tilt_time_constant_s);
      const double gain = std::min(1.0, dt / tilt_memory_s_);
      up_ += gain * (reaction - up_);
    }
    // A mean that has so far seen the drop onto the wheels only (free fall, no force) has no
    // direction yet: the tilt stays as it was.
    if (up_.norm() > 0.5 * kGravity) {
      pitch_ = std::atan2(up_.x(), std::hypot(up_.y(), up_.z()));
      roll_ = std::atan2(up_.y(), up_.z());
    }
  }
  last_gyro_stamp_ = imu.stamp;
}

robot::Odometry WheelOdometry::update(robot::TimeNs stamp,
                                      const std::vector<double>& wheel_angles) {
  if (last_angles_.empty()) last_angles_ = wheel_angles;
  double left = 0.0, right = 0.0;
  int n_left = 0, n_right = 0;
  for (std::size_t i = 0; i < robot_.wheels.size(); ++i) {
    const robot::Wheel& w = robot_.wheels[i];
    const double travel = (wheel_angles[i] - last_angles_[i]) * w.forward_sign * w.radius;
    if (w.left) {
      left += travel;
      ++n_left;
    } else {
      right += travel;
      ++n_right;
    }
  }
  left /= std::max(n_left, 1);
  right /= std::max(n_right, 1);
  const double ds = 0.5 * (left + right);
  const double dyaw =
      config_.heading == OdometryConfig::Heading::kGyro ? gyro_yaw_ : (right - left) / track_;
  gyro_yaw_ = 0.0;
  // Midpoint heading: exact for arcs of constant curvature.
  const double mid = yaw_ + 0.5 * dyaw;
  const double horizontal = ds * std::cos(pitch_);
  x_ += horizontal * std::cos(mid);
  y_ += horizontal * std::sin(mid);
  z_ += ds * std::sin(pitch_);
  yaw_ += dyaw;
  distance_ += std::abs(ds);
  turned_ += std::abs(dyaw);
  const double dt = robot::to_seconds(stamp - last_stamp_);
  last_angles_ = wheel_angles;

  robot::Odometry odom;
  odom.stamp = stamp;
  // Attitude from the IMU (yaw, then nose-up pitch, then left-up roll): a scanner's returns
  // are only as level as this.
  odom.T_odom_base = Eigen::Translation3d(x_, y_, z_) *
                     Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(-pitch_, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(roll_, Eigen::Vector3d::UnitX());
  const double s_xy = config_.translation_sigma_per_m * distance_;
  const double s_yaw = config_.heading == OdometryConfig::Heading::kGyro
                           ? config_.yaw_sigma_per_s * robot::to_seconds(stamp)
                           : config_.yaw_sigma_per_rad * turned_;
  odom.pose_covariance.diagonal() << s_xy * s_xy, s_xy * s_xy, 1e-6, 1e-6, 1e-6,
      s_yaw * s_yaw + 1e-9;
  if (dt > 0.0) {
    forward_acceleration_ = (ds / dt - forward_speed_) / dt;
    forward_speed_ = ds / dt;
    odom.linear_velocity_base = Eigen::Vector3d(ds / dt, 0.0, 0.0);
    odom.angular_velocity_base = Eigen::Vector3d(0.0, 0.0, dyaw / dt);
  }
  odom.twist_covariance.diagonal() << 0.01, 1e-4, 1e-4, 1e-4, 1e-4, 0.01;
  last_stamp_ = stamp;
  return odom;
}

}  // namespace crossbench::sim
