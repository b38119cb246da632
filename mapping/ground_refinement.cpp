#include "mapping/ground_refinement.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "mapping/surfel_registration.hpp"

namespace crossbench::mapping {

namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// One sample of a surface: a return (with its beam's direction, whose range noise moves
// it along the beam) or a kept plane's point (direction zero, its own scatter instead).
struct Sample {
  Eigen::Vector3d point;  // in the frame being placed
  Eigen::Vector3d direction;
  double variance;  // beyond the range noise
};

// Gauss-Newton of the samples' heights above `surface`'s planes (GroundGrid or GroundPatch,
// anything with plane_at), under the prior, over a left perturbation about the initial
// pose's translation.
template <typename Surface>
GroundRefinementResult refine(const std::vector<Sample>& samples, const Surface& surface,
                              const Eigen::Isometry3d& initial, const Matrix6& prior_information,
                              const GroundRefinementConfig& config) {
  GroundRefinementResult result;
  result.T_local_sensor = initial;
  result.information = prior_information;
  if (samples.empty()) return result;
  const Eigen::Vector3d s = initial.translation();
  const Matrix6 prior = information_about(prior_information, s);
  const double range_variance = config.range_sigma_m * config.range_sigma_m;
  const double floor_variance = config.floor_sigma_m * config.floor_sigma_m;
  const double cauchy = config.cauchy_sigmas * config.cauchy_sigmas;
  const double max_slope2 = config.max_slope * config.max_slope;
  const double max_variance = config.max_residual_sigma_m * config.max_residual_sigma_m;
  Eigen::Isometry3d T = initial;
  Vector6 total = Vector6::Zero();  // the perturbation from `initial`, to first order
  Matrix6 H = prior;
  for (int iteration = 0; iteration < config.max_iterations; ++iteration) {
    Matrix6 ground = Matrix6::Zero();
    Vector6 gradient = Vector6::Zero();
    int points = 0;
    for (const Sample& sample : samples) {
      const Eigen::Vector3d p = T * sample.point;
      GroundPlane plane;
      if (!surface.plane_at(p.x(), p.y(), plane)) continue;
      // Not ground: a wall's or a box's face, or a cell that mixes a top with a side.
      if (plane.slope.squaredNorm() > max_slope2 || plane.residual_variance > max_variance)
        continue;
      const double height = plane.height + plane.slope.dot(p.head<2>() - plane.centre);
      const double r = p.z() - height;
      const Eigen::Vector3d g(-plane.slope.x(), -plane.slope.y(), 1.0);
      // Range noise moves a return along its beam, and its height above the plane by g.u.
      const double along = g.dot(T.linear() * sample.direction);
      const double variance = range_variance * along * along + plane.residual_variance +
                              sample.variance + floor_variance;
      double w = 1.0 / variance;
      w /= 1.0 + r * r * w / cauchy;
      w *= config.information_scale;
      Vector6 J;
      J.head<3>() = g;
      J.tail<3>() = (p - s).cross(g);
      ground.noalias() += w * J * J.transpose();
      gradient.noalias() += w * r * J;
      ++points;
    }
    result.points = points;
    if (points == 0) break;
    H = ground + prior;
    const Vector6 step = -H.ldlt().solve(gradient + prior * total);
    if (!step.allFinite()) break;
    const Eigen::Vector3d w = step.tail<3>();
    const double angle = w.norm();
    const Eigen::Matrix3d R = angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                        : Eigen::Matrix3d::Identity();
    Eigen::Isometry3d perturbation = Eigen::Isometry3d::Identity();
    perturbation.linear() = R;
    perturbation.translation() = s + step.head<3>() - R * s;
    T = perturbation * T;
    total += step;
    if (step.head<3>().norm() < config.converged_m && angle < config.converged_rad) break;
  }
  result.T_local_sensor = T;
  // Back about the frame's origin, as the prior came.
  result.information = information_about(H, -s);
  return result;
}

}  // namespace

GroundRefinementResult refine_on_ground(const std::vector<ScanBeam>& beams, const GroundGrid& grid,
                                        const Eigen::Isometry3d& initial,
                                        const Matrix6& prior_information,
                                        const GroundRefinementConfig& config) {
  // The returns used and their beams' directions, once: only the pose changes between
  // iterations.
  const std::size_t stride =
      std::max<std::size_t>(1, beams.size() / std::max(1, config.max_points));
  std::vector<Sample> samples;
  samples.reserve(beams.size() / stride + 1);
  for (std::size_t k = 0; k < beams.size(); k += stride) {
    const ScanBeam& b = beams[k];
    if (b.point.norm() > config.max_range_m) continue;
    samples.push_back({b.point, (b.point - b.origin).normalized(), 0.0});
  }
  return refine(samples, grid, initial, prior_information, config);
}

GroundRefinementResult align_ground(const GroundPatch& scene, const GroundPatch& model,
                                    const Eigen::Isometry3d& initial_T_model_scene,
                                    const Matrix6& prior_information,
                                    const GroundRefinementConfig& config) {
  const double max_slope2 = config.max_slope * config.max_slope;
  const double max_variance = config.max_residual_sigma_m * config.max_residual_sigma_m;
  std::vector<Sample> samples;
  samples.reserve(scene.size());
  for (const GroundPlane& plane : scene.planes()) {
    if (plane.slope.squaredNorm() > max_slope2 || plane.residual_variance > max_variance) continue;
    samples.push_back({Eigen::Vector3d(plane.centre.x(), plane.centre.y(), plane.height),
                       Eigen::Vector3d::Zero(), plane.residual_variance});
  }
  return refine(samples, model, initial_T_model_scene, prior_information, config);
}

}  // namespace crossbench::mapping
