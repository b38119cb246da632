#include "navigation/path_follower.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::navigation {

void PathFollower::set_path(std::vector<Eigen::Vector2d> path) {
  path_ = std::move(path);
  along_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i)
    along_[i] = along_[i - 1] + (path_[i] - path_[i - 1]).norm();
  segment_ = 0;
  cross_track_ = progress_ = 0.0;
}

bool PathFollower::at_goal(const Eigen::Vector2d& xy) const {
  return path_.empty() || (xy - path_.back()).norm() <= config_.goal_tolerance_m;
}

robot::DriveCommand PathFollower::command(
    const Eigen::Vector3d& pose, const std::function<double(const Eigen::Vector2d&)>& cost) {
  robot::DriveCommand cmd;
  const Eigen::Vector2d p = pose.head<2>();
  last_speed_ = 0.0;
  if (path_.size() < 2 || at_goal(p)) return cmd;
  // The nearest point on the path, searching forward from the last segment.
  double best = 1e18, best_s = along_[segment_];
  for (std::size_t i = segment_; i + 1 < path_.size(); ++i) {
    const Eigen::Vector2d a = path_[i], b = path_[i + 1];
    const double len = (b - a).norm();
    const double u = len > 0 ? std::clamp((p - a).dot(b - a) / (len * len), 0.0, 1.0) : 0.0;
    const double d = (a + u * (b - a) - p).norm();
    if (d < best) {
      best = d;
      best_s = along_[i] + u * len;
      segment_ = i;
    }
    if (along_[i] > best_s + 2.0 * config_.lookahead_m + best) break;  // far enough ahead
  }
  cross_track_ = best;
  progress_ = best_s;
  // The lookahead point.
  const double lookahead =
      std::max(config_.lookahead_m, config_.lookahead_time_s * std::abs(last_speed_));
  const double target_s = std::min(best_s + lookahead, along_.back());
  std::size_t j = segment_;
  while (j + 1 < path_.size() - 1 && along_[j + 1] < target_s) ++j;
  const double seg = along_[j + 1] - along_[j];
  const double u = seg > 0 ? (target_s - along_[j]) / seg : 0.0;
  const Eigen::Vector2d target = path_[j] + u * (path_[j + 1] - path_[j]);
  const Eigen::Vector2d d = target - p;
  const double bearing = std::atan2(d.y(), d.x());
  const double error = std::remainder(bearing - pose.z(), 2 * M_PI);
  if (std::abs(error) > config_.turn_in_place_above) {
    cmd.angular = std::copysign(config_.max_yaw_rate, error);
    return cmd;
  }
  // Pure pursuit: the arc through the target has curvature 2 sin(error) / distance.
  const double distance = std::max(d.norm(), 1e-3);
  const double curvature = 2.0 * std::sin(error) / distance;
  double v = config_.max_speed_mps / (1.0 + config_.curvature_slowdown_m * std::abs(curvature));
  if (cost) v /= 1.0 + config_.cost_slowdown * std::max(0.0, cost(p));
  const double to_goal = along_.back() - best_s;
  v = std::min(
      v, config_.max_speed_mps * std::clamp(to_goal / config_.slow_down_distance_m, 0.0, 1.0));
  v = std::max(v, config_.min_speed_mps);
  if (std::abs(v * curvature) > config_.max_yaw_rate)
    v = config_.max_yaw_rate / std::abs(curvature);
  cmd.linear = v;
  cmd.angular = v * curvature;
  last_speed_ = v;
  return cmd;
}

}  // namespace crossbench::navigation
