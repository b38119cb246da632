#include "mapping/pcl_registration.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <memory>

namespace crossbench::mapping {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr to_cloud(const std::vector<Eigen::Vector3d>& points) {
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points.size());
  for (const auto& p : points)
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
  return cloud;
}

}  // namespace

PclRegistrationResult pcl_register(PclMethod method, const std::vector<Eigen::Vector3d>& source,
                                   const std::vector<Eigen::Vector3d>& target,
                                   const Eigen::Matrix4d& initial,
                                   const PclRegistrationSettings& settings) {
  std::unique_ptr<pcl::Registration<pcl::PointXYZ, pcl::PointXYZ>> registration;
  switch (method) {
    case PclMethod::icp:
      registration = std::make_unique<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      break;
    case PclMethod::gicp:
      registration =
          std::make_unique<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>();
      break;
    case PclMethod::ndt: {
      auto ndt =
          std::make_unique<pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ>>();
      ndt->setResolution(static_cast<float>(settings.ndt_resolution_m));
      ndt->setStepSize(settings.ndt_step_m);
      registration = std::move(ndt);
      break;
    }
  }
  if (method != PclMethod::ndt)
    registration->setMaxCorrespondenceDistance(settings.max_correspondence_m);
  registration->setMaximumIterations(settings.max_iterations);
  registration->setTransformationEpsilon(settings.transformation_epsilon);
  registration->setInputSource(to_cloud(source));
  registration->setInputTarget(to_cloud(target));
  Cloud aligned;
  registration->align(aligned, initial.cast<float>());
  PclRegistrationResult result;
  result.T_target_source = registration->getFinalTransformation().cast<double>();
  result.converged = registration->hasConverged();
  result.fitness = registration->getFitnessScore();
  return result;
}

}  // namespace crossbench::mapping
