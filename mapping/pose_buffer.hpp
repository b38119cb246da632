#pragma once
// Recent poses of the base in the map frame with their times, so that each laser return is
// placed with the pose of its own emission time (deskewing). Interpolates translation
// linearly and rotation by slerp; holds the nearest pose outside the buffered span.
#include <Eigen/Geometry>
#include <deque>
#include <optional>

#include "robot/time.hpp"

namespace crossbench::mapping {

struct StampedPose {
  robot::TimeNs stamp = 0;
  Eigen::Isometry3d T_map_base = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d covariance_xy_yaw = Eigen::Matrix3d::Zero();  // (x, y, yaw)
};

class PoseBuffer {
 public:
  explicit PoseBuffer(robot::TimeNs span = 5'000'000'000) : span_(span) {}
  // Poses must arrive in time order; an older one is ignored.
  void add(const StampedPose& pose);
  bool empty() const { return poses_.empty(); }
  const StampedPose& latest() const { return poses_.back(); }
  std::optional<Eigen::Isometry3d> T_map_base(robot::TimeNs stamp) const;
  // Every buffered pose carried into a corrected map frame: T_map_base becomes
  // T_corrected_map * T_map_base.
  void correct(const Eigen::Isometry3d& T_corrected_map);

 private:
  robot::TimeNs span_;
  std::deque<StampedPose> poses_;
};

}  // namespace crossbench::mapping
