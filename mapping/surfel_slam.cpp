#include "mapping/surfel_slam.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "mapping/scan_deskew.hpp"

namespace crossbench::mapping {

namespace {

constexpr double kMinLoopKeySpacingM = 1.0;

using Matrix6 = Eigen::Matrix<double, 6, 6>;

double angle_of(const Eigen::Isometry3d& T) { return Eigen::AngleAxisd(T.linear()).angle(); }

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// A registration's covariance is over a left perturbation (translation, rotation) of
// T_model_scene in the model's frame. The edge T_a_b = A * T_model_scene * B (A = T_a_model)
// is perturbed on the left by Ad(A) of it; the pose graph's residual of T_a_b against its
// measurement M is (t - t_M, 2 vec(q_M q^-1)), to first order J = [[I, -[t_M]x], [0, -I]]
// times that perturbation.
Matrix6 edge_information(const Matrix6& registration_covariance, const Eigen::Isometry3d& A,
                         const Eigen::Isometry3d& measured) {
  Matrix6 adjoint = Matrix6::Zero();
  adjoint.topLeftCorner<3, 3>() = A.linear();
  adjoint.topRightCorner<3, 3>() = skew(A.translation()) * A.linear();
  adjoint.bottomRightCorner<3, 3>() = A.linear();
  Matrix6 J = Matrix6::Identity();
  J.topRightCorner<3, 3>() = -skew(measured.translation());
  J.bottomRightCorner<3, 3>() = -Eigen::Matrix3d::Identity();
  const Matrix6 M = J * adjoint;
  Matrix6 covariance = M * registration_covariance * M.transpose();
  covariance = 0.5 * (covariance + covariance.transpose());
  Matrix6 information = covariance.inverse();
  return 0.5 * (information + information.transpose());
}

// Over (x y z roll pitch yaw) of a pose about the level: horizontal, vertical, tilt, heading.
Matrix6 pose_information(double horizontal_m, double vertical_m, double tilt_rad,
                         double heading_rad) {
  Eigen::Matrix<double, 6, 1> sigma;
  sigma << horizontal_m, horizontal_m, vertical_m, tilt_rad, tilt_rad, heading_rad;
  return sigma.cwiseProduct(sigma).cwiseInverse().asDiagonal();
}

// `pose` with its roll and pitch replaced by those of `attitude` (Z-Y-X angles).
Eigen::Isometry3d levelled(const Eigen::Isometry3d& pose, const Eigen::Isometry3d& attitude) {
  const Eigen::Matrix3d& R = pose.linear();
  const Eigen::Matrix3d& A = attitude.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double pitch = std::asin(std::clamp(-A(2, 0), -1.0, 1.0));
  const double roll = std::atan2(A(2, 1), A(2, 2));
  Eigen::Isometry3d out = pose;
  out.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  return out;
}

// What a registration's surfels fix of the sensor's pose (see SurfelSlamStats): the sigma of
// the weakest horizontal direction and of the heading, from their information about the map's
// origin carried to the sensor.
std::pair<double, double> scene_fix(const Matrix6& scene_information,
                                    const Eigen::Vector3d& sensor) {
  constexpr double kRegularization = 1.0 / (kUnfixedSigma * kUnfixedSigma);
  Matrix6 information = information_about(scene_information, sensor);
  information.diagonal().array() += kRegularization;
  const Matrix6 covariance = information.ldlt().solve(Matrix6::Identity());
  const Eigen::Matrix2d horizontal =
      0.5 * (covariance.topLeftCorner<2, 2>() + covariance.topLeftCorner<2, 2>().transpose());
  const double weakest =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(horizontal).eigenvalues().maxCoeff();
  const auto sigma = [](double variance) {
    return std::min(kUnfixedSigma, std::sqrt(std::max(variance, 0.0)));
  };
  return {sigma(weakest), sigma(covariance(5, 5))};
}

bool positive_definite(const Matrix6& m) {
  return m.allFinite() && m.isApprox(m.transpose()) && m.llt().info() == Eigen::Success;
}

}  // namespace

Eigen::Matrix<double, 6, 6> prediction_information(const SurfelSlamConfig& config) {
  return pose_information(config.prediction_sigma_m, config.prediction_sigma_vertical_m,
                          config.prediction_sigma_tilt_rad, config.prediction_sigma_heading_rad);
}

SurfelSlam::SurfelSlam(const SurfelSlamConfig& config, const robot::RobotModel& robot,
                       const SensorMount& mount)
    : config_(config),
      mount_(mount),
      self_filter_(robot, config.self_filter_margin_m,
                   config.self_filter_margin_m + 3.0 * mount.range_sigma_m),
      local_map_(config.local_map),
      ground_(config.ground) {
  if (!(config.scan_period_s > 0.0) || !(config.key_pose_distance_m > 0.0) ||
      !(config.edge_radius_m >= 0.0) || !(config.max_range_m > 0.0))
    throw std::invalid_argument(
        "surfel slam: scan_period_s, key_pose_distance_m and max_range_m must be positive");
}

void SurfelSlam::on_odometry(const robot::Odometry& odometry) {
  if (first_odometry_ < 0) first_odometry_ = odometry.stamp;
  StampedPose pose;
  pose.stamp = odometry.stamp;
  pose.T_map_base = odometry.T_odom_base;
  odometry_.add(pose);
  if (keys_.empty()) {
    path_.push_back({odometry.stamp, -1, odometry.T_odom_base});
  } else {
    const KeyView& key = keys_.back();
    path_.push_back({odometry.stamp, static_cast<int>(keys_.size()) - 1,
                     key.T_local_base.inverse() * T_local_odom_ * odometry.T_odom_base});
  }
}

std::vector<StampedPose> SurfelSlam::smoothed_trajectory() const {
  // In hindsight, one level for the whole path: the latest. Each sample's own, which moves
  // over the run, turned the path piece by piece about the odometry's origin (18 m off on
  // slam_loop, whose seed 11 came out 17 cm low at 12 s). Before the first scan the local
  // frame is the odometry's.
  const Eigen::Isometry3d level(level_);
  std::vector<StampedPose> out;
  out.reserve(path_.size());
  for (const PathSample& p : path_) {
    StampedPose pose;
    pose.stamp = p.stamp;
    pose.T_map_base =
        p.key < 0 ? level * p.T_key_base : level * graph_.pose(keys_[p.key].node) * p.T_key_base;
    out.push_back(pose);
  }
  return out;
}

void SurfelSlam::on_laser_scan(const robot::LaserScan& scan) {
  if (scan.frame != mount_.name || scan.returns.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  const robot::TimeNs period = robot::from_seconds(config_.scan_period_s);
  for (const robot::LaserReturn& r : scan.returns) {
    if (scan_start_ < 0) scan_start_ = r.stamp;
    if (r.stamp - scan_start_ >= period) {
      close_scan();
      returns_.clear();
      scan_start_ = r.stamp;
    }
    if (!(r.range > 0.f) || r.range > config_.max_range_m) continue;
    const double ce = std::cos(r.elevation);
    const Eigen::Vector3d p_sensor =
        double(r.range) *
        Eigen::Vector3d(ce * std::cos(r.azimuth), ce * std::sin(r.azimuth), std::sin(r.elevation));
    // As the maps do: the range noise puts some returns off the body just outside it.
    if (self_filter_.is_robot(mount_.T_base_sensor * p_sensor,
                              self_filter_.margin() + 3.0 * mount_.range_sigma_m))
      continue;
    returns_.push_back(r);
  }
  stats_.cpu_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void SurfelSlam::close_scan() {
  if (returns_.empty() || odometry_.empty()) return;
  const robot::TimeNs reference = returns_.back().stamp;
  if (first_odometry_ < 0 ||
      reference - first_odometry_ < robot::from_seconds(config_.start_delay_s))
    return;
  const auto deskewed = deskew_scan(returns_, odometry_, mount_.T_base_sensor, reference,
                                    config_.model_range_noise ? mount_.range_sigma_m : 0.0);
  if (!deskewed || deskewed->beams.empty()) return;
  ++stats_.scans;
  ++scans_since_key_;
  const Eigen::Isometry3d T_odom_sensor = deskewed->T_map_sensor;
  const Eigen::Isometry3d prediction = T_local_odom_ * T_odom_sensor;
  const Eigen::Isometry3d T_odom_base = *odometry_.T_map_base(reference);
  Eigen::Isometry3d T_local_sensor = prediction;
  if (started_) {
    SurfelRegistrationConfig registration = config_.registration;
    // The prior keeps the prediction's position and heading, but takes the tilt from the
    // odometry's own, which the accelerometer ties to gravity (see the config).
    registration.prior_mean = levelled(prediction, T_odom_sensor);
    double horizontal_m = config_.prediction_sigma_m;
    if (last_scan_T_odom_base_) {
      const Eigen::Matrix3d turn = (last_scan_T_odom_base_->inverse() * T_odom_base).linear();
      horizontal_m = std::hypot(
          horizontal_m, config_.turn_slip_m_per_rad * std::abs(std::atan2(turn(1, 0), turn(0, 0))));
    }
    registration.prior_information =
        pose_information(horizontal_m, config_.prediction_sigma_vertical_m,
                         config_.prediction_sigma_tilt_rad, config_.prediction_sigma_heading_rad);
    registration.prior_horizontal_cauchy = config_.prediction_slip_sigmas;
    const SurfelRegistrationResult r =
        register_scan(deskewed->beams, local_map_, prediction, registration);
    const Eigen::Isometry3d correction = prediction.inverse() * r.T_model_scene;
    if (r.surfels > 0) {
      const auto [horizontal_sigma, heading_sigma] =
          scene_fix(r.scene_information, r.T_model_scene.translation());
      stats_.scan_horizontal_sigma_m.push_back(horizontal_sigma);
      stats_.scan_heading_sigma_rad.push_back(heading_sigma);
    }
    if (r.surfels > 0 && r.matched >= config_.min_matched_fraction * r.surfels &&
        correction.translation().norm() <= config_.max_correction_m &&
        angle_of(correction) <= config_.max_correction_rad) {
      T_local_sensor = r.T_model_scene;
      ++stats_.registered;
      if (config_.ground_refinement) T_local_sensor = refined_on_ground(deskewed->beams, r);
    } else {
      ++stats_.rejected;
    }
  }
  T_local_odom_ = T_local_sensor * T_odom_sensor.inverse();

  std::vector<ScanBeam> beams = deskewed->beams;
  for (ScanBeam& b : beams) {
    b.origin = T_local_sensor * b.origin;
    b.point = T_local_sensor * b.point;
  }
  local_map_.recentre(T_local_sensor.translation());
  local_map_.insert_scan(beams);
  if (config_.ground_refinement) {
    ground_.recentre(T_local_sensor.translation().head<2>());
    ground_.insert(beams, mount_.range_sigma_m);
  }

  last_scan_T_odom_base_ = T_odom_base;
  const Eigen::Isometry3d T_local_base = T_local_odom_ * T_odom_base;
  if (!started_ || wants_key_view(T_local_base)) add_key_view(T_local_base);
  started_ = true;
  update_correction();
}

Eigen::Isometry3d SurfelSlam::refined_on_ground(const std::vector<ScanBeam>& beams,
                                                const SurfelRegistrationResult& registered) {
  Matrix6 covariance = 0.5 * (registered.covariance + registered.covariance.transpose());
  if (!positive_definite(covariance)) return registered.T_model_scene;
  Matrix6 information = covariance.inverse();
  information = 0.5 * (information + information.transpose());
  GroundRefinementConfig fit = config_.ground_fit;
  fit.range_sigma_m = mount_.range_sigma_m;
  const GroundRefinementResult g =
      refine_on_ground(beams, ground_, registered.T_model_scene, information, fit);
  const Eigen::Isometry3d correction = registered.T_model_scene.inverse() * g.T_local_sensor;
  if (g.points == 0 || correction.translation().norm() > config_.max_ground_correction_m ||
      angle_of(correction) > config_.max_ground_correction_rad)
    return registered.T_model_scene;
  ++stats_.ground_refined;
  return g.T_local_sensor;
}

std::optional<std::pair<Eigen::Isometry3d, Matrix6>> SurfelSlam::aligned_on_ground(
    const KeyView& key, const KeyView& old, const SurfelRegistrationResult& registered) {
  if (key.ground.empty() || old.ground.empty()) return std::nullopt;
  Matrix6 covariance = 0.5 * (registered.covariance + registered.covariance.transpose());
  if (!positive_definite(covariance)) return std::nullopt;
  Matrix6 information = covariance.inverse();
  information = 0.5 * (information + information.transpose());
  const GroundRefinementResult g = align_ground(key.ground, old.ground, registered.T_model_scene,
                                                information, config_.loop_ground);
  const Eigen::Isometry3d correction = registered.T_model_scene.inverse() * g.T_local_sensor;
  const Matrix6 result_information = 0.5 * (g.information + g.information.transpose());
  if (g.points < config_.min_loop_ground_planes ||
      correction.translation().norm() > config_.max_loop_ground_correction_m ||
      angle_of(correction) > config_.max_loop_ground_correction_rad ||
      !positive_definite(result_information))
    return std::nullopt;
  ++stats_.loop_ground_aligned;
  return std::make_pair(g.T_local_sensor, Matrix6(result_information.inverse()));
}

// A key view every key_pose_distance_m of travel, and sooner (after a metre) where the robot
// comes within edge_radius_m of an old view that no loop edge ties the latest key to yet:
// a loop that ends short of the next key pose would otherwise never close (the slam_loop
// world ended 4.1 m from its first key view, its last key view 3.3 m before the end).
bool SurfelSlam::wants_key_view(const Eigen::Isometry3d& T_local_base) const {
  const KeyView& last = keys_.back();
  const double since = (T_local_base.translation() - last.T_local_base.translation()).norm();
  if (since >= config_.key_pose_distance_m) return true;
  if (since < kMinLoopKeySpacingM || last.closed) return false;
  const Eigen::Vector3d p =
      (graph_.pose(last.node) * last.T_local_base.inverse() * T_local_base).translation();
  const double travelled = last.travelled_m + since;
  for (const KeyView& old : keys_)
    if (travelled - old.travelled_m >= config_.min_loop_travel_m &&
        (graph_.pose(old.node).translation() - p).norm() <= config_.edge_radius_m)
      return true;
  return false;
}

void SurfelSlam::add_key_view(const Eigen::Isometry3d& T_local_base) {
  // The graph's guess: the latest key pose's correction carried over.
  const Eigen::Isometry3d T_map_key =
      keys_.empty()
          ? T_local_base
          : graph_.pose(keys_.back().node) * keys_.back().T_local_base.inverse() * T_local_base;
  const double travelled =
      keys_.empty()
          ? 0.0
          : keys_.back().travelled_m +
                (T_local_base.translation() - keys_.back().T_local_base.translation()).norm();
  KeyView key{
      T_local_base, local_map_.statistics_copy(), {}, graph_.add_node(T_map_key), travelled};
  if (config_.ground_refinement)
    key.ground =
        GroundPatch(ground_, T_local_base.translation().head<2>(), config_.loop_ground_radius_m);
  // The previous key's view becomes the local map as it is now, in the same local frame: the
  // scans since fill it out. The first key's view was otherwise its one scan (122 surfels on
  // slam_loop, against 447 now), too thin for the loop back to it to register. So with its
  // ground.
  if (!keys_.empty()) keys_.back().view = key.view;
  if (!keys_.empty() && config_.ground_refinement) keys_.back().ground.update(ground_);
  ++stats_.key_poses;
  if (!keys_.empty()) {
    const KeyView& previous = keys_.back();
    PoseGraphEdge edge;
    edge.from = previous.node;
    edge.to = key.node;
    edge.T_from_to = previous.T_local_base.inverse() * key.T_local_base;
    const double n = std::sqrt(std::max(1, scans_since_key_));
    edge.information =
        pose_information(n * config_.prediction_sigma_m, config_.chain_sigma_vertical_m,
                         config_.chain_sigma_tilt_rad, n * config_.prediction_sigma_heading_rad);
    graph_.add_edge(edge);
    ++stats_.edges;
  }
  SurfelRegistrationConfig loop_registration = config_.registration;
  loop_registration.prior_information =
      pose_information(config_.edge_prior_sigma_m, config_.edge_prior_sigma_m,
                       config_.edge_prior_sigma_rad, config_.edge_prior_sigma_rad);
  bool closed = false;
  for (const KeyView& old : keys_) {
    if (travelled - old.travelled_m < config_.min_loop_travel_m) continue;
    const Eigen::Isometry3d T_old_key_graph = graph_.pose(old.node).inverse() * T_map_key;
    if (T_old_key_graph.translation().norm() > config_.edge_radius_m) continue;
    // Both views are in the local frame of their own time; the graph says how those differ.
    const Eigen::Isometry3d initial =
        old.T_local_base * T_old_key_graph * key.T_local_base.inverse();
    const SurfelRegistrationResult r =
        register_surfels(key.view, old.view, initial, loop_registration);
    const Eigen::Isometry3d correction = initial.inverse() * r.T_model_scene;
    PoseGraphEdge edge;
    edge.from = old.node;
    edge.to = key.node;
    edge.T_from_to = old.T_local_base.inverse() * r.T_model_scene * key.T_local_base;
    // The older view may hold fewer surfels: the fraction matched is of the smaller view.
    const std::size_t smaller = std::min<std::size_t>(r.surfels, old.view.all_surfels().size());
    const bool good = r.surfels > 0 && r.matched >= config_.min_loop_matched_fraction * smaller &&
                      correction.translation().norm() <= config_.max_edge_correction_m &&
                      angle_of(correction) <= config_.max_edge_correction_rad;
    if (good) {
      Matrix6 covariance = r.covariance;
      if (config_.ground_refinement) {
        const auto ground = aligned_on_ground(key, old, r);
        if (ground) {
          covariance = ground->second;
          edge.T_from_to = old.T_local_base.inverse() * ground->first * key.T_local_base;
        }
      }
      edge.information = edge_information(covariance, old.T_local_base.inverse(), edge.T_from_to);
    }
    if (!good || !positive_definite(edge.information)) {
      ++stats_.rejected_edges;
      continue;
    }
    graph_.add_edge(edge);
    ++stats_.edges;
    ++stats_.loop_edges;
    closed = true;
  }
  key.closed = closed;
  keys_.push_back(std::move(key));
  scans_since_key_ = 0;
  // Without a loop edge the new node sits where its chain edge puts it: nothing to optimize.
  if (closed) {
    graph_.optimize();
    ++stats_.optimizations;
  }
}

void SurfelSlam::update_correction() {
  // Gravity's up in the local frame, as the odometry tells it scan by scan, averaged over the
  // last kLevelScans: the local map keeps the tilt of its first scans (the odometry's tilt
  // filter is still settling when the rover sets off), and the map frame takes it out.
  constexpr double kLevelScans = 30.0;
  const Eigen::Vector3d up = T_local_odom_.linear() * Eigen::Vector3d::UnitZ();
  ++level_samples_;
  up_in_local_ += (up - up_in_local_) / std::min(static_cast<double>(level_samples_), kLevelScans);
  level_ = Eigen::Quaterniond::FromTwoVectors(up_in_local_, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d level(level_);
  const KeyView& key = keys_.back();
  T_map_odom_ = level * graph_.pose(key.node) * key.T_local_base.inverse() * T_local_odom_;
}

}  // namespace crossbench::mapping
