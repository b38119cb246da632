#pragma once
// The simulator loop (MuJoCo's "data" side): one clock of integer nanoseconds; physics at a
// fixed rate; IMU, odometry and the autonomy stack called in lockstep at their own rates.
// Nothing here reads the wall clock, so a scenario and seed give the same run every time.
#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>

#include "robot/autonomy.hpp"
#include "robot/robot_model.hpp"
#include "sim/faults.hpp"
#include "sim/imu_model.hpp"
#include "sim/laser/laser_model.hpp"
#include "sim/physics_world.hpp"
#include "sim/verdicts.hpp"
#include "sim/wheel_odometry.hpp"
#include "sim/world.hpp"

namespace crossbench::sim {

struct SimulatorConfig {
  std::uint64_t seed = 1;
  int threads = 1;  // worker threads for sensors; results never depend on it
  // Ablation only: the odometry message carries the true pose (world frame = odometry
  // frame at t = 0), so that a map or a planner can be judged without localization error.
  // No scenario of the mission suite uses it.
  bool oracle_pose = false;
  Eigen::Vector3d start_xy_yaw = Eigen::Vector3d::Zero();
  PhysicsConfig physics;
  ImuConfig imu;
  OdometryConfig odometry;
  VerdictConfig verdicts;
  MissionConfig mission;
  // Sensors and the autonomy run at the first physics step at or after each due time, so
  // rates that divide the physics rate (160 Hz: 80, 40, 20 ...) are evenly spaced.
  double autonomy_rate_hz = 20.0;
  // The base controller turns (v, w) into wheel rates with this times the geometric track:
  // a skid-steer vehicle needs more differential speed than a differential drive to turn,
  // because its tyres scrub sideways. Unset: 1 + (wheelbase / track)^2, the usual estimate
  // from the lateral friction of four equally loaded tyres.
  std::optional<double> drive_track_scale;
  double trajectory_rate_hz = 40.0;
  // Laser scanners on the robot; their slices reach the autonomy as LaserScan messages.
  std::vector<laser::LaserConfig> lasers;
  // Reflectivity and angles of the robot's own body, which the scanners see too.
  Material robot_material{"robot", 0.5, 0.0, 0.5, 1.4};
  // Faults of the scanners and their link, applied to the slices on their way out.
  std::vector<FaultConfig> faults;
};

struct TrajectorySample {
  robot::TimeNs stamp = 0;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  // ground truth
  Eigen::Isometry3d T_odom_base = Eigen::Isometry3d::Identity();   // the robot's estimate
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();
  robot::DriveCommand command;
};

struct RunMetrics {
  double distance_m = 0.0;        // planar path length of the ground truth
  double odometry_error_m = 0.0;  // planar odometry error at the end
  double odometry_drift = 0.0;    // that error over the distance
  // The largest planar odometry error on the way: on a loop, errors of scale and of heading
  // partly cancel by the end.
  double max_odometry_error_m = 0.0;
  double max_tilt_rad = 0.0;  // largest angle between base z and world z
  double mean_speed_mps = 0.0;
  double final_goal_distance_m = 0.0;
  std::uint64_t laser_pulses = 0;
  std::uint64_t laser_returns = 0;  // pulses with an echo
};

// Wall-clock compute per component, for the figures only: nothing reads it to decide.
struct ComputeTimes {
  double physics_s = 0.0;
  double laser_s = 0.0;     // pattern, tracing, noise; not the autonomy's handling of scans
  double autonomy_s = 0.0;  // every call into the autonomy: maps, planning, control
  // Wheel odometry fused with the IMU, the localization until SLAM (computed here, where
  // the wheel encoders are read).
  double localization_s = 0.0;
};

struct RunOutcome {
  EndReason reason = EndReason::kNone;
  robot::TimeNs sim_time = 0;
  std::size_t waypoints_reached = 0;
  int collided_object = -1;
  std::string gave_up;  // the autonomy's words, for kUnreachable and kStoppedSafely
  RunMetrics metrics;
  ComputeTimes compute;
};

class SimulatorObserver {
 public:
  virtual ~SimulatorObserver() = default;
  virtual void on_sample(const TrajectorySample&) {}
  virtual void on_laser_scan(const robot::LaserScan&) {}
};

class Simulator {
 public:
  Simulator(const World& world, const robot::RobotModel& robot, const SimulatorConfig& config);
  ~Simulator();

  // One physics step, with every sensor and autonomy call that falls due. Returns the end
  // reason, kNone while the run goes on.
  EndReason step(robot::Autonomy& autonomy);
  // Steps until an end reason or until `stop` becomes true (then kInterrupted).
  RunOutcome run(robot::Autonomy& autonomy, SimulatorObserver* observer = nullptr,
                 const std::atomic<bool>* stop = nullptr);

  robot::TimeNs now() const;
  const VehicleState& state() const;
  const robot::Odometry& odometry() const;
  RunOutcome outcome() const;
  // Wheel rate targets for a body-frame command, scaled to respect every motor's limit.
  std::vector<double> wheel_rates_for(const robot::DriveCommand& command) const;
  // The scanners' faults and their episodes; null without faults.
  const FaultInjector* faults() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crossbench::sim
