#pragma once
// A scan's pose refined on the fine ground grid (ground_grid.hpp): each return's height above
// the plane of the cell under it, weighted by its range noise along the plane's normal and by
// the plane's own scatter, under a Cauchy loss (what stands off the ground, a box's face or
// a person, is not a height), with a Gaussian prior in information form (the surfel
// registration's result and its information). Gauss-Newton over a left perturbation about
// the sensor. Where the ground slopes, each point's height tells the horizontal position
// along the slope; rough ground holds slopes every way.
#include <Eigen/Geometry>

#include <vector>

#include "mapping/ground_grid.hpp"
#include "mapping/ground_patch.hpp"
#include "mapping/surfel_map.hpp"

namespace crossbench::mapping {

struct GroundRefinementConfig {
  int max_iterations = 10;
  double converged_m = 1e-4;  // a step smaller than both ends it
  double converged_rad = 1e-5;
  double cauchy_sigmas = 3.0;   // the loss's scale, in a point's sigmas
  double floor_sigma_m = 0.01;  // the least sigma of a point's height
  double range_sigma_m = 0.03;  // the scanner's range noise, one sigma
  double max_range_m = 12.0;    // returns farther from the sensor are not used
  int max_points = 8000;        // the scan's returns are thinned to about this many
  // Planes that are not ground are left out: steeper than this (a wall's or a box's face) or
  // scattered more than this about their fit (a cell that mixes a top with a side). Without
  // them, the SLAM suite's walled worlds lost their track (narrow 1.1 -> 12.9 cm ATE, detour
  // 1.5 -> 10.7, dead_end 1.9 -> 13.3); with them those are back (1.2, 2.1, 3.3 cm).
  double max_slope = 0.6;
  double max_residual_sigma_m = 0.05;
  // What a point's weight is multiplied by. The points are not independent: every return on a
  // cell shares that cell's plane, fitted from a few earlier returns, and neighbouring planes
  // share points. Taken as independent (1.0), the ground outweighed the gyro's heading and
  // turned it by 0.7 deg in slam_loop's first scans (seed 1). slam_loop seeds 1-4, online /
  // smoothed ATE in cm, before the grid took the range noise out: 1.0: 10.2 / 6.2; 0.3:
  // 6.2 / 5.0; 0.1: 5.8 / 4.6; 0.03: 6.7 / 5.2; 0.01: 6.2 / 5.4 (without the refinement
  // 8.1 / 5.9). After it, smoothed: 0.1 seeds 1-16 5.7, seeds 17-32 5.8; 0.05 5.0 and 6.1.
  double information_scale = 0.1;
};

struct GroundRefinementResult {
  Eigen::Isometry3d T_local_sensor = Eigen::Isometry3d::Identity();
  int points = 0;  // on a plane at the end
  // The ground's information with the prior's, over a left perturbation of the result about
  // the frame's origin (as the prior).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
};

// `beams` in the sensor's frame; `prior_information` over a left perturbation of `initial`
// about the local frame's origin (as SurfelRegistrationResult's covariance is).
GroundRefinementResult refine_on_ground(const std::vector<ScanBeam>& beams, const GroundGrid& grid,
                                        const Eigen::Isometry3d& initial,
                                        const Eigen::Matrix<double, 6, 6>& prior_information,
                                        const GroundRefinementConfig& config = {});

// A key view's ground against an older one's: each of `scene`'s planes, at its cell's centre
// and height, as a point (its scatter its own variance) above `model`'s plane under it, from
// `initial_T_model_scene` under the prior (about the model frame's origin). The result's
// T_local_sensor is T_model_scene. Of the config, what is about returns (range noise, range,
// thinning) does not apply.
GroundRefinementResult align_ground(const GroundPatch& scene, const GroundPatch& model,
                                    const Eigen::Isometry3d& initial_T_model_scene,
                                    const Eigen::Matrix<double, 6, 6>& prior_information,
                                    const GroundRefinementConfig& config = {});

}  // namespace crossbench::mapping
