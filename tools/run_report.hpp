#pragma once
// The run report: report.html in the run directory, to open in a browser from file:// with
// no server. Beside it: report.js (the page's code), report_data.js (this run: summary,
// trajectories, plans, the map pictures' extent, the true terrain, the point-cloud map) and
// three.js with its orbit controls, copied from Debian's libjs-three.
#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

#include "mapping/point_map.hpp"
#include "navigation/cost_map.hpp"
#include "navigation/navigator.hpp"
#include "sim/heightfield.hpp"
#include "sim/simulator.hpp"
#include "sim/world.hpp"
#include "tools/map_pictures.hpp"
#include "tools/trajectory_eval.hpp"

namespace crossbench::tools {

struct ReportInputs {
  std::vector<sim::TrajectorySample> samples;  // the whole run, in order
  // The pose the autonomy drove on (trajectory_est.tum) where it is not the odometry's (with
  // localization.method: slam); empty otherwise. The page draws it beside the odometry.
  std::vector<StampedPose> estimate;
  std::vector<navigation::PlanRecord> plans;
  std::vector<Eigen::Vector2d> waypoints;
  const sim::Heightfield* terrain = nullptr;  // the world's true terrain
  const sim::World* world = nullptr;          // its objects, drawn in the 3D view
  std::vector<mapping::MapPoint> cloud;
  const navigation::CostMap* cost = nullptr;  // for the cost under the robot
  MapPictures pictures;
  bool partial = false;  // the run was interrupted
};

// Reads `dir/summary.json` (already written) and writes the page's files into `dir`; returns
// their names. Without three.js on this machine the page shows everything but the 3D view.
std::vector<std::string> write_report(const std::filesystem::path& dir, const ReportInputs& in);

}  // namespace crossbench::tools
