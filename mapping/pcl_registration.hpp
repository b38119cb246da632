#pragma once
// The Point Cloud Library's registration methods as baselines beside surfel registration:
// point-to-point ICP, generalized ICP and NDT, on plain Eigen points (PCL stays inside the
// .cpp: its registration headers cost 13 s and nearly 1 GB to compile).
#include <Eigen/Geometry>

#include <vector>

namespace crossbench::mapping {

enum class PclMethod { icp, gicp, ndt };

struct PclRegistrationSettings {
  double max_correspondence_m = 0.05;  // ICP and GICP
  int max_iterations = 50;
  double transformation_epsilon = 1e-8;
  double ndt_resolution_m = 1.0;  // NDT's voxel size
  double ndt_step_m = 0.1;        // NDT's More-Thuente line search step
};

struct PclRegistrationResult {
  Eigen::Matrix4d T_target_source = Eigen::Matrix4d::Identity();
  bool converged = false;
  double fitness = 0.0;  // PCL's fitness score: mean squared distance to the nearest target point
};

PclRegistrationResult pcl_register(PclMethod method, const std::vector<Eigen::Vector3d>& source,
                                   const std::vector<Eigen::Vector3d>& target,
                                   const Eigen::Matrix4d& initial,
                                   const PclRegistrationSettings& settings = {});

}  // namespace crossbench::mapping
