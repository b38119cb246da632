#pragma once
// Surfel registration as in the mapping paper: the scene (a new scan's own multiresolution
// map) is aligned to the model (the local map). Every scene surfel is softly assigned to the
// model surfels in the 3x3x3 neighbourhood of its transformed mean, at its own level, by a
// Gaussian mixture with a uniform outlier component (each surfel's Gaussian shaped as a plane,
// as generalized ICP does); the pose maximizing that likelihood is
// found by expectation-maximization whose M-step is a Levenberg-Marquardt step on SE(3).
// Levels run coarse to fine, so that the basin of convergence is that of the coarsest cells.
#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "mapping/surfel_map.hpp"

namespace crossbench::mapping {

struct SurfelRegistrationConfig {
  int max_iterations_per_level = 30;  // E-steps per level
  double outlier_probability = 0.1;   // prior of a scene surfel matching nothing
  // The least thickness of a surfel as a fraction of its cell, so that a perfectly flat
  // surfel keeps an invertible Gaussian; 0.02 of a 0.5 m cell is 1 cm.
  double covariance_floor = 0.02;
  double converged_translation_m = 1e-5;  // a step smaller than both ends a level
  double converged_rotation_rad = 1e-5;
  bool coarse_to_fine = true;  // false: all levels from the start
  // A Gaussian prior on the pose, centred on the initial one: its information over a left
  // perturbation (translation, rotation) in the model's frame; zero for none (the mapping
  // paper's registration). On open ground the surfels are mostly level planes, which leave
  // the horizontal position and the heading to a few rocks: without the odometry's word on
  // those, a scan slid by metres and tens of degrees along that near-null space.
  Eigen::Matrix<double, 6, 6> prior_information = Eigen::Matrix<double, 6, 6>::Zero();
  // Where the prior is centred, when not on the initial pose.
  std::optional<Eigen::Isometry3d> prior_mean;
  // The prior holds T_model_scene * prior_scene_offset: the pose of a frame rigidly tied to
  // the scene's, for a scene given in a frame other than the one the prior speaks of.
  Eigen::Isometry3d prior_scene_offset = Eigen::Isometry3d::Identity();
  // Above 0, the prior's horizontal part (x and y) is a Cauchy term of this scale, in its own
  // sigmas, rather than a Gaussian: where the scan's surfels fix the position and disagree with
  // the prior by several sigmas, they win (odometry whose wheels slipped); where they leave it
  // free, the prior holds it as before. 0: Gaussian.
  double prior_horizontal_cauchy = 0.0;
};

struct SurfelRegistrationResult {
  Eigen::Isometry3d T_model_scene = Eigen::Isometry3d::Identity();
  // Of the pose, in a left perturbation (translation, rotation), from the inverse Hessian of
  // the last assignment's objective.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  // The same assignment's information from the surfels alone, without the prior: what the
  // scene fixes of the pose as the fit weighs it against the prior. Each plane's Gaussian is
  // spread in-plane by a few cells, not infinitely, so even a level floor counts as fixing
  // the horizontal position a little (0.18 m on tests/slam_test's).
  Eigen::Matrix<double, 6, 6> scene_information = Eigen::Matrix<double, 6, 6>::Zero();
  int iterations = 0;
  int matched = 0;  // scene surfels with a model surfel in their neighbourhood, at the end
  int surfels = 0;  // scene surfels used at the end
  bool converged = false;
};

// An information over a left perturbation (translation, rotation) about one point, carried
// to the same perturbation about the point `shift` away: the rotation is the same, the
// translation becomes that of the new point.
Eigen::Matrix<double, 6, 6> information_about(const Eigen::Matrix<double, 6, 6>& information,
                                              const Eigen::Vector3d& shift);

SurfelRegistrationResult register_surfels(const SurfelMap& scene, const SurfelMap& model,
                                          const Eigen::Isometry3d& initial_T_model_scene,
                                          const SurfelRegistrationConfig& config = {});

// One scan registered to a map: `beams` in the sensor's frame, `predicted_T_map_sensor` the
// starting pose; the result's T_model_scene is the sensor's pose in the map. The scan becomes
// its own surfel map (statistics only, the map's configuration) in a frame turned as the
// map's and offset from it by whole cells of every level, so that at the prediction its cells
// are the map's: built in its sensor's frame, a cell's surfel is another piece of curved or
// rough ground than the map's cell there, and noise-free scans of the rubble world registered
// from their true poses 11-114 mm and up to 1.5 m off, towards where the map had been
// scanned from (tests/surfel_test). A prior in `config` speaks of the sensor's pose.
SurfelRegistrationResult register_scan(const std::vector<ScanBeam>& beams, const SurfelMap& map,
                                       const Eigen::Isometry3d& predicted_T_map_sensor,
                                       const SurfelRegistrationConfig& config = {});

}  // namespace crossbench::mapping
