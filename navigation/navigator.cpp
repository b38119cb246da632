#include "navigation/navigator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace crossbench::navigation {

namespace {
// A waypoint is reached this far inside the mission's tolerance (by odometry).
constexpr double kReachedFraction = 0.3;
// A current path ending short of the planning target is kept only with this much left [m].
constexpr double kMinRestM = 3.0;

// The index of the point of `path` nearest `here` (position_of gives each point's x, y), if
// the robot is still on the path: within two cells and half a metre of it.
template <class Path, class PositionOf>
std::optional<std::size_t> nearest_on(const Path& path, PositionOf position_of,
                                      const Eigen::Vector2d& here, double resolution) {
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double d = (position_of(path[i]) - here).squaredNorm();
    if (d < best) best = d, nearest = i;
  }
  if (std::sqrt(best) > 2.0 * resolution + 0.5) return std::nullopt;  // the robot left it
  return nearest;
}

// Adds the wall time of f() to `total` (for the figures).
template <class F>
void timed(double& total, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double yaw_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }
}  // namespace

Navigator::Navigator(const NavigatorConfig& config, mapping::MapBuilder& maps)
    : config_(config), maps_(maps), follower_(config.follow), health_(config.health) {}

void Navigator::start(const robot::MissionGoal& goal) {
  goal_ = goal;
  next_ = 0;
  forget_planned_path();
  // Count a waypoint reached well inside the mission's tolerance, so that the verdict,
  // which judges the true position, sees it reached despite odometry's error; the follower
  // stops a little inside that, so that it never halts just short of it.
  FollowerConfig follow = config_.follow;
  follow.goal_tolerance_m = 0.8 * kReachedFraction * goal.tolerance;
  follower_ = PathFollower(follow);
  last_plan_ = -1;
}

void Navigator::on_laser_scan(const robot::LaserScan& scan) {
  health_.on_scan(scan);
  timed(stats_.maps_cpu_s, [&] { maps_.on_laser_scan(scan); });
}

std::optional<Eigen::Isometry3d> Navigator::jump_to(const robot::Odometry& next) const {
  if (!have_odometry_ || next.stamp <= odometry_.stamp) return std::nullopt;
  // The last message's twist (the wheel odometry's is over the interval before it) held over
  // this one: at 1 m/s^2 that is a millimetre off in 25 ms.
  const double dt = robot::to_seconds(next.stamp - odometry_.stamp);
  const Eigen::Vector3d w = odometry_.angular_velocity_base * dt;
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation() = odometry_.linear_velocity_base * dt;
  if (w.norm() > 0.0)
    step.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  const Eigen::Isometry3d predicted = odometry_.T_odom_base * step;
  const Eigen::Isometry3d off = predicted.inverse() * next.T_odom_base;
  // Position and heading only: the tilt settles as the odometry's IMU filter converges (by
  // 21 deg in one message at the flagship's start), which the yaw-rate twist cannot predict.
  if (off.translation().norm() <= config_.jump_m &&
      std::abs(std::atan2(off.linear()(1, 0), off.linear()(0, 0))) <= config_.jump_rad)
    return std::nullopt;
  return next.T_odom_base * predicted.inverse();
}

void Navigator::on_odometry(const robot::Odometry& odometry) {
  if (const auto correction = jump_to(odometry)) {
    ++stats_.pose_jumps;
    timed(stats_.maps_cpu_s, [&] { maps_.restart_local_maps(*correction); });
    for (Eigen::Vector3d& o : unseen_obstacles_) {
      const Eigen::Vector3d at = *correction * Eigen::Vector3d(o.x(), o.y(), 0.0);
      o.head<2>() = at.head<2>();
    }
    remapping_until_ = odometry.stamp + robot::from_seconds(config_.remap_hold_s);
    // The path was planned in the frame before the jump, on maps that are gone.
    follower_.set_path({});
    forget_planned_path();
    driving_since_ = -1;
    driven_.clear();
  }
  timed(stats_.maps_cpu_s, [&] { maps_.on_odometry(odometry); });
  odometry_ = odometry;
  have_odometry_ = true;
}

void Navigator::forget_planned_path() {
  current_cells_.clear();
  current_poses_.clear();
}

bool Navigator::keep_current(const CostMap& map, const GridPath& fresh, const Eigen::Vector2d& here,
                             const Eigen::Vector2d& target) const {
  if (current_cells_.size() < 2) return false;
  const mapping::GridWindow& w = map.window();
  // The rest of the current path: from its cell nearest the robot on.
  const auto nearest = nearest_on(
      current_cells_, [&](const mapping::CellIndex& c) { return w.centre_of(c); }, here,
      w.resolution());
  if (!nearest) return false;
  const std::vector<mapping::CellIndex> rest(current_cells_.begin() + *nearest,
                                             current_cells_.end());
  const auto rest_cost = grid_path_cost(map, rest);
  if (!rest_cost) return false;  // blocked now: replace it
  // Forbidden now, by a turn through a heading that the new map forbids: replace it.
  if (turns_through_forbidden(map, rest, heading_bin(yaw_of(odometry_.T_odom_base)))) return false;
  const double on = (w.centre_of(rest.back()) - target).norm();
  // A path that stops short of the target is kept only while plenty of it is left ahead.
  if (on > 2.0 * w.resolution() && rest.size() * w.resolution() < kMinRestM) return false;
  return fresh.cost >= config_.switch_fraction * (*rest_cost + on);
}

bool Navigator::keep_current_ompl(const CostMap& map, const std::vector<Eigen::Vector3d>& fresh,
                                  const Eigen::Vector2d& here,
                                  const Eigen::Vector2d& target) const {
  if (current_poses_.size() < 2) return false;
  const mapping::GridWindow& w = map.window();
  const auto nearest = nearest_on(
      current_poses_, [](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.head<2>()); }, here,
      w.resolution());
  if (!nearest) return false;
  const std::vector<Eigen::Vector3d> rest(current_poses_.begin() + *nearest, current_poses_.end());
  const auto rest_cost = ompl_path_cost(map, rest);
  if (!rest_cost) return false;  // blocked or forbidden now: replace it
  const double on = (rest.back().head<2>() - target).norm();
  double rest_m = 0.0;
  for (std::size_t i = 1; i < rest.size(); ++i)
    rest_m += (rest[i].head<2>() - rest[i - 1].head<2>()).norm();
  if (on > 2.0 * w.resolution() && rest_m < kMinRestM) return false;
  const auto fresh_cost = ompl_path_cost(map, fresh);
  return !fresh_cost || *fresh_cost >= config_.switch_fraction * (*rest_cost + on);
}

namespace {
// Where a route first leaves the square of half-width `half` about `centre` (to a
// centimetre), or its end if it never does.
Eigen::Vector2d leaving_point(const std::vector<Eigen::Vector2d>& route,
                              const Eigen::Vector2d& centre, double half) {
  const auto inside = [&](const Eigen::Vector2d& p) {
    return std::max(std::abs(p.x() - centre.x()), std::abs(p.y() - centre.y())) <= half;
  };
  for (std::size_t i = 1; i < route.size(); ++i) {
    if (inside(route[i])) continue;
    Eigen::Vector2d in = route[i - 1], out = route[i];
    while ((out - in).norm() > 0.01) {
      const Eigen::Vector2d mid = 0.5 * (in + out);
      (inside(mid) ? in : out) = mid;
    }
    return in;
  }
  return route.back();
}
}  // namespace

bool Navigator::plan(const Eigen::Vector2d& goal, robot::TimeNs now) {
  timed(stats_.maps_cpu_s, [&] { maps_.update_composites(); });
  const auto t0 = std::chrono::steady_clock::now();
  // Crossability at the planning resolution, over the pooled and filled local map.
  const mapping::HeightGrid heights = planning_grid(maps_.local_elevation().grid(), config_.grid);
  mapping::CrossabilityLimits limits = maps_.config().limits;
  limits.climb_rad = std::min(limits.climb_rad, learned_climb_rad_);
  mapping::CrossabilityMap crossability(heights.window, limits);
  crossability.update_all(heights);
  CostMap map = build_cost_map(heights, crossability, config_.cost);
  if (config_.ompl && config_.cost.use_crossability) {
    // The OMPL planner's segments lie between bins: they need the steps apart (CostMap).
    mapping::CrossabilityMap steps(heights.window, steps_only(limits));
    steps.update_all(heights);
    map.set_step_free(steps);
  }
  for (const Eigen::Vector3d& o : unseen_obstacles_) map.set_lethal_disc(o.head<2>(), o.z());
  if (goal_.area) {
    const Eigen::Vector2d margin = Eigen::Vector2d::Constant(config_.area_margin_m);
    map.keep_inside(goal_.area->min + margin, goal_.area->max - margin);
  }
  const mapping::GridWindow& w = map.window();
  const Eigen::Vector2d here = odometry_.T_odom_base.translation().head<2>();
  // A goal beyond the window: the farthest cell of the line to it still inside, a cell in.
  Eigen::Vector2d target = goal;
  const double half = 0.5 * (w.cells() - 2) * w.resolution();
  const Eigen::Vector2d centre = w.centre_of(w.at(w.cells() / 2, w.cells() / 2));
  const Eigen::Vector2d d = goal - centre;
  const double reach = std::max(std::abs(d.x()), std::abs(d.y()));
  if (reach > half) target = centre + d * (half / reach);
  if (reach > half && config_.prior) {
    if (const auto route = config_.prior->route(here, goal))
      target = leaving_point(*route, centre, half);
  }
  std::vector<Eigen::Vector2d> points{here};
  double length = 0.0;
  bool found = false, kept = false;
  if (config_.ompl) {
    const Eigen::Vector3d start(here.x(), here.y(), yaw_of(odometry_.T_odom_base));
    if (const auto path = plan_ompl_path(map, start, target, *config_.ompl)) {
      found = true;
      kept = keep_current_ompl(map, path->poses, here, target);
      if (!kept) {
        current_poses_ = path->poses;
        length = path->length_m;
        for (std::size_t i = 1; i < path->poses.size(); ++i)
          points.push_back(path->poses[i].head<2>());
      }
    }
  } else if (auto path = plan_grid_path(map, w.cell_of(here.x(), here.y()),
                                        w.cell_of(target.x(), target.y()))) {
    found = true;
    // Where the 8-connected path would turn the robot through a heading its cell forbids (a
    // zigzag across a slope), plan again with the heading as state; with no such path, the
    // 8-connected one stands.
    const int heading = heading_bin(yaw_of(odometry_.T_odom_base));
    if (turns_through_forbidden(map, path->cells, heading)) {
      ++stats_.heading_plans;
      auto turned = plan_heading_path(map, path->cells.front(), heading, path->cells.back(),
                                      config_.turn_cost_m);
      if (turned) path = std::move(turned);
    }
    kept = keep_current(map, *path, here, target);
    if (!kept) {
      current_cells_ = path->cells;
      length = path->length_m;
      for (std::size_t i = 1; i < path->cells.size(); ++i)
        points.push_back(w.centre_of(path->cells[i]));
    }
  }
  stats_.planning_cpu_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++stats_.plans;
  plans_.push_back(PlanRecord{now, next_, {}});
  if (!found) {
    ++stats_.failed_plans;
    return false;
  }
  if (kept) {
    ++stats_.kept;
    // A path planned while the goal lay beyond the map ends at the map's edge, up to two
    // cells short of it (keep_current); the follower stops at its end, so carry it on to the
    // goal, or the robot halts where the waypoint never counts as reached.
    if (target == goal && follower_.path().back() != goal) {
      std::vector<Eigen::Vector2d> on_to_goal = follower_.path();
      on_to_goal.push_back(goal);
      follower_.set_path(std::move(on_to_goal));
    }
    plans_.back().path = follower_.path();
    return true;
  }
  if (target == goal) points.back() = goal;
  plans_.back().path = points;
  follower_.set_path(std::move(points));
  stats_.last_path_length_m = length;
  return true;
}

robot::DriveCommand Navigator::command(robot::TimeNs now) {
  robot::DriveCommand stop;
  stop.stamp = now;
  if (!have_odometry_ || gave_up_ || stopped_safely_ || next_ >= goal_.waypoints.size())
    return stop;
  const robot::SensorStatus health = health_.update(now);
  if (health.state == robot::SensorStatus::State::kFailed) {
    // Blind: stop (the wheels brake at once) and wait; a waiting robot is not stuck.
    if (failed_since_ < 0) failed_since_ = now;
    if (robot::to_seconds(now - failed_since_) > config_.recovery_timeout_s) {
      char why[200];
      std::snprintf(why, sizeof why,
                    "scanner '%s' failed at %.2f s (%s) and did not recover within %.1f s",
                    health.sensor.c_str(), robot::to_seconds(failed_since_), health.detail.c_str(),
                    config_.recovery_timeout_s);
      stopped_safely_ = why;
    }
    return stop;
  }
  failed_since_ = -1;
  if (backing_off_until_ >= 0) {
    if (now < backing_off_until_) {
      robot::DriveCommand back = stop;
      back.linear = back_off_direction_ * config_.back_off_speed_mps;
      return back;
    }
    backing_off_until_ = -1;
    last_plan_ = -1;  // plan again now, on what was learned
    forget_planned_path();
  }
  if (remapping_until_ >= 0) {
    if (now < remapping_until_) return stop;  // mapping afresh after a pose jump
    remapping_until_ = -1;
    last_plan_ = -1;
  }
  const Eigen::Vector2d here = odometry_.T_odom_base.translation().head<2>();
  const Eigen::Vector2d goal = goal_.waypoints[next_];
  const bool last = next_ + 1 == goal_.waypoints.size();
  arrived_ = false;
  if ((here - goal).norm() <= kReachedFraction * goal_.tolerance) {
    if (last) {
      arrived_ = true;
      return stop;
    }
    ++next_;
    recoveries_here_ = 0;
    forget_planned_path();
    last_plan_ = -1;
    return stop;
  }
  const robot::TimeNs period = static_cast<robot::TimeNs>(config_.replan_period_s * 1e9);
  if (last_plan_ < 0 || now - last_plan_ >= period) {
    last_plan_ = now;
    if (plan(goal, now)) {
      failures_ = 0;
    } else if (++failures_ >= config_.failures_before_unreachable) {
      gave_up_ = "no path to waypoint " + std::to_string(next_) + " after " +
                 std::to_string(failures_) + " plans in a row";
      return stop;
    }
  }
  const Eigen::Vector3d pose(here.x(), here.y(), yaw_of(odometry_.T_odom_base));
  robot::DriveCommand cmd;
  timed(stats_.control_cpu_s, [&] { cmd = follower_.command(pose); });
  if (health.state == robot::SensorStatus::State::kDegraded) {
    cmd.linear *= config_.degraded_speed_fraction;  // both: the same curvature, slower
    cmd.angular *= config_.degraded_speed_fraction;
  }
  cmd.stamp = now;
  const bool driving = std::abs(cmd.linear) >= config_.stuck_min_speed_mps &&
                       (driving_since_ < 0 || (cmd.linear > 0) == (last_linear_ > 0));
  if (!driving) {
    driving_since_ = -1;
    driven_.clear();
  } else {
    if (driving_since_ < 0) driving_since_ = now;
    driven_.emplace_back(now, here);
  }
  last_linear_ = cmd.linear;
  if (driving && stuck(now)) {
    if (!recover(now, cmd.linear)) {
      gave_up_ = "stuck: no progress towards waypoint " + std::to_string(next_) + " after " +
                 std::to_string(config_.max_recoveries) + " recoveries";
    }
    return stop;
  }
  return cmd;
}

bool Navigator::stuck(robot::TimeNs now) {
  const robot::TimeNs window = robot::from_seconds(config_.stuck_window_s);
  if (now - driving_since_ < window) return false;
  // The position stuck_window_s ago is the latest sample at or before then.
  while (driven_.size() > 1 && driven_[1].first <= now - window) driven_.pop_front();
  return (driven_.back().second - driven_.front().second).norm() < config_.stuck_progress_m;
}

bool Navigator::recover(robot::TimeNs now, double commanded_linear) {
  if (++recoveries_here_ > config_.max_recoveries) return false;
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double direction = commanded_linear >= 0.0 ? 1.0 : -1.0;
  const Eigen::Matrix3d R = odometry_.T_odom_base.linear();
  // Nose up along the motion: the body's x axis rises (forward) or falls (backward).
  const double pitch = direction * std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  Recovery r;
  r.stamp = now;
  r.position = odometry_.T_odom_base.translation().head<2>();
  char what[160];
  if (pitch > config_.climbing_pitch_deg * kDeg) {
    learned_climb_rad_ =
        std::min(learned_climb_rad_, pitch - config_.learned_climb_margin_deg * kDeg);
    std::snprintf(what, sizeof what, "stuck climbing at %.1f deg: climb limit now %.1f deg",
                  pitch / kDeg, learned_climb_rad_ / kDeg);
  } else {
    const Eigen::Vector2d heading = direction * Eigen::Vector2d(R(0, 0), R(1, 0)).normalized();
    const Eigen::Vector2d at = r.position + config_.obstacle_ahead_m * heading;
    unseen_obstacles_.emplace_back(at.x(), at.y(), config_.obstacle_radius_m);
    std::snprintf(what, sizeof what, "unseen obstacle at (%.2f, %.2f)", at.x(), at.y());
  }
  r.learned = what;
  recoveries_.push_back(r);
  backing_off_until_ = now + robot::from_seconds(config_.back_off_m / config_.back_off_speed_mps);
  back_off_direction_ = -direction;
  driving_since_ = -1;
  driven_.clear();
  return true;
}

}  // namespace crossbench::navigation
