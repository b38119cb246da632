#include "tools/run_command.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>

#include "navigation/navigator.hpp"
#include "robot/input_error.hpp"
#include "sim/world.hpp"
#include "tools/go_to_goal.hpp"
#include "tools/localized_autonomy.hpp"
#include "tools/map_pictures.hpp"
#include "tools/map_truth.hpp"
#include "tools/mapped_autonomy.hpp"
#include "tools/navigator_setup.hpp"
#include "tools/optimal_path.hpp"
#include "tools/point_cloud_file.hpp"
#include "tools/progress.hpp"
#include "tools/run_record.hpp"
#include "tools/run_report.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::tools {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_interrupted{false};

extern "C" void on_interrupt(int) { g_interrupted.store(true); }

fs::path default_run_dir(const fs::path& scenario) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return fs::path("runs") / (scenario.stem().string() + "-" + stamp);
}

class ProgressObserver : public sim::SimulatorObserver {
 public:
  ProgressObserver(TrajectoryRecorder& recorder, Progress* progress)
      : recorder_(recorder), progress_(progress) {}
  void on_sample(const sim::TrajectorySample& sample) override {
    recorder_.on_sample(sample);
    if (progress_ != nullptr) progress_->update(sample.stamp);
    path_.push_back(sample.T_odom_base.translation().head<2>());
    true_path_.push_back(sample.T_world_base.translation().head<2>());
    samples_.push_back(sample);
  }
  // Where the robot believed it went, in the frame of its maps.
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  // Where it really went, in the world frame.
  const std::vector<Eigen::Vector2d>& true_path() const { return true_path_; }
  const std::vector<sim::TrajectorySample>& samples() const { return samples_; }

 private:
  std::vector<Eigen::Vector2d> path_;
  std::vector<Eigen::Vector2d> true_path_;
  std::vector<sim::TrajectorySample> samples_;
  TrajectoryRecorder& recorder_;
  Progress* progress_;
};

int report_invalid(const fs::path& dir, const RunOptions& options, const robot::InputError& error) {
  std::fprintf(stderr, "crossbench: invalid input:\n");
  for (const auto& p : error.problems()) std::fprintf(stderr, "  %s\n", p.to_string().c_str());
  RunSummary summary;
  summary.scenario = options.scenario.string();
  summary.seed = options.seed.value_or(0);
  summary.result = "error";
  summary.reason = "invalid_input";
  summary.problems = error.problems();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!ec) write_summary(dir, summary);
  return 2;
}

// ATE and RPE of one of the run's estimate files against trajectory_gt.tum; none for a run
// too short to have pose pairs 1 m apart.
std::optional<RunSummary::Localization> evaluate_localization(const fs::path& dir,
                                                              const std::string& estimate) {
  const auto gt = read_tum(dir / "trajectory_gt.tum");
  const auto est = read_tum(dir / estimate);
  try {
    return RunSummary::Localization{estimate,
                                    absolute_trajectory_error(gt, est, 0.02, Alignment::se3),
                                    relative_pose_error(gt, est, 0.02, 1.0, DeltaUnit::metres)};
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  } catch (const robot::InputError& e) {
    std::fprintf(stderr, "crossbench: no localization figures: %s\n", e.what());
    return std::nullopt;
  }
}

}  // namespace

int run_command(const RunOptions& options) {
  const fs::path dir = options.out.value_or(default_run_dir(options.scenario));
  std::vector<std::string> overrides = options.overrides;
  if (options.seed) overrides.push_back("seed=" + std::to_string(*options.seed));

  // From here on Ctrl-C only raises a flag: whatever the run is doing, it ends with its
  // record written.
  g_interrupted.store(false);
  const auto previous_int = std::signal(SIGINT, on_interrupt);
  const auto previous_term = std::signal(SIGTERM, on_interrupt);
  struct RestoreSignals {
    void (*int_handler)(int);
    void (*term_handler)(int);
    ~RestoreSignals() {
      std::signal(SIGINT, int_handler);
      std::signal(SIGTERM, term_handler);
    }
  } restore{previous_int, previous_term};

  Scenario scenario;
  std::optional<sim::World> world;
  try {
    scenario = load_scenario(options.scenario, overrides);
    world.emplace(sim::World::build(scenario.world, scenario.seed));
  } catch (const robot::InputError& e) {
    return report_invalid(dir, options, e);
  }
  for (const auto& w : scenario.robot.warnings)
    std::fprintf(stderr, "crossbench: warning: %s\n", w.c_str());

  fs::create_directories(dir);
  write_text(dir / "scenario.resolved.yaml", scenario.resolved_yaml);
  scenario.simulation.threads = options.threads;

  sim::Simulator simulator(*world, scenario.robot, scenario.simulation);
  GoToGoal controller(scenario.controller);
  std::optional<mapping::MapBuilder> maps;
  std::optional<MappedAutonomy> mapped;
  std::optional<navigation::Navigator> navigator;
  if (!scenario.simulation.lasers.empty()) {
    maps.emplace(scenario.mapping, scenario.robot, sensor_mounts(scenario),
                 scenario.simulation.start_xy_yaw.head<2>());
    if (scenario.autonomy == "navigator") {
      navigator.emplace(navigator_config(scenario, *world), *maps);
    } else {
      mapped.emplace(controller, *maps);
    }
  }
  robot::Autonomy& stack = navigator ? static_cast<robot::Autonomy&>(*navigator)
                           : mapped  ? static_cast<robot::Autonomy&>(*mapped)
                                     : controller;
  std::optional<mapping::SurfelSlam> slam;
  if (scenario.localization == "slam") {
    mapping::SurfelSlamConfig config = scenario.slam;
    config.scan_period_s =
        robot::to_seconds(scenario.simulation.lasers.front().pattern->scan_period());
    slam.emplace(config, scenario.robot, sensor_mounts(scenario).front());
  }
  LocalizedAutonomy autonomy(stack, slam ? &*slam : nullptr, dir / "trajectory_est.tum");
  TrajectoryRecorder recorder(dir);
  Progress progress(scenario.simulation.mission.time_limit_s, stderr);
  ProgressObserver observer(recorder, options.quiet ? nullptr : &progress);

  const auto start = std::chrono::steady_clock::now();
  const sim::RunOutcome outcome = simulator.run(autonomy, &observer, &g_interrupted);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  recorder.close();
  autonomy.close();
  if (!options.quiet) progress.finish(outcome.sim_time);

  RunSummary summary;
  summary.scenario = scenario.name;
  summary.seed = scenario.seed;
  summary.reason = sim::to_string(outcome.reason);
  summary.result = outcome.reason == sim::EndReason::kInterrupted ? "error"
                   : sim::is_success(outcome.reason)              ? "success"
                                                                  : "failure";
  summary.autonomy = autonomy.name();
  summary.sim_time_s = robot::to_seconds(outcome.sim_time);
  summary.wall_time_s = wall_s;
  summary.threads = options.threads;
  summary.outcome = outcome;
  if (navigator) {
    summary.planning = navigator->stats();
    summary.health_events = navigator->health_events();
    summary.recoveries = navigator->recoveries();
    write_plans(dir, navigator->plans());
  }
  if (simulator.faults())  // the plain controllers watch nothing: no detections
    summary.faults = fault_records(*simulator.faults(), summary.health_events, summary.sim_time_s);
  summary.min_clearance_m =
      min_clearance(*world, observer.true_path(), inscribed_radius(scenario.robot),
                    scenario.mapping.occupancy.obstacle_min_height_m);
  if (navigator || scenario.expect.max_path_ratio) {
    navigation::CostMapConfig cost;
    cost.inflation_radius_m = inflation_radius(scenario.robot);
    summary.optimal_path_m =
        optimal_path_length(*world, scenario.simulation.start_xy_yaw.head<2>(),
                            scenario.simulation.mission.waypoints, scenario.mapping.limits, cost);
  }
  summary.localization = evaluate_localization(dir, "trajectory_est.tum");
  if (slam) {
    summary.slam = slam->stats();
    {
      std::ofstream smoothed(dir / "trajectory_slam.tum");
      for (const mapping::StampedPose& p : slam->smoothed_trajectory())
        smoothed << tum_line(p.stamp, p.T_map_base);
    }
    summary.slam_smoothed = evaluate_localization(dir, "trajectory_slam.tum");
  }
  std::optional<double> ate_m, smoothed_ate_m;
  if (summary.localization) ate_m = summary.localization->ate.translation_m.rmse;
  if (summary.slam_smoothed) smoothed_ate_m = summary.slam_smoothed->ate.translation_m.rmse;
  summary.expect =
      check_expectations(scenario.expect, summary.result, outcome, summary.optimal_path_m,
                         summary.faults, ate_m, smoothed_ate_m);
  write_summary(dir, summary);  // first without the maps: an error below still leaves a record
  ReportInputs report;
  std::optional<navigation::CostMap> cost_map;
  if (maps) {
    maps->update_composites();
    summary.map_metrics = map_metrics(*maps, *world, observer.path());
    navigation::CostMapConfig cost = scenario.navigator.cost;
    cost.inflation_radius_m = inflation_radius(scenario.robot);
    cost_map.emplace(composite_cost_map(*maps, scenario.navigator.grid, cost));
    report.pictures = write_map_pictures(dir, *maps, observer.path(), *cost_map);
    summary.map_files = report.pictures.files;
    summary.map_extent_min = report.pictures.min;
    summary.map_extent_max = report.pictures.max;
    if (const mapping::PointMap* points = maps->point_map()) {
      report.cloud = points->points();
      write_map_pcd(dir / "map.pcd", report.cloud);
      write_map_ply(dir / "map.ply", report.cloud);
      summary.map_files.insert(summary.map_files.end(), {"map.pcd", "map.ply"});
      summary.map_points = report.cloud.size();
    }
    summary.map_returns = maps->projection_stats().returns;
    summary.map_self_hits = maps->projection_stats().self_hits;
    summary.map_mixed_pixels = maps->projection_stats().mixed_pixels;
    write_summary(dir, summary);
  }
  report.samples = observer.samples();
  if (slam) report.estimate = read_tum(dir / "trajectory_est.tum");
  if (navigator) report.plans = navigator->plans();
  report.waypoints = scenario.simulation.mission.waypoints;
  report.terrain = &world->terrain();
  report.world = &*world;
  report.cost = cost_map ? &*cost_map : nullptr;
  report.partial = outcome.reason == sim::EndReason::kInterrupted;
  write_report(dir, report);

  std::printf("%s: %s (%s) after %.1f s simulated in %.2f s wall (%.0fx real time)\n",
              scenario.name.c_str(), summary.result.c_str(), summary.reason.c_str(),
              summary.sim_time_s, wall_s, wall_s > 0 ? summary.sim_time_s / wall_s : 0.0);
  for (const auto& c : summary.expect) {
    if (!c.passed) {
      std::printf("expect %s: %s, got %s\n", c.name.c_str(), c.expected.c_str(), c.actual.c_str());
    }
  }
  std::printf("expectations: %s\n", all_passed(summary.expect) ? "met" : "MISSED");
  std::printf("results: %s\n", fs::absolute(dir).lexically_normal().string().c_str());
  if (summary.result == "success") return 0;
  return summary.result == "failure" ? 1 : 2;
}

}  // namespace crossbench::tools
