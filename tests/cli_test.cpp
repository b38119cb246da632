// `crossbench run` as a user runs it: exit codes, the run directory, determinism across
// thread counts, and a clean end on Ctrl-C.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "tests/test_support.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::test {
namespace {

namespace fs = std::filesystem;

const std::string kBinary = std::string(CROSSBENCH_BINARY_DIR) + "/bin/crossbench";
const std::string kWorld = source_dir() + "/worlds/default.yaml";

fs::path run_dir(const std::string& name) {
  const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "runs" / name;
  fs::remove_all(dir);
  return dir;
}

// Runs the CLI and returns its exit code.
int run(const std::vector<std::string>& args) {
  std::string command = kBinary;
  for (const auto& a : args) command += " '" + a + "'";
  command += " --quiet > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json summary(const fs::path& dir) {
  return nlohmann::json::parse(read(dir / "summary.json"));
}

// The expect: check of that name in a summary; null if it was not made.
nlohmann::json expect_check(const nlohmann::json& summary, const std::string& name) {
  for (const auto& c : summary["expect"]["checks"])
    if (c["name"] == name) return c;
  return nlohmann::json();
}

TEST(Cli, DefaultMissionSucceedsAndWritesTheRunDirectory) {
  const fs::path dir = run_dir("default");
  ASSERT_EQ(run({"run", kWorld, "--out", dir.string()}), 0);
  const auto s = summary(dir);
  EXPECT_EQ(s["result"], "success");
  EXPECT_EQ(s["reason"], "goal_reached");
  EXPECT_EQ(s["scenario"], "planetary");
  EXPECT_EQ(s["seed"], 1);
  for (const char* key :
       {"sim_time_s", "wall_time_s", "real_time_factor", "metrics", "provenance"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_TRUE(s["provenance"].contains("commit"));
  EXPECT_TRUE(s["provenance"].contains("cpu"));
  EXPECT_TRUE(fs::exists(dir / "scenario.resolved.yaml"));
  // TUM lines: t x y z qx qy qz qw, the first at t = 0.
  std::ifstream gt(dir / "trajectory_gt.tum");
  std::string line;
  std::getline(gt, line);  // comment
  std::getline(gt, line);
  double t, x, y, z, qx, qy, qz, qw;
  ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf %lf %lf %lf %lf %lf %lf", &t, &x, &y, &z, &qx, &qy,
                        &qz, &qw),
            8)
      << line;
  EXPECT_EQ(t, 0.0);
  EXPECT_NEAR(x, -8.0, 1e-6);  // the scenario's start
  EXPECT_NEAR(qx * qx + qy * qy + qz * qz + qw * qw, 1.0, 1e-5);
  EXPECT_FALSE(read(dir / "odometry.tum").empty());

  // The summary's localization accuracy is what `crossbench eval` computes from the files:
  // of trajectory_est.tum, the pose the autonomy used (here the odometry's).
  ASSERT_TRUE(s.contains("localization"));
  EXPECT_EQ(s["localization"]["estimate"], "trajectory_est.tum");
  const double ate = s["localization"]["ate_m"]["rmse"];
  EXPECT_GT(ate, 0.0);
  const std::string json_file = (dir / "ate.json").string();
  const std::string eval = kBinary + " eval ate --gt '" + (dir / "trajectory_gt.tum").string() +
                           "' --est '" + (dir / "trajectory_est.tum").string() + "' --json > '" +
                           json_file + "'";
  ASSERT_EQ(std::system(eval.c_str()), 0);
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(read(json_file))["translation"]["rmse"].get<double>(),
                   ate);
  const std::string bad = kBinary + " eval rpe --gt '" + (dir / "summary.json").string() +
                          "' --est '" + (dir / "odometry.tum").string() + "' 2> /dev/null";
  const int status = std::system(bad.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
}

// The maps of a run: every picture, the map_server pair, and metrics against the world's
// truth within what the UTM-30 (3 cm range noise) and wheel odometry allow on the straight
// go-to-goal drive. (The navigator's turns cost the odometry 13 cm of z over its 38 s, which
// the maps inherit, until the localization issue replaces odometry.)
TEST(Cli, DefaultMissionWritesItsMapsAndTheirMetrics) {
  const fs::path dir = run_dir("default_maps");
  ASSERT_EQ(run({"run", kWorld, "--out", dir.string(), "--set", "autonomy=go_to_goal"}), 0);
  const auto s = summary(dir);
  ASSERT_TRUE(s.contains("maps"));
  const auto& m = s["maps"];
  for (const auto& f : m["files"]) EXPECT_GT(fs::file_size(dir / f.get<std::string>()), 100u) << f;
  for (const char* png :
       {"occupancy.png", "elevation.png", "crossability.png", "elevation_3d.png"}) {
    EXPECT_EQ(read(dir / png).substr(1, 3), "PNG") << png;
  }
  // map_server: a P5 image and its YAML with the resolution and the lower-left origin.
  EXPECT_EQ(read(dir / "occupancy.pgm").substr(0, 2), "P5");
  const std::string yaml = read(dir / "occupancy.yaml");
  EXPECT_NE(yaml.find("image: occupancy.pgm"), std::string::npos);
  EXPECT_NE(yaml.find("resolution: 0.05"), std::string::npos);
  EXPECT_NE(yaml.find("origin: ["), std::string::npos);
  // The ground away from obstacles within a few centimetres: range noise 3 cm, fused.
  EXPECT_GT(m["ground_cells"].get<int>(), 20000);
  EXPECT_LT(m["ground_elevation_rmse_m"].get<double>(), 0.08);
  // Most of what the map decides about crossability agrees with the truth.
  EXPECT_GT(m["crossability_agreement"].get<double>(), 0.95);
  // The boulder and the lander leg are found.
  EXPECT_GT(m["occupancy_recall"].get<double>(), 0.5);
  EXPECT_GT(m["self_hits_filtered"].get<int>(), 1000);  // the scanner sees the rover itself
}

// The detour world: a wall across the straight line. The navigator maps it and drives round
// its end; the go-to-goal controller, blind to it, runs into it. So the maps and the planner
// are what make this mission succeed.
TEST(Cli, TheNavigatorDrivesRoundAWallThatStopsGoToGoal) {
  const std::string world = source_dir() + "/worlds/detour.yaml";
  const fs::path nav = run_dir("detour_navigator");
  EXPECT_EQ(run({"run", world, "--out", nav.string()}), 0);
  const auto s = summary(nav);
  EXPECT_EQ(s["reason"], "goal_reached");
  EXPECT_EQ(s["autonomy"], "navigator");
  // Round the wall's end (2 x hypot(6, 2.3) = 12.9 m at least), not through it (12 m).
  EXPECT_GT(s["metrics"]["distance_m"].get<double>(), 12.5);
  const fs::path blind = run_dir("detour_go_to_goal");
  EXPECT_EQ(run({"run", world, "--out", blind.string(), "--set", "autonomy=go_to_goal"}), 1);
  EXPECT_EQ(summary(blind)["reason"], "collision");
}

// A pen round the goal: open on the far side, the navigator replans round to the opening;
// closed, it gives up with the reason, before its time runs out.
TEST(Cli, TheNavigatorFindsTheWayIntoAnOpenPenAndGivesUpOnAClosedOne) {
  const fs::path open = run_dir("dead_end");
  EXPECT_EQ(run({"run", source_dir() + "/worlds/dead_end.yaml", "--out", open.string()}), 0);
  EXPECT_EQ(summary(open)["reason"], "goal_reached");
  const fs::path closed = run_dir("unreachable");
  EXPECT_EQ(run({"run", source_dir() + "/worlds/unreachable.yaml", "--out", closed.string()}), 1);
  const auto s = summary(closed);
  EXPECT_EQ(s["result"], "failure");
  EXPECT_EQ(s["reason"], "unreachable");
  EXPECT_TRUE(s.contains("gave_up"));
  EXPECT_LT(s["sim_time_s"].get<double>(), 120.0);
}

// A 25 cm kerb that the map takes for a step it may climb (step_up_m 0.5): the rover drives
// at it, its front wheels get onto it and it makes no progress. It must back off, learn and
// go round; with no recoveries allowed it must give up at the first stuck. The true pose
// stands in for localization: wheel odometry counts the wheels spinning on the kerb as
// travel (the recovery sees what the pose it is given shows).
TEST(Cli, ARoverStuckOnAKerbBacksOffAndGoesRoundOrGivesUpWithoutRecoveries) {
  const fs::path scenario = run_dir("kerb_scenario") / "kerb.yaml";
  fs::create_directories(scenario.parent_path());
  std::ofstream(scenario) << R"(name: kerb
seed: 1
autonomy: navigator
world:
  terrain:
    size_x_m: 20
    size_y_m: 20
    resolution_m: 0.05
    generators:
      - {type: flat}
      - {type: step, at_m: -0.3, height_m: 0.25, region: {x_m: [-0.3, 0.3], y_m: [-0.4, 0.4]}}
mapping:
  step_up_m: 0.5
sensors:
  - {preset: rotating_utm30, name: utm30}
robot:
  urdf: )" + source_dir() + R"(/robot/models/field_rover.urdf
  start: {x: -4, y: 0}
  odometry: {oracle_pose: true}
mission:
  goal: {x: 4, y: 0}
  time_limit_s: 90
)";
  const fs::path dir = run_dir("kerb");
  ASSERT_EQ(run({"run", scenario.string(), "--out", dir.string()}), 0);
  const auto s = summary(dir);
  EXPECT_EQ(s["reason"], "goal_reached");
  const auto& recoveries = s["planning"]["recoveries"];
  ASSERT_GE(recoveries.size(), 1u);
  // Stuck by the kerb's near edge (x = -0.3), not somewhere on the way.
  const double x = recoveries[0]["at"][0].get<double>();
  EXPECT_GT(x, -1.0);
  EXPECT_LT(x, 0.3);
  EXPECT_FALSE(recoveries[0]["learned"].get<std::string>().empty());

  const fs::path none = run_dir("kerb_no_recovery");
  ASSERT_EQ(
      run({"run", scenario.string(), "--out", none.string(), "--set", "planner.max_recoveries=0"}),
      1);
  const auto n = summary(none);
  EXPECT_EQ(n["reason"], "unreachable");
  EXPECT_NE(n["gave_up"].get<std::string>().find("stuck"), std::string::npos);
  EXPECT_TRUE(n["planning"]["recoveries"].empty());
}

TEST(Cli, APlannerIgnoringCrossabilityFailsTheStepWorld) {
  // The suite's step world passes with the navigator as it is; the same navigator told to
  // ignore crossability plans straight back up the 18 cm edge and ends against it.
  const std::string world = source_dir() + "/worlds/step.yaml";
  const fs::path good = run_dir("step_good"), blind = run_dir("step_blind");
  EXPECT_EQ(run({"run", world, "--out", good.string()}), 0);
  EXPECT_EQ(summary(good)["metrics"]["waypoints_reached"], 2);
  EXPECT_EQ(run({"run", world, "--out", blind.string(), "--set", "planner.crossability=false"}), 1);
  const auto s = summary(blind);
  EXPECT_NE(s["reason"], "goal_reached");
  EXPECT_EQ(s["metrics"]["waypoints_reached"], 1);  // down the step it went
  EXPECT_FALSE(s["expect"]["passed"].get<bool>());
}

TEST(Cli, BitStarDrivesRoundTheWallAndItsPlansDependOnTheSeedOnly) {
  // OMPL's BIT* on the navigator's cost map, its budget in iterations and its generator
  // seeded from the scenario: the same plans with one thread or two.
  const std::string world = source_dir() + "/worlds/detour.yaml";
  const fs::path a = run_dir("bit_a"), b = run_dir("bit_b");
  const std::vector<std::string> planner = {"--set", "planner.type=bit_star", "--set",
                                            "planner.iterations=1500"};
  std::vector<std::string> args_a = {"run", world, "--out", a.string(), "--threads", "1"};
  std::vector<std::string> args_b = {"run", world, "--out", b.string(), "--threads", "2"};
  args_a.insert(args_a.end(), planner.begin(), planner.end());
  args_b.insert(args_b.end(), planner.begin(), planner.end());
  EXPECT_EQ(run(args_a), 0);
  EXPECT_EQ(run(args_b), 0);
  EXPECT_TRUE(summary(a)["expect"]["passed"].get<bool>());
  EXPECT_EQ(read(a / "plans.csv"), read(b / "plans.csv"));
  EXPECT_EQ(read(a / "trajectory_gt.tum"), read(b / "trajectory_gt.tum"));
}

TEST(Cli, WithOmplTheNavigatorKeepsItsPathThroughTheNarrowPassage) {
  // Informed RRT*'s plans differ from one second to the next; when every plan replaced the
  // path, the rover swerved onto a new one at the gap's mouth and hit the wall's edge
  // (collision at 13.6 s). It now keeps its path unless the new one is clearly cheaper.
  const fs::path dir = run_dir("ompl_narrow");
  EXPECT_EQ(run({"run", source_dir() + "/worlds/narrow.yaml", "--out", dir.string(), "--set",
                 "planner.type=informed_rrt_star"}),
            0);
  const auto s = summary(dir);
  EXPECT_TRUE(s["expect"]["passed"].get<bool>()) << s["reason"];
  EXPECT_GT(s["planning"]["kept_current_path"].get<int>(), 0);
}

TEST(Cli, AnAteBoundIsJudgedOnThePoseTheRobotDroveOn) {
  // The flat world drives on its odometry, which ends a few millimetres off over 10 m: a
  // 5 cm bound holds, a 0.1 mm one does not, and the check quotes the summary's own ATE.
  const std::string world = source_dir() + "/worlds/flat.yaml";
  const fs::path loose = run_dir("ate_loose"), tight = run_dir("ate_tight");
  EXPECT_EQ(run({"run", world, "--out", loose.string(), "--set", "expect.max_ate_m=0.05"}), 0);
  EXPECT_EQ(run({"run", world, "--out", tight.string(), "--set", "expect.max_ate_m=0.0001"}), 0);
  const auto check = [](const nlohmann::json& s) { return expect_check(s, "max_ate_m"); };
  const auto a = summary(loose), b = summary(tight);
  const double ate = a["localization"]["ate_m"]["rmse"].get<double>();
  EXPECT_GT(ate, 0.0001);
  EXPECT_LT(ate, 0.05);
  EXPECT_TRUE(a["expect"]["passed"].get<bool>());
  EXPECT_TRUE(check(a)["passed"].get<bool>());
  EXPECT_FALSE(b["expect"]["passed"].get<bool>());
  EXPECT_FALSE(check(b)["passed"].get<bool>());
  char quoted[32];
  std::snprintf(quoted, sizeof quoted, "%.3g m", ate);
  EXPECT_EQ(check(b)["actual"], quoted);
}

TEST(Cli, ASmoothedAteBoundFailsWithoutSlam) {
  // The flat world drives on its odometry: there is no smoothed path to judge, however loose
  // the bound (the flagship's SLAM test below judges one).
  const fs::path dir = run_dir("smoothed_ate_no_slam");
  EXPECT_EQ(run({"run", source_dir() + "/worlds/flat.yaml", "--out", dir.string(), "--set",
                 "expect.max_smoothed_ate_m=10"}),
            0);
  const auto s = summary(dir);
  EXPECT_FALSE(s["expect"]["passed"].get<bool>());
  const auto c = expect_check(s, "max_smoothed_ate_m");
  ASSERT_FALSE(c.is_null());
  EXPECT_FALSE(c["passed"].get<bool>());
  EXPECT_EQ(c["actual"], "no smoothed path (not localized by SLAM)");
}

TEST(Cli, SameSeedGivesByteIdenticalTrajectoriesWithOneOrTwoThreads) {
  const fs::path a = run_dir("det_a"), b = run_dir("det_b"), c = run_dir("det_c");
  ASSERT_EQ(run({"run", kWorld, "--out", a.string(), "--threads", "1"}), 0);
  ASSERT_EQ(run({"run", kWorld, "--out", b.string(), "--threads", "2"}), 0);
  // Another seed only has to differ: 10 s of it are enough (and end as a time limit).
  ASSERT_EQ(run({"run", kWorld, "--out", c.string(), "--threads", "1", "--seed", "2", "--set",
                 "mission.time_limit_s=10"}),
            1);
  const std::string ta = read(a / "trajectory_gt.tum");
  EXPECT_GT(ta.size(), 1000u);
  EXPECT_EQ(ta, read(b / "trajectory_gt.tum"));
  EXPECT_EQ(read(a / "odometry.tum"), read(b / "odometry.tum"));
  EXPECT_EQ(read(a / "plans.csv"), read(b / "plans.csv"));  // every plan, point for point
  const auto sa = summary(a), sb = summary(b);
  EXPECT_EQ(sa["result"], sb["result"]);
  EXPECT_EQ(sa["reason"], sb["reason"]);
  EXPECT_EQ(sa["sim_time_s"], sb["sim_time_s"]);
  EXPECT_NE(ta.substr(0, 400), read(c / "trajectory_gt.tum").substr(0, 400));  // another terrain
}

// The flagship with the surfel SLAM as the navigator's localization: the mission still
// passes, byte-identical with one or two threads, and the estimate stays within a fifth of
// the goal's 0.5 m tolerance. (Measured: ATE 3.7 cm, the odometry's 2.7 in the same run;
// with registrations that slide, as without the prior on position and heading, 27 cm, and
// the mission times out.)
TEST(Cli, TheFlagshipWithSlamPassesDeterministicallyAndKeepsItsEstimateClose) {
  const fs::path a = run_dir("slam_a"), b = run_dir("slam_b");
  ASSERT_EQ(run({"run", kWorld, "--out", a.string(), "--threads", "1", "--set",
                 "localization.method=slam", "--set", "expect.max_smoothed_ate_m=0.1"}),
            0);
  ASSERT_EQ(run({"run", kWorld, "--out", b.string(), "--threads", "2", "--set",
                 "localization.method=slam"}),
            0);
  EXPECT_EQ(read(a / "trajectory_gt.tum"), read(b / "trajectory_gt.tum"));
  EXPECT_EQ(read(a / "trajectory_est.tum"), read(b / "trajectory_est.tum"));
  const auto s = summary(a);
  EXPECT_TRUE(s["expect"]["passed"].get<bool>());
  EXPECT_EQ(s["localization"]["estimate"], "trajectory_est.tum");
  EXPECT_LT(s["localization"]["ate_m"]["rmse"].get<double>(), 0.1);
  // One 3D scan per simulated second after the 3 s start delay, nearly all registered.
  const int scans = s["slam"]["scans"].get<int>();
  EXPECT_GE(scans, static_cast<int>(s["sim_time_s"].get<double>()) - 3 - 2);
  EXPECT_GE(s["slam"]["registered"].get<int>(), scans - 2);
  EXPECT_GE(s["slam"]["key_poses"].get<int>(), 5);  // 16 m at one per 2.5 m
  // The smoothed path is judged on its own ATE, quoted from the summary.
  const double smoothed = s["slam"]["smoothed"]["ate_m"]["rmse"].get<double>();
  EXPECT_LT(smoothed, 0.1);
  char quoted[32];
  std::snprintf(quoted, sizeof quoted, "%.3g m", smoothed);
  const auto c = expect_check(s, "max_smoothed_ate_m");
  ASSERT_FALSE(c.is_null());
  EXPECT_TRUE(c["passed"].get<bool>());
  EXPECT_EQ(c["actual"], quoted);
}

// The mission suite with the surfel SLAM as the localization: every shipped world that has a
// scanner (SLAM needs one) still meets its expect: block. Two runs at a time.
TEST(Cli, EveryWorldWithAScannerMeetsItsExpectationsWithSlam) {
  std::vector<fs::path> worlds;
  for (const auto& entry : fs::directory_iterator(source_dir() + "/worlds")) {
    if (entry.path().extension() != ".yaml") continue;
    if (tools::load_scenario(entry.path()).simulation.lasers.empty()) continue;
    worlds.push_back(entry.path());
  }
  std::sort(worlds.begin(), worlds.end());
  ASSERT_GE(worlds.size(), 15u);
  std::vector<int> codes(worlds.size(), -1);
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < worlds.size(); i = next++) {
      const fs::path dir = run_dir("slam_suite_" + worlds[i].stem().string());
      codes[i] = run(
          {"run", worlds[i].string(), "--out", dir.string(), "--set", "localization.method=slam"});
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "runs" /
                         ("slam_suite_" + worlds[i].stem().string());
    ASSERT_TRUE(fs::exists(dir / "summary.json")) << worlds[i] << " exit " << codes[i];
    const auto s = summary(dir);
    EXPECT_TRUE(s["expect"]["passed"].get<bool>()) << worlds[i].filename();
    EXPECT_TRUE(s.contains("slam")) << worlds[i].filename();
    // Without a loop edge the optimized graph is the chain as built: the smoothed path is
    // the online one but for its level, one in hindsight rather than each time's. The two
    // differ by the level's changes over the run (22 mm of ATE on fast, for the better, at
    // the commit that made it so); the hindsight one may be worse by no more than 5 mm (it
    // was by 0.1 and 0.5 mm on fault_breakdown and fault_fog).
    if (s["slam"]["loop_edges"] == 0 && s["slam"].contains("smoothed")) {
      EXPECT_LE(s["slam"]["smoothed"]["ate_m"]["rmse"].get<double>(),
                s["localization"]["ate_m"]["rmse"].get<double>() + 0.005)
          << worlds[i].filename();
    }
  }
}

// A 24 m square of waypoints on rough ground with SLAM: back at its start the rover's key
// view is registered to the first one, a loop edge. (With the first key view its one scan,
// or the matched fraction counted of the larger view, no loop closed.) Whether the path
// the optimized graph gives (trajectory_slam.tum) is closer to the truth than the online one
// depends on how the drift built up: printed, not asserted (on this world 7.4 against 7.2 cm;
// on slam_loop 6.6-8.4 against 11 cm).
TEST(Cli, ASlamLoopClosesOnItsFirstKeyView) {
  const fs::path dir = run_dir("slam_square");
  fs::create_directories(dir);
  const fs::path file = dir.parent_path() / "slam_square.yaml";
  std::ofstream(file)
      << "name: slam_square\n"
         "autonomy: navigator\n"
         "world:\n"
         "  terrain:\n"
         "    size_x_m: 24\n"
         "    size_y_m: 24\n"
         "    clear_zones: [{x: -4, y: -4, radius_m: 1.5}]\n"
         "    generators:\n"
         "      - {type: fractal, rms_height_m: 0.06, hurst: 0.8, min_wavelength_m: 0.4,\n"
         "         max_wavelength_m: 16}\n"
         "      - {type: rocks, count: 40, min_radius_m: 0.08, max_radius_m: 0.25}\n"
         "  objects:\n"
         "    - {name: boulder, shape: box, size_m: [1.2, 0.9, 0.8], pose: {x: 0, y: 0, yaw_deg: "
         "20}}\n"
         "robot:\n"
         "  urdf: " +
             rover_urdf() +
             "\n"
             "  start: {x: -4, y: -4}\n"
             "sensors:\n"
             "  - {preset: rotating_utm30, name: utm30}\n"
             "localization: {method: slam}\n"
             "mission:\n"
             "  waypoints: [{x: 4, y: -4}, {x: 4, y: 4}, {x: -4, y: 4}, {x: -4, y: -4}]\n"
             "  time_limit_s: 150\n";
  ASSERT_EQ(run({"run", file.string(), "--out", dir.string()}), 0);
  const auto s = summary(dir);
  EXPECT_GE(s["slam"]["loop_edges"].get<int>(), 1);
  ASSERT_TRUE(fs::exists(dir / "trajectory_slam.tum"));
  const double online = s["localization"]["ate_m"]["rmse"].get<double>();
  const double smoothed = s["slam"]["smoothed"]["ate_m"]["rmse"].get<double>();
  std::printf("ATE online %.3f m, smoothed %.3f m\n", online, smoothed);
  EXPECT_EQ(s["result"], "success");
}

TEST(Cli, TimeLimitIsAFailureWithExitCodeOne) {
  const fs::path dir = run_dir("time_limit");
  EXPECT_EQ(run({"run", kWorld, "--out", dir.string(), "--set", "mission.time_limit_s=3"}), 1);
  const auto s = summary(dir);
  EXPECT_EQ(s["result"], "failure");
  EXPECT_EQ(s["reason"], "time_limit");
  EXPECT_NEAR(s["sim_time_s"].get<double>(), 3.0, 0.01);
}

TEST(Cli, InvalidInputIsAnErrorWithExitCodeTwoAndASummary) {
  const fs::path dir = run_dir("invalid");
  EXPECT_EQ(run({"run", kWorld, "--out", dir.string(), "--set", "mission.tolerance_m=-1"}), 2);
  const auto s = summary(dir);
  EXPECT_EQ(s["result"], "error");
  EXPECT_EQ(s["reason"], "invalid_input");
  ASSERT_EQ(s["problems"].size(), 1u);
  EXPECT_EQ(s["problems"][0]["key"], "mission.tolerance_m");
  EXPECT_EQ(run({"run", "/nonexistent.yaml", "--out", run_dir("missing").string()}), 2);
  EXPECT_EQ(run({"run"}), 2);
  EXPECT_EQ(run({"frobnicate"}), 2);
  EXPECT_EQ(run({"run", kWorld, "--threads", "zero"}), 2);
}

TEST(Cli, HelpAfterACommandPrintsTheUsageAndRunsNothing) {
  const fs::path dir = run_dir("help");
  EXPECT_EQ(run({"run", kWorld, "--out", dir.string(), "--help"}), 0);
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(run({"sweep", "-h"}), 0);
  EXPECT_EQ(run({"--help"}), 0);
}

TEST(Cli, ScanWritesTheReturnsAndTheTrueHitsAsPly) {
  const fs::path dir = run_dir("scan");
  ASSERT_EQ(run({"scan", kWorld, "--out", dir.string()}), 0);
  for (const char* name : {"utm30.ply", "utm30_truth.ply"}) {
    const std::string ply = read(dir / name);
    const auto count_at = ply.find("element vertex ");
    ASSERT_NE(count_at, std::string::npos);
    const std::size_t vertices = std::stoul(ply.substr(count_at + 15));
    const std::size_t body = ply.size() - (ply.find("end_header\n") + 11);
    EXPECT_EQ(body, vertices * (3 * 4 + 8 + 4 + 1)) << name;  // x y z, time, intensity, status
    // One scan of the UTM is 43,240 pulses; the lower half of the fan sees the ground.
    EXPECT_GT(vertices, 10000u) << name;
    EXPECT_LT(vertices, 43240u) << name;
  }
  EXPECT_EQ(
      run({"scan", source_dir() + "/worlds/flat.yaml", "--out", run_dir("scan_none").string()}), 2);
}

TEST(Cli, InterruptEndsTheRunCleanlyWithItsFilesWritten) {
  const fs::path dir = run_dir("interrupted");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // A crawl that would take hours: only the interrupt can end it.
    execl(kBinary.c_str(), kBinary.c_str(), "run", kWorld.c_str(), "--out", dir.c_str(), "--quiet",
          "--set", "controller.max_speed_mps=0.001", "--set", "verdicts.stuck_time_s=100000",
          "--set", "mission.time_limit_s=100000", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run is under way (its trajectory file has data), at most 60 s.
  for (int i = 0; i < 600 && !(fs::exists(dir / "trajectory_gt.tum") &&
                               fs::file_size(dir / "trajectory_gt.tum") > 0);
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const auto s = summary(dir);
  EXPECT_EQ(s["result"], "error");
  EXPECT_EQ(s["reason"], "interrupted");
  // Every line complete: the file ends with a newline and each line has 8 fields.
  const std::string gt = read(dir / "trajectory_gt.tum");
  ASSERT_FALSE(gt.empty());
  EXPECT_EQ(gt.back(), '\n');
  std::istringstream lines(gt);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    int n = 0;
    std::string f;
    while (fields >> f) ++n;
    ASSERT_EQ(n, 8) << line;
  }
}

TEST(Cli, ABlindedRoverStopsWithinItsStoppingDistanceAndEndsStoppedSafely) {
  const fs::path dir = run_dir("fault_breakdown");
  ASSERT_EQ(run({"run", source_dir() + "/worlds/fault_breakdown.yaml", "--out", dir.string()}), 1);
  const auto s = summary(dir);
  EXPECT_EQ(s["reason"], "stopped_safely");
  ASSERT_EQ(s["faults"].size(), 1u);
  const auto& f = s["faults"][0];
  EXPECT_EQ(f["type"], "breakdown");
  // Six slice periods of the UTM-30 (150 ms) and one autonomy tick (50 ms).
  EXPECT_LE(f["detection_latency_s"].get<double>(), 0.2 + 1e-9);
  // From the breakdown (7 s) to rest: 0.2 s blind at 1 m/s and the braking distance.
  std::ifstream gt(dir / "trajectory_gt.tum");
  std::string line;
  double x_fault = 0, x_rest = 0, t, x;
  while (std::getline(gt, line)) {
    if (line[0] == '#' || std::sscanf(line.c_str(), "%lf %lf", &t, &x) != 2) continue;
    if (std::abs(t - 7.0) < 1e-6) x_fault = x;
    x_rest = x;
  }
  EXPECT_GT(x_fault, 0.0);  // inside the corridor
  EXPECT_LT(x_rest - x_fault, 0.4);
  EXPECT_FALSE(s["metrics"].contains("collided_object"));
}

TEST(Cli, ALinkLossSweepReachesTheGoalUpToAnIntermediateSeverityButNotAtFull) {
  const fs::path dir = run_dir("sweep_link_loss");
  const std::string command = kBinary + " sweep '" + source_dir() +
                              "/worlds/fault_lossy_link.yaml' --param 'faults[0].severity=0:1:0.5'"
                              " --seeds 1 -j 2 --out '" +
                              dir.string() + "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream csv(dir / "success_rate.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "param,value,runs,successes,success_rate");
  std::vector<double> rates;
  while (std::getline(csv, line)) rates.push_back(std::stod(line.substr(line.rfind(',') + 1)));
  EXPECT_EQ(rates, (std::vector<double>{1.0, 1.0, 0.0}));
  EXPECT_GT(fs::file_size(dir / "success_rate.png"), 1000u);
  // The full-severity run stopped for its scanner, it did not time out or crash.
  EXPECT_EQ(summary(dir / "v2_s1")["reason"], "stopped_safely");
}

// RMS distance to the true wall faces (y = +-1.5) of the point-cloud map's wall voxels.
double wall_rms(const fs::path& pcd) {
  const std::string text = read(pcd);
  const std::string marker = "DATA binary\n";
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) return -1.0;
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = at + marker.size(); i + 16 <= text.size(); i += 16) {
    float p[3];
    std::memcpy(p, text.data() + i, sizeof p);
    if (std::abs(p[1]) < 1.2 || std::abs(p[1]) > 1.8 || p[2] < 0.3 || std::abs(p[0]) > 9) continue;
    const double e = std::abs(p[1]) - 1.5;
    sum += e * e;
    ++n;
  }
  return n > 1000 ? std::sqrt(sum / n) : -1.0;
}

TEST(Cli, TheMountCalibrationMergesTheDoubledWalls) {
  // The scenario's characteristic is 0.57 sin phi - 0.34 cos phi + 0.23 sin 2phi deg.
  const std::string world = source_dir() + "/worlds/fault_mount_characteristic.yaml";
  const fs::path dir = run_dir("mount_calibration");
  fs::create_directories(dir);
  const fs::path calibration = dir / "utm30_calibration.yaml";
  ASSERT_EQ(run({"calibrate", world, "--out", calibration.string()}), 0);
  const YAML::Node c = YAML::LoadFile(calibration.string());
  const double a1 = c["characteristic_deg"][0].as<double>(),
               b1 = c["characteristic_deg"][1].as<double>();
  const double sa1 = c["sigma_deg"][0].as<double>(), sb1 = c["sigma_deg"][1].as<double>();
  std::printf("a1 %.4f +- %.4f deg (0.57), b1 %.4f +- %.4f deg (-0.34)\n", a1, sa1, b1, sb1);
  EXPECT_NEAR(a1, 0.57, 4 * sa1);
  EXPECT_NEAR(b1, -0.34, 4 * sb1);
  EXPECT_LT(sa1, 0.05);
  EXPECT_LT(sb1, 0.05);

  // The maps are built on the true pose (the ablation flag), so that what blurs the walls is
  // the sensor alone: on odometry the drift differs from seed to seed by more than the
  // characteristic does (measured over seeds 1-6: 18-29 mm fault-free). A perfect
  // calibration takes out the odd harmonics and leaves the even one, which no self-
  // calibration can see; a run with only that one is the floor. Errors add in squares, so
  // the calibration must take out at least three quarters of the excess over the floor.
  // Seeds 1-6 took out 87-100 % (20.5-21.1 mm raw, 17.6-18.5 calibrated, 17.8-18.2 floor).
  const auto map_of = [&](const std::string& name, std::vector<std::string> extra) {
    const fs::path out = run_dir(name);
    std::vector<std::string> args{"run",        world,   "--out",
                                  out.string(), "--set", "robot.odometry.oracle_pose=true"};
    args.insert(args.end(), extra.begin(), extra.end());
    EXPECT_EQ(run(args), 0) << name;
    return wall_rms(out / "map.pcd");
  };
  const double before = map_of("mount_raw", {});
  const double after =
      map_of("mount_corrected", {"--set", "sensors[0].calibration=" + calibration.string()});
  const double floor =
      map_of("mount_even_only", {"--set", "faults[0].characteristic_deg=[0, 0, 0.23, 0]"});
  std::printf(
      "walls in the point-cloud map: %.1f mm rms, %.1f mm calibrated, %.1f mm with the "
      "even harmonic alone\n",
      1e3 * before, 1e3 * after, 1e3 * floor);
  ASSERT_GT(before, 0.0);
  ASSERT_GT(after, 0.0);
  ASSERT_GT(floor, 0.0);
  EXPECT_GT(before, 1.05 * floor);  // the odd harmonics double the walls visibly
  EXPECT_LT(after * after - floor * floor, 0.25 * (before * before - floor * floor));
}

}  // namespace
}  // namespace crossbench::test
