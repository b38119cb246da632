#include "tools/trajectory_eval.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "robot/input_error.hpp"

namespace crossbench::tools {

namespace {

[[noreturn]] void fail(const std::filesystem::path& file, int line, const std::string& message) {
  throw robot::InputError(robot::InputProblem{file.string(), line, 0, "", message});
}

}  // namespace

std::vector<StampedPose> read_tum(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) fail(file, 0, "cannot open the trajectory file");
  std::vector<StampedPose> poses;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    const auto hash = text.find('#');
    if (hash != std::string::npos) text.resize(hash);
    std::istringstream fields(text);
    double v[8];
    int n = 0;
    while (n < 8 && fields >> v[n]) ++n;
    if (n == 0 && fields.eof()) continue;  // blank or comment
    std::string rest;
    if (n < 8 || (fields >> rest)) fail(file, line, "expected 8 numbers 't x y z qx qy qz qw'");
    for (double x : v)
      if (!std::isfinite(x)) fail(file, line, "a value is not a finite number");
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      fail(file, line, "the quaternion is not of unit length (" + std::to_string(q.norm()) + ")");
    if (!poses.empty() && v[0] <= poses.back().t) fail(file, line, "time stamps must increase");
    StampedPose p;
    p.t = v[0];
    p.T = Eigen::Translation3d(v[1], v[2], v[3]) * q.normalized();
    poses.push_back(p);
  }
  return poses;
}

std::vector<std::pair<std::size_t, std::size_t>> associate(const std::vector<StampedPose>& gt,
                                                           const std::vector<StampedPose>& est,
                                                           double max_dt) {
  // Candidates: each estimate with its two neighbouring gt stamps; the greedy pass over
  // candidates by |dt| then gives each pose at most one partner.
  struct Candidate {
    double dt;
    std::size_t g, e;
  };
  std::vector<Candidate> candidates;
  for (std::size_t e = 0; e < est.size(); ++e) {
    const auto it = std::lower_bound(gt.begin(), gt.end(), est[e].t,
                                     [](const StampedPose& p, double t) { return p.t < t; });
    const std::size_t hi = static_cast<std::size_t>(it - gt.begin());
    for (std::size_t g : {hi - 1, hi}) {
      if (g >= gt.size()) continue;  // hi - 1 wraps when hi is 0
      const double dt = std::abs(gt[g].t - est[e].t);
      if (dt <= max_dt) candidates.push_back({dt, g, e});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.dt < b.dt; });
  std::vector<bool> gt_used(gt.size(), false), est_used(est.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const auto& c : candidates) {
    if (gt_used[c.g] || est_used[c.e]) continue;
    gt_used[c.g] = est_used[c.e] = true;
    pairs.emplace_back(c.g, c.e);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

bool parse_alignment(const std::string& text, Alignment& out) {
  if (text == "none")
    out = Alignment::none;
  else if (text == "se3")
    out = Alignment::se3;
  else if (text == "sim3")
    out = Alignment::sim3;
  else
    return false;
  return true;
}

bool parse_delta_unit(const std::string& text, DeltaUnit& out) {
  if (text == "s")
    out = DeltaUnit::seconds;
  else if (text == "m")
    out = DeltaUnit::metres;
  else if (text == "frames")
    out = DeltaUnit::frames;
  else
    return false;
  return true;
}

ErrorStats error_stats(std::vector<double> errors) {
  ErrorStats s;
  s.count = errors.size();
  if (errors.empty()) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
  }
  const double n = static_cast<double>(errors.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  s.std = std::sqrt(std::max(0.0, sum_sq / n - s.mean * s.mean));
  std::sort(errors.begin(), errors.end());
  s.min = errors.front();
  s.max = errors.back();
  const std::size_t mid = errors.size() / 2;
  s.median = errors.size() % 2 ? errors[mid] : 0.5 * (errors[mid - 1] + errors[mid]);
  return s;
}

AteResult absolute_trajectory_error(const std::vector<StampedPose>& gt,
                                    const std::vector<StampedPose>& est, double max_dt,
                                    Alignment alignment) {
  const auto pairs = associate(gt, est, max_dt);
  if (pairs.empty()) throw std::invalid_argument("no poses associate within max_dt");
  Eigen::Matrix3Xd est_points(3, pairs.size()), gt_points(3, pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    gt_points.col(static_cast<Eigen::Index>(k)) = gt[pairs[k].first].T.translation();
    est_points.col(static_cast<Eigen::Index>(k)) = est[pairs[k].second].T.translation();
  }
  AteResult result;
  if (alignment != Alignment::none) {
    if (pairs.size() < 3)
      throw std::invalid_argument("alignment needs at least 3 associated poses");
    const Eigen::Matrix4d T = Eigen::umeyama(est_points, gt_points, alignment == Alignment::sim3);
    result.scale = T.block<3, 3>(0, 0).col(0).norm();
    result.T_gt_est.linear() = T.block<3, 3>(0, 0) / result.scale;
    result.T_gt_est.translation() = T.block<3, 1>(0, 3);
  }
  std::vector<double> errors(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    const Eigen::Vector3d aligned = result.scale * (result.T_gt_est.linear() * est_points.col(i)) +
                                    result.T_gt_est.translation();
    errors[k] = (gt_points.col(i) - aligned).norm();
  }
  result.translation_m = error_stats(std::move(errors));
  return result;
}

RpeResult relative_pose_error(const std::vector<StampedPose>& gt,
                              const std::vector<StampedPose>& est, double max_dt, double delta,
                              DeltaUnit unit) {
  if (!(delta > 0.0)) throw std::invalid_argument("delta must be positive");
  const auto pairs = associate(gt, est, max_dt);
  // The measure along which delta is counted, per associated pose.
  std::vector<double> along(pairs.size(), 0.0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (unit == DeltaUnit::seconds)
      along[k] = gt[pairs[k].first].t;
    else if (unit == DeltaUnit::frames)
      along[k] = static_cast<double>(k);
    else if (k > 0)
      along[k] =
          along[k - 1] +
          (gt[pairs[k].first].T.translation() - gt[pairs[k - 1].first].T.translation()).norm();
  }
  std::vector<double> translation, rotation;
  std::size_t j = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    j = std::max(j, i + 1);
    // A small tolerance so that frame stamps written with rounding still count as delta apart.
    while (j < pairs.size() && along[j] - along[i] < delta - 1e-9) ++j;
    if (j >= pairs.size()) break;
    const Eigen::Isometry3d d_gt = gt[pairs[i].first].T.inverse() * gt[pairs[j].first].T;
    const Eigen::Isometry3d d_est = est[pairs[i].second].T.inverse() * est[pairs[j].second].T;
    const Eigen::Isometry3d E = d_gt.inverse() * d_est;
    translation.push_back(E.translation().norm());
    rotation.push_back(Eigen::AngleAxisd(E.linear()).angle() * 180.0 / M_PI);
  }
  if (translation.empty())
    throw std::invalid_argument("no pose pair is delta apart: the trajectory is too short");
  return RpeResult{error_stats(std::move(translation)), error_stats(std::move(rotation))};
}

}  // namespace crossbench::tools
