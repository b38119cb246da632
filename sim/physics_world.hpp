#pragma once
// Rigid-body physics of one world and one vehicle (Bullet, kept behind this interface).
// The vehicle is the URDF's base body plus one rigid body per drive wheel, joined by hinge
// motors, so that skid-steer turning and wheel slip come out of the tyre contacts.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "robot/robot_model.hpp"
#include "robot/time.hpp"
#include "sim/world.hpp"

namespace crossbench::sim {

struct PhysicsConfig {
  // Fixed step: 6.25 ms is a whole number of ns, and the rover stays stable at it (tested);
  // Bullet costs about the same per step at any rate, so a lower rate is a faster bench.
  double rate_hz = 160.0;
  // 20 rather than Bullet's 10: a rover parked on a slope otherwise chatters (1 deg/s of
  // yaw jitter at 20 deg), for 20 % more time per step.
  int solver_iterations = 20;
  double gravity_mps2 = 9.81;
  double wheel_friction = 1.0;  // the tyre's side of the friction product
  double chassis_friction = 0.5;
};

struct VehicleState {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_velocity_world = Eigen::Vector3d::Zero();  // of the base origin
  Eigen::Vector3d angular_velocity_world = Eigen::Vector3d::Zero();
  std::vector<double> wheel_angles;  // joint positions in the URDF's sense [rad]
  std::vector<double> wheel_rates;   // [rad/s]
};

class PhysicsWorld {
 public:
  // Puts the robot at the planar start (x, y, yaw), settled onto the terrain under it.
  PhysicsWorld(const World& world, const robot::RobotModel& robot,
               const Eigen::Vector3d& start_xy_yaw, const PhysicsConfig& config);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  robot::TimeNs step_ns() const;
  // Joint-rate targets per wheel (order of RobotModel::wheels), clamped to each motor's limit;
  // the motors hold the targets with at most their effort limit.
  void set_wheel_rates(const std::vector<double>& rates);
  // Advances one fixed step, to time `t_after` (moving objects are placed for that time).
  void step(robot::TimeNs t_after);
  VehicleState vehicle_state() const;
  // Object indices (WorldConfig::objects) that the robot, chassis or wheels, touches after
  // the last step. Terrain is not an object: a chassis scraping a rock is not a collision.
  std::vector<int> object_contacts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crossbench::sim
