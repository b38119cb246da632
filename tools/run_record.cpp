#include "tools/run_record.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iomanip>
#include <sstream>
#include <utility>

#include "tools/provenance.hpp"

namespace crossbench::tools {

std::string tum_line(robot::TimeNs stamp, const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d p = T.translation();
  char line[256];
  // Fixed precision keeps the files byte-comparable between runs of one build.
  std::snprintf(line, sizeof line, "%.9f %.6f %.6f %.6f %.7f %.7f %.7f %.7f\n",
                robot::to_seconds(stamp), p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  return line;
}

TrajectoryRecorder::TrajectoryRecorder(const std::filesystem::path& dir)
    : gt_(dir / "trajectory_gt.tum"), odom_(dir / "odometry.tum") {
  if (!gt_ || !odom_) throw std::runtime_error("cannot write trajectories into " + dir.string());
  gt_ << "# ground truth of the base frame in the world: t x y z qx qy qz qw\n";
  odom_ << "# wheel odometry of the base frame (odometry frame = world at t = 0): t x y z qx qy qz "
           "qw\n";
}

void TrajectoryRecorder::on_sample(const sim::TrajectorySample& sample) {
  gt_ << tum_line(sample.stamp, sample.T_world_base);
  odom_ << tum_line(sample.stamp, sample.T_odom_base);
}

void TrajectoryRecorder::close() {
  gt_.close();
  odom_.close();
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void write_plans(const std::filesystem::path& dir,
                 const std::vector<navigation::PlanRecord>& plans) {
  std::ostringstream out;
  out << "time_s,plan,waypoint,x,y\n";
  char line[128];
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const auto& p = plans[i];
    if (p.path.empty()) {
      std::snprintf(line, sizeof line, "%.3f,%zu,%zu,,\n", robot::to_seconds(p.stamp), i,
                    p.waypoint);
      out << line;
    }
    for (const auto& q : p.path) {
      std::snprintf(line, sizeof line, "%.3f,%zu,%zu,%.3f,%.3f\n", robot::to_seconds(p.stamp), i,
                    p.waypoint, q.x(), q.y());
      out << line;
    }
  }
  write_text(dir / "plans.csv", out.str());
}

void write_summary(const std::filesystem::path& dir, const RunSummary& s) {
  using nlohmann::json;
  const Provenance p = provenance();
  const sim::RunMetrics& m = s.outcome.metrics;
  json j;
  j["scenario"] = s.scenario;
  j["seed"] = s.seed;
  j["result"] = s.result;
  j["reason"] = s.reason;
  j["autonomy"] = s.autonomy;
  j["sim_time_s"] = s.sim_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["real_time_factor"] = s.wall_time_s > 0.0 ? s.sim_time_s / s.wall_time_s : 0.0;
  j["threads"] = s.threads;
  j["metrics"] = {
      {"distance_m", m.distance_m},
      {"odometry_error_m", m.odometry_error_m},
      {"odometry_drift", m.odometry_drift},
      {"max_odometry_error_m", m.max_odometry_error_m},
      {"max_tilt_deg", m.max_tilt_rad * 180.0 / M_PI},
      {"mean_speed_mps", m.mean_speed_mps},
      {"final_goal_distance_m", m.final_goal_distance_m},
      {"waypoints_reached", s.outcome.waypoints_reached},
      {"laser_pulses", m.laser_pulses},
      {"laser_returns", m.laser_returns},
  };
  const auto localization = [](const RunSummary::Localization& l) {
    const auto stats = [](const ErrorStats& e) {
      return json{{"rmse", e.rmse}, {"mean", e.mean}, {"median", e.median}, {"std", e.std},
                  {"min", e.min},   {"max", e.max},   {"count", e.count}};
    };
    return json{{"estimate", l.estimate},
                {"ate_m", stats(l.ate.translation_m)},
                {"ate_align", "se3"},
                {"rpe_per_m",
                 {{"translation_m", stats(l.rpe.translation_m)},
                  {"rotation_deg", stats(l.rpe.rotation_deg)}}}};
  };
  if (s.localization) j["localization"] = localization(*s.localization);
  if (s.slam) {
    const auto& k = *s.slam;
    j["slam"] = {{"scans", k.scans},
                 {"registered", k.registered},
                 {"rejected", k.rejected},
                 {"key_poses", k.key_poses},
                 {"edges", k.edges},
                 {"loop_edges", k.loop_edges},
                 {"rejected_edges", k.rejected_edges},
                 {"ground_refined", k.ground_refined},
                 {"loop_ground_aligned", k.loop_ground_aligned},
                 {"optimizations", k.optimizations}};
    // What each scan's surfels fixed of its pose by themselves (SurfelSlamStats).
    const auto spread = [](std::vector<double> values, double scale) {
      for (double& v : values) v *= scale;
      const ErrorStats e = error_stats(std::move(values));
      return json{{"median", e.median}, {"mean", e.mean}, {"min", e.min}, {"max", e.max}};
    };
    j["slam"]["scan_fix"] = {{"registrations", k.scan_horizontal_sigma_m.size()},
                             {"weakest_horizontal_sigma_m", spread(k.scan_horizontal_sigma_m, 1.0)},
                             {"heading_sigma_deg", spread(k.scan_heading_sigma_rad, 180.0 / M_PI)}};
    if (s.slam_smoothed) j["slam"]["smoothed"] = localization(*s.slam_smoothed);
  }
  if (!s.health_events.empty()) {
    j["sensor_health"] = json::array();
    for (const auto& e : s.health_events) {
      const char* state = e.state == robot::SensorStatus::State::kOk         ? "ok"
                          : e.state == robot::SensorStatus::State::kDegraded ? "degraded"
                                                                             : "failed";
      j["sensor_health"].push_back({{"time_s", robot::to_seconds(e.stamp)},
                                    {"sensor", e.sensor},
                                    {"state", state},
                                    {"detail", e.detail}});
    }
  }
  if (!s.faults.empty()) {
    j["faults"] = json::array();
    for (const auto& f : s.faults) {
      json episodes = json::array();
      for (const auto& [b, e] : f.episodes_s)
        episodes.push_back({{"begin_s", b}, {"end_s", e ? json(*e) : json(nullptr)}});
      json record = {{"type", f.type},
                     {"sensor", f.sensor.empty() ? json("all") : json(f.sensor)},
                     {"severity", f.severity},
                     {"episodes", episodes},
                     {"detected_s", f.detected_s ? json(*f.detected_s) : json(nullptr)},
                     {"detection_latency_s",
                      f.detection_latency_s ? json(*f.detection_latency_s) : json(nullptr)},
                     {"reactions", f.reactions}};
      j["faults"].push_back(record);
    }
  }
  if (s.outcome.collided_object >= 0) j["metrics"]["collided_object"] = s.outcome.collided_object;
  if (!s.outcome.gave_up.empty()) j["gave_up"] = s.outcome.gave_up;
  if (s.map_metrics) {
    const MapMetrics& mm = *s.map_metrics;
    json confusion = json::object();
    const char* truth[] = {"traversable", "blocked"};
    const char* map[] = {"unknown", "traversable", "blocked"};
    for (int t = 0; t < 2; ++t) {
      for (int e = 0; e < 3; ++e) confusion[truth[t]][map[e]] = mm.crossability[t][e];
    }
    j["maps"] = {
        {"returns_mapped", s.map_returns},
        {"self_hits_filtered", s.map_self_hits},
        {"mixed_pixels_filtered", s.map_mixed_pixels},
        {"elevation_cells", mm.elevation_cells},
        {"elevation_rmse_m", mm.elevation_rmse_m},
        {"elevation_mean_abs_m", mm.elevation_mean_abs_m},
        {"elevation_mean_error_m", mm.elevation_mean_error_m},
        {"ground_cells", mm.ground_cells},
        {"ground_elevation_rmse_m", mm.ground_elevation_rmse_m},
        {"occupancy_precision", mm.occupancy_precision},
        {"occupancy_recall", mm.occupancy_recall},
        {"occupied_true_positive", mm.occupied_true_positive},
        {"occupied_false_positive", mm.occupied_false_positive},
        {"occupied_false_negative", mm.occupied_false_negative},
        {"free_true", mm.free_true},
        {"crossability_truth_vs_map", confusion},
        {"crossability_agreement", mm.crossability_agreement},
        {"known_area_m2", mm.known_area_m2},
        {"coverage_near_path", mm.coverage_near_path},
        {"coverage_radius_m", mm.coverage_radius_m},
        {"files", s.map_files},
        {"extent_m",
         {{"x", {s.map_extent_min.x(), s.map_extent_max.x()}},
          {"y", {s.map_extent_min.y(), s.map_extent_max.y()}}}},
        {"points", s.map_points},
    };
  }
  {
    // Wall-clock compute per simulated second, component by component (figures only).
    const auto& c = s.outcome.compute;
    const double per = s.sim_time_s > 0.0 ? 1e3 / s.sim_time_s : 0.0;
    j["compute_ms_per_sim_s"] = {
        {"physics", c.physics_s * per},
        {"laser", c.laser_s * per},
        {"localization", (c.localization_s + (s.slam ? s.slam->cpu_s : 0.0)) * per},
        {"autonomy", c.autonomy_s * per}};
    if (s.slam) j["compute_ms_per_sim_s"]["slam"] = s.slam->cpu_s * per;  // in both above
    if (s.planning) {  // the navigator's share of `autonomy`
      j["compute_ms_per_sim_s"]["maps"] = s.planning->maps_cpu_s * per;
      j["compute_ms_per_sim_s"]["planning"] = s.planning->planning_cpu_s * per;
      j["compute_ms_per_sim_s"]["control"] = s.planning->control_cpu_s * per;
    }
  }
  if (s.outcome.reason == sim::EndReason::kGoalReached)
    j["metrics"]["time_to_goal_s"] = s.sim_time_s;
  if (s.min_clearance_m) j["metrics"]["min_clearance_m"] = *s.min_clearance_m;
  if (s.optimal_path_m) {
    j["path"] = {{"driven_m", m.distance_m},
                 {"optimal_on_true_map_m", *s.optimal_path_m},
                 {"ratio", *s.optimal_path_m > 0 ? m.distance_m / *s.optimal_path_m : 0.0}};
  }
  if (s.planning) {
    const auto& p = *s.planning;
    j["planning"] = {
        {"plans", p.plans},
        {"kept_current_path", p.kept},
        {"failed_plans", p.failed_plans},
        {"heading_plans", p.heading_plans},
        {"pose_jumps", p.pose_jumps},
        {"mean_plan_ms", p.plans > 0 ? 1e3 * p.planning_cpu_s / p.plans : 0.0},
        {"last_planned_path_m", p.last_path_length_m},
    };
    json recoveries = json::array();
    for (const auto& r : s.recoveries) {
      recoveries.push_back({{"time_s", robot::to_seconds(r.stamp)},
                            {"at", {r.position.x(), r.position.y()}},
                            {"learned", r.learned}});
    }
    j["planning"]["recoveries"] = recoveries;
  }
  if (!s.expect.empty()) {
    json checks = json::array();
    for (const auto& c : s.expect) {
      checks.push_back(
          {{"name", c.name}, {"expected", c.expected}, {"actual", c.actual}, {"passed", c.passed}});
    }
    j["expect"] = {{"passed", all_passed(s.expect)}, {"checks", checks}};
  }
  if (!s.problems.empty()) {
    json problems = json::array();
    for (const auto& pr : s.problems) {
      problems.push_back({{"file", pr.file},
                          {"line", pr.line},
                          {"column", pr.column},
                          {"key", pr.key},
                          {"message", pr.message}});
    }
    j["problems"] = problems;
  }
  j["provenance"] = {{"version", p.version},   {"commit", p.commit}, {"build_type", p.build_type},
                     {"compiler", p.compiler}, {"flags", p.flags},   {"cpu", p.cpu}};
  // Written beside and renamed over, so a reader never sees half a summary.
  const auto tmp = dir / "summary.json.tmp";
  write_text(tmp, j.dump(2) + "\n");
  std::filesystem::rename(tmp, dir / "summary.json");
}

}  // namespace crossbench::tools
