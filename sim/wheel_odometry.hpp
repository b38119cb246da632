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
  // Tilt filter: the accelerometer's gravity direction corrects the integrated gyro with
  // this time constant, long enough that braking and bumps do not tilt the estimate. The
  // gyro's residual bias (the IMU's 5e-5 rad/s) drifts 0.03 deg in 10 s, under the
  // accelerometer's own bias (0.12 deg); at 1 s the rover's shaking and accelerating leaked
  // into the tilt (flagship pitch RMS 0.54 deg against 0.41; the ramp world passed on none of
  // seeds 1-6, on four at 10 s).
  double tilt_time_constant_s = 10.0;
  // At rest the accelerometer reads gravity alone: a second of levelling weighs as much as
  // this many seconds of driving, which carry vibration and what wheel slip hides of the
  // acceleration.
  double rest_weight = 10.0;
  // The base holds the rover still for this long at the start while the odometry levels the
  // IMU, as rovers do before they drive. Driving off at once, the rover levels from its
  // launch (wheels spinning up, the chassis bouncing on its drop onto the wheels). Over the
  // 22 suite worlds, the tilt's worst error from 0.5 s on: driving at once, median 1.5 deg,
  // worst 17 deg (the fast world, whose odometry then climbed 0.5 m), and 1-30 deg before;
  // held for 0.5 s, median 0.29 deg, worst 0.64 deg. The maps show it: on the ramp world's
  // flat ground at 20 s (seeds 1, 2, 5), 61-369 planning cells read over 8 cm high (726-1550
  // over 4 cm) driving at once, 0-1 (16-23) levelled, 0 (7) on the true pose; at 16 s
  // (seeds 5, 8), the ramp's known cells allowed the climb east in 62 % driving at once,
  // 83-87 % levelled, 91-92 % on the true pose.
  // Off (0) by default: over seeds 1-16, 0.5 s took the ramp world from 7 to 10 successes
  // (before crossability measured a ramp's steps from the robot's pitch; without levelling it
  // now passes 14) but the rubble world (SLAM, held for its first scan) from 14 to 10
  // (arrived off the goal, the odometry under the SLAM 0.6-1.5 m off), and the suite's ramp
  // run (seed 1) ended arrived_off_goal 0.51 m from its goal: a turn in place on the ramp at
  // 25 s slid it 0.22 m with the odometry reading no motion. The ramp world's tip-overs were
  // the rover leaving the world at y = 12 m: after failing to climb the ramp for tens of
  // seconds (the map's noise read as steps on it), it planned round the ramp's end through
  // unknown cells.
  double levelling_s = 0.0;
};

class WheelOdometry {
 public:
  // The odometry frame is the world frame at t = 0: the pose starts at the start pose; its
  // roll and pitch come from the IMU (levelled from its first samples, then gyro and gravity).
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
  // Gravity's reaction in the base frame (the world's up, 9.81 m/s^2 long): what pitch_ and
  // roll_ are read from.
  Eigen::Vector3d up_ = Eigen::Vector3d(0.0, 0.0, 9.81);
  double pitch_ = 0.0;                 // nose up positive [rad]
  double roll_ = 0.0;                  // left side up positive [rad]
  double levelled_s_ = 0.0;            // the weight of the levelling's mean, once it ends
  double tilt_memory_s_ = 0.0;         // usable accelerometer time so far, up to the time constant
  double forward_speed_ = 0.0;         // from the wheels [m/s]
  double forward_acceleration_ = 0.0;  // [m/s^2]
  double distance_ = 0.0, turned_ = 0.0;
  double track_ = 0.0;
};

}  // namespace crossbench::sim
