#include "sim/imu_model.hpp"

#include <cmath>

namespace crossbench::sim {

ImuModel::ImuModel(const ImuConfig& config, const Eigen::Isometry3d& T_base_imu, std::uint64_t seed,
                   double gravity)
    : config_(config), T_base_imu_(T_base_imu), noise_(seed, "imu.noise"), gravity_(gravity) {
  const RandomStream bias(seed, "imu.bias");
  for (int i = 0; i < 3; ++i) {
    gyro_bias_[i] = config.gyro_bias_sigma * bias.gaussian(i);
    accel_bias_[i] = config.accel_bias_sigma * bias.gaussian(3 + i);
  }
}

robot::Imu ImuModel::sample(robot::TimeNs stamp, const Eigen::Isometry3d& T_world_base,
                            const Eigen::Vector3d& angular_velocity_world,
                            const Eigen::Vector3d& linear_acceleration_world) {
  // Discrete white noise: a density times the square root of the sample rate.
  const double sqrt_rate = std::sqrt(config_.rate_hz);
  const Eigen::Matrix3d R_imu_world = (T_world_base.linear() * T_base_imu_.linear()).transpose();
  robot::Imu imu;
  imu.stamp = stamp;
  imu.frame = config_.frame;
  const std::uint64_t k = 6 * count_++;
  Eigen::Vector3d gyro_noise, accel_noise;
  for (int i = 0; i < 3; ++i) {
    gyro_noise[i] = config_.gyro_noise_density * sqrt_rate * noise_.gaussian(k + i);
    accel_noise[i] = config_.accel_noise_density * sqrt_rate * noise_.gaussian(k + 3 + i);
  }
  imu.angular_velocity = R_imu_world * angular_velocity_world + gyro_bias_ + gyro_noise;
  const Eigen::Vector3d gravity_world(0.0, 0.0, -gravity_);
  imu.specific_force =
      R_imu_world * (linear_acceleration_world - gravity_world) + accel_bias_ + accel_noise;
  return imu;
}

}  // namespace crossbench::sim
