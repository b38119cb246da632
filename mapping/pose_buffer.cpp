#include "mapping/pose_buffer.hpp"

#include <algorithm>

namespace crossbench::mapping {

void PoseBuffer::add(const StampedPose& pose) {
  if (!poses_.empty() && pose.stamp <= poses_.back().stamp) {
    if (pose.stamp == poses_.back().stamp) poses_.back() = pose;
    return;
  }
  poses_.push_back(pose);
  while (poses_.size() > 2 && poses_.front().stamp < pose.stamp - span_) poses_.pop_front();
}

void PoseBuffer::correct(const Eigen::Isometry3d& T_corrected_map) {
  for (StampedPose& p : poses_) p.T_map_base = T_corrected_map * p.T_map_base;
}

std::optional<Eigen::Isometry3d> PoseBuffer::T_map_base(robot::TimeNs stamp) const {
  if (poses_.empty()) return std::nullopt;
  if (stamp <= poses_.front().stamp) return poses_.front().T_map_base;
  if (stamp >= poses_.back().stamp) return poses_.back().T_map_base;
  const auto after =
      std::lower_bound(poses_.begin(), poses_.end(), stamp,
                       [](const StampedPose& p, robot::TimeNs t) { return p.stamp < t; });
  const auto before = after - 1;
  const double u = double(stamp - before->stamp) / double(after->stamp - before->stamp);
  const Eigen::Quaterniond q0(before->T_map_base.rotation());
  const Eigen::Quaterniond q1(after->T_map_base.rotation());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q0.slerp(u, q1).toRotationMatrix();
  T.translation() =
      (1.0 - u) * before->T_map_base.translation() + u * after->T_map_base.translation();
  return T;
}

}  // namespace crossbench::mapping
