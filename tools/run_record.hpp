#pragma once
// The files of a run directory: summary.json, scenario.resolved.yaml, trajectory_gt.tum and
// odometry.tum (trajectory_est.tum streams from tools/localized_autonomy.hpp). Trajectories stream
// to disk as the run goes, and the summary is written whatever ends the run, so an interrupted run
// still leaves a complete, marked record.
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "mapping/surfel_slam.hpp"
#include "navigation/navigator.hpp"
#include "robot/input_error.hpp"
#include "sim/simulator.hpp"
#include "tools/expectations.hpp"
#include "tools/fault_report.hpp"
#include "tools/map_truth.hpp"
#include "tools/trajectory_eval.hpp"

namespace crossbench::tools {

struct RunSummary {
  std::string scenario;
  std::uint64_t seed = 0;
  std::string result;  // success, failure or error
  std::string
      reason;  // goal_reached, time_limit, tip_over, collision, stuck, interrupted, invalid_input
  std::string autonomy;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  int threads = 1;
  sim::RunOutcome outcome;
  std::vector<robot::InputProblem> problems;  // for invalid_input
  // The maps, when the robot has a scanner.
  std::optional<MapMetrics> map_metrics;
  std::vector<std::string> map_files;
  Eigen::Vector2d map_extent_min = Eigen::Vector2d::Zero(),
                  map_extent_max = Eigen::Vector2d::Zero();
  std::size_t map_points = 0;  // voxels of map.pcd / map.ply
  std::uint64_t map_returns = 0;
  std::uint64_t map_self_hits = 0;
  std::uint64_t map_mixed_pixels = 0;
  std::vector<ExpectationCheck> expect;  // the scenario's expect block, checked
  // The navigator's planning, when it drove (wall-clock figures: reported, never used).
  std::optional<navigation::NavigatorStats> planning;
  // The cost-optimal path on the true map, when the robot drove its own way there.
  std::optional<double> optimal_path_m;
  std::optional<double> min_clearance_m;  // footprint to the nearest static obstacle
  // The autonomy's pose estimate against ground truth.
  struct Localization {
    std::string estimate;  // the TUM file in the run directory that was evaluated
    AteResult ate;         // se3 alignment
    RpeResult rpe;         // over 1 m of travel
  };
  std::optional<Localization> localization;
  std::optional<mapping::SurfelSlamStats> slam;        // with localization.method: slam
  std::optional<Localization> slam_smoothed;           // its path as the final graph has it
  std::vector<FaultRecord> faults;                     // the scenario's faults, what they did
  std::vector<navigation::HealthEvent> health_events;  // the navigator's view of its scanners
  std::vector<navigation::Recovery> recoveries;        // the navigator's, from being stuck
};

class TrajectoryRecorder : public sim::SimulatorObserver {
 public:
  explicit TrajectoryRecorder(const std::filesystem::path& dir);
  void on_sample(const sim::TrajectorySample& sample) override;
  void close();

 private:
  std::ofstream gt_;
  std::ofstream odom_;
};

// TUM format: "t x y z qx qy qz qw", seconds and metres.
std::string tum_line(robot::TimeNs stamp, const Eigen::Isometry3d& T);

void write_summary(const std::filesystem::path& dir, const RunSummary& summary);
// plans.csv: one row per path point of every plan, "time_s,plan,waypoint,x,y"; a plan that
// found no path is one row with empty x and y.
void write_plans(const std::filesystem::path& dir,
                 const std::vector<navigation::PlanRecord>& plans);
void write_text(const std::filesystem::path& file, const std::string& text);

}  // namespace crossbench::tools
