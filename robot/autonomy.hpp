#pragma once
// The seam between the bench and an autonomy stack: messages in, DriveCommand out.
// The simulator calls it in lockstep with simulated time; an implementation must not read
// any ground truth, nor let the wall clock decide anything (timing itself for a report is
// fine).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "robot/messages.hpp"
#include "robot/time.hpp"

namespace crossbench::robot {

// What the operator tells the robot: waypoints in the odometry frame, visited in order.
// The odometry frame starts at the robot's start pose in the world (the operator knows where
// the robot was put down), so goals given in world coordinates are valid in it at t = 0.
// The field the robot is to keep to, as the operator marks it out: an axis-aligned rectangle
// in the same frame. Past a simulated terrain's edge there is no ground, and no return says
// so: without the area, a planner that takes unknown ground as passable plans off the world.
struct OperatingArea {
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

struct MissionGoal {
  std::vector<Eigen::Vector2d> waypoints;
  double tolerance = 0.5;             // [m], planar distance to the last waypoint
  std::optional<OperatingArea> area;  // none: the robot may go anywhere
};

class Autonomy {
 public:
  virtual ~Autonomy() = default;
  virtual std::string name() const = 0;
  virtual void start(const MissionGoal& goal) = 0;
  virtual void on_laser_scan(const LaserScan&) {}
  virtual void on_odometry(const Odometry&) {}
  virtual void on_imu(const Imu&) {}
  virtual void on_sensor_status(const SensorStatus&) {}
  // Called at the autonomy rate; returns the command held until the next call.
  virtual DriveCommand command(TimeNs now) = 0;
  // Set once the stack has given up on the mission (why, in its words): the run ends as a
  // failure, reason "unreachable", instead of running out its time.
  virtual std::optional<std::string> gave_up() const { return std::nullopt; }
  // Set once the stack has stopped for good because a sensor it needs did not come back
  // (why, in its words): the run ends as a failure, reason "stopped_safely".
  virtual std::optional<std::string> stopped_safely() const { return std::nullopt; }
  // True while the stack holds still where it believes the last waypoint is. If the
  // verdict, which judges the true position, has not counted the goal 2 s after that
  // began, the run ends as a failure, reason "arrived_off_goal" (the stack's pose was off
  // by more than the tolerance), instead of running out its time.
  virtual bool arrived() const { return false; }
};

}  // namespace crossbench::robot
