#pragma once
// A strapdown IMU: true angular rate and specific force at the IMU's link, plus a constant
// bias drawn once per run and white noise per sample (counter-based, so reproducible).
#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "robot/messages.hpp"
#include "sim/random_stream.hpp"

namespace crossbench::sim {

struct ImuConfig {
  double rate_hz = 160.0;             // one sample per physics step at the default rate
  std::string frame = "base";         // URDF link; "base" means the base body's frame
  double gyro_noise_density = 5e-5;   // [rad/s/sqrt(Hz)], angle random walk
  double gyro_bias_sigma = 5e-5;      // [rad/s] per axis, a calibrated MEMS gyro's residual
  double accel_noise_density = 1e-3;  // [m/s^2/sqrt(Hz)]
  double accel_bias_sigma = 0.02;     // [m/s^2] per axis
};

class ImuModel {
 public:
  // T_base_imu: the IMU link in the base frame.
  ImuModel(const ImuConfig& config, const Eigen::Isometry3d& T_base_imu, std::uint64_t seed,
           double gravity);

  // Truth of the base at the sample time; `linear_acceleration_world` is that of the IMU point.
  robot::Imu sample(robot::TimeNs stamp, const Eigen::Isometry3d& T_world_base,
                    const Eigen::Vector3d& angular_velocity_world,
                    const Eigen::Vector3d& linear_acceleration_world);
  const Eigen::Isometry3d& T_base_imu() const { return T_base_imu_; }

 private:
  ImuConfig config_;
  Eigen::Isometry3d T_base_imu_;
  RandomStream noise_;
  Eigen::Vector3d gyro_bias_;
  Eigen::Vector3d accel_bias_;
  double gravity_;
  std::uint64_t count_ = 0;
};

}  // namespace crossbench::sim
