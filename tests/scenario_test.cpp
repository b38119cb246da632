// The scenario reader: every problem of a file at once with its line, column and key, and
// command-line overrides with the one path syntax.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "robot/input_error.hpp"
#include "sim/world.hpp"
#include "tests/test_support.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::test {
namespace {

namespace fs = std::filesystem;

fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "scenarios";
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string robot_line() { return "robot:\n  urdf: " + rover_urdf() + "\n"; }

std::vector<robot::InputProblem> problems_of(const fs::path& file,
                                             const std::vector<std::string>& sets = {}) {
  try {
    tools::load_scenario(file, sets);
  } catch (const robot::InputError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "no error for " << file;
  return {};
}

const robot::InputProblem* find(const std::vector<robot::InputProblem>& problems,
                                const std::string& key) {
  for (const auto& p : problems) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

TEST(Scenario, ValidFileLoadsWithDefaults) {
  const auto file = write_scenario("ok.yaml", robot_line() + "mission:\n  goal: {x: 3, y: 1}\n");
  const tools::Scenario s = tools::load_scenario(file);
  EXPECT_EQ(s.name, "ok");
  EXPECT_EQ(s.seed, 1u);
  ASSERT_EQ(s.simulation.mission.waypoints.size(), 1u);
  EXPECT_EQ(s.simulation.mission.waypoints[0], Eigen::Vector2d(3, 1));
  EXPECT_EQ(s.robot.wheels.size(), 4u);
  // The resolved copy holds the defaults that were used.
  EXPECT_NE(s.resolved_yaml.find("time_limit_s: 120"), std::string::npos) << s.resolved_yaml;
  EXPECT_NE(s.resolved_yaml.find("physics_rate_hz: 160"), std::string::npos);
  EXPECT_NE(s.resolved_yaml.find("solver_iterations: 20"), std::string::npos);
}

TEST(Scenario, ReportsEveryProblemOfAFileWithItsLineAndColumn) {
  const auto file = write_scenario("bad.yaml",
                                   robot_line() +                  // lines 1-2
                                       "mission:\n"                // 3
                                       "  goal: {x: 3, y: 1}\n"    // 4
                                       "  time_limit_s: -5\n"      // 5: out of range
                                       "  tolerence_m: 0.5\n"      // 6: unknown key (typo)
                                       "world:\n"                  // 7
                                       "  terrain:\n"              // 8
                                       "    resolution_m: fine\n"  // 9: wrong type
                                       "    material: mud\n"       // 10: unknown material
                                       "    generators:\n"         // 11
                                       "      - {type: lava}\n");  // 12: unknown generator
  const auto problems = problems_of(file);
  EXPECT_EQ(problems.size(), 5u);
  const auto* range = find(problems, "mission.time_limit_s");
  ASSERT_NE(range, nullptr);
  EXPECT_EQ(range->line, 5);
  EXPECT_EQ(range->column, 17);
  EXPECT_NE(range->message.find("between"), std::string::npos) << range->message;
  const auto* unknown = find(problems, "mission.tolerence_m");
  ASSERT_NE(unknown, nullptr);
  EXPECT_EQ(unknown->line, 6);
  EXPECT_EQ(unknown->column, 3);
  EXPECT_NE(unknown->message.find("tolerance_m"), std::string::npos)
      << "should list the known keys";
  const auto* type = find(problems, "world.terrain.resolution_m");
  ASSERT_NE(type, nullptr);
  EXPECT_EQ(type->line, 9);
  EXPECT_NE(type->message.find("expected a number"), std::string::npos);
  const auto* material = find(problems, "world.terrain.material");
  ASSERT_NE(material, nullptr);
  EXPECT_EQ(material->line, 10);
  const auto* generator = find(problems, "world.terrain.generators[0].type");
  ASSERT_NE(generator, nullptr);
  EXPECT_EQ(generator->line, 12);
  for (const auto& p : problems) EXPECT_EQ(p.file, file.string());
}

TEST(Scenario, TheMissionsAreaIsTheTerrainUnlessGivenAndHoldsItsWaypoints) {
  const std::string terrain = "world:\n  terrain: {size_x_m: 20, size_y_m: 10}\n";
  const tools::Scenario s = tools::load_scenario(write_scenario(
      "area_default.yaml", robot_line() + terrain + "mission:\n  goal: {x: 3, y: 1}\n"));
  ASSERT_TRUE(s.simulation.mission.area);
  EXPECT_EQ(s.simulation.mission.area->min, Eigen::Vector2d(-10, -5));
  EXPECT_EQ(s.simulation.mission.area->max, Eigen::Vector2d(10, 5));
  EXPECT_NE(s.resolved_yaml.find("x_m: [-10, 10]"), std::string::npos) << s.resolved_yaml;
  const auto outside = problems_of(
      write_scenario("area_outside.yaml", robot_line() + terrain +  // lines 1-4
                                              "mission:\n"          // 5
                                              "  waypoints: [{x: 3, y: 1}, {x: 9, y: 1}]\n"
                                              "  area: {x_m: [0, 8], y_m: [-2, 2]}\n"));
  ASSERT_EQ(outside.size(), 1u);
  EXPECT_EQ(outside[0].key, "mission.waypoints");
  EXPECT_EQ(outside[0].line, 6);
  EXPECT_NE(outside[0].message.find("(9, 1) lies outside the mission's area, x in [0, 8]"),
            std::string::npos)
      << outside[0].message;
  const auto reversed = problems_of(write_scenario(
      "area_reversed.yaml",
      robot_line() + terrain + "mission:\n  goal: {x: 3, y: 1}\n  area: {x_m: [8, 0]}\n"));
  ASSERT_NE(find(reversed, "mission.area.x_m"), nullptr);
}

TEST(Scenario, FaultProblemsAreReportedWithTheirLines) {
  const auto file =
      write_scenario("faults.yaml",
                     robot_line() +                                    // 1-2
                         "mission:\n  goal: {x: 3, y: 1}\n"            // 3-4
                         "sensors:\n  - {preset: rotating_utm30}\n"    // 5-6
                         "faults:\n"                                   // 7
                         "  - {type: blackout}\n"                      // 8
                         "  - {type: link_loss, severity: 2}\n"        // 9
                         "  - {type: breakdown, sensor: lidar}\n"      // 10
                         "  - {type: latency, at_s: 5, until_s: 4}\n"  // 11
                         "  - {type: motor_stall, rate_hz: 1}\n"       // 12
                         "  - {type: gyro_bias, bias_radps: 0.1}\n"    // 13: fine
                         "  - {type: wheel_slip, at_s: 3}\n"           // 14: fine
                         "  - {type: angle_characteristic, characteristic_deg: [1, 2]}\n"  // 15
                         "  - {type: motor_stall, motor: nod}\n");  // 16: the fan has no nod
  const auto problems = problems_of(file);
  const auto line_of = [&](const std::string& key) {
    const auto* p = find(problems, key);
    return p ? p->line : -1;
  };
  EXPECT_EQ(line_of("faults[0].type"), 8);
  EXPECT_EQ(line_of("faults[1].severity"), 9);
  EXPECT_EQ(line_of("faults[2].sensor"), 10);
  EXPECT_EQ(line_of("faults[3].until_s"), 11);
  EXPECT_EQ(line_of("faults[4].rate_hz"), 12);
  EXPECT_EQ(line_of("faults[7].characteristic_deg"), 15);
  EXPECT_EQ(line_of("faults[8].type"), 16);
  EXPECT_EQ(problems.size(), 7u);
}

TEST(Scenario, YamlSyntaxErrorNamesTheLine) {
  const auto file = write_scenario("syntax.yaml", "mission:\n  goal: {x: 3, y: 1\nseed: 2\n");
  const auto problems = problems_of(file);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_GE(problems[0].line, 2);
  EXPECT_NE(problems[0].message.find("not valid YAML"), std::string::npos);
}

TEST(Scenario, MissingGoalUrdfAndLaserLinkAreReported) {
  const auto file = write_scenario("no_goal.yaml", "robot:\n  urdf: missing.urdf\nmission: {}\n");
  const auto problems = problems_of(file);
  EXPECT_NE(find(problems, "robot.urdf"), nullptr);
  EXPECT_NE(find(problems, "mission.goal"), nullptr);
  const auto file2 = write_scenario(
      "laser.yaml", robot_line() + "  laser_mount: no_such_link\nmission: {goal: {x: 1, y: 0}}\n");
  const auto problems2 = problems_of(file2);
  const auto* laser = find(problems2, "robot.laser_mount");
  ASSERT_NE(laser, nullptr);
  EXPECT_EQ(laser->line, 3);
}

TEST(Scenario, AMountCalibrationIsReadAndItsProblemsNamed) {
  const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "scenarios";
  fs::create_directories(dir);
  std::ofstream(dir / "good_calibration.yaml")
      << "sensor: utm30\ncharacteristic_deg: [0.5, -0.25, 0, 0]\n";
  std::ofstream(dir / "short_calibration.yaml") << "sensor: other\ncharacteristic_deg: [0.5]\n";
  const auto good = tools::load_scenario(write_scenario(
      "calibrated.yaml", robot_line() +
                             "sensors: [{preset: rotating_utm30, name: utm30, calibration: "
                             "good_calibration.yaml}]\nmission: {goal: {x: 1, y: 0}}\n"));
  ASSERT_EQ(good.sensor_geometry.size(), 1u);
  ASSERT_TRUE(good.sensor_geometry[0].calibration);
  EXPECT_NEAR((*good.sensor_geometry[0].calibration)[1], -0.25 * M_PI / 180.0, 1e-12);
  EXPECT_TRUE(good.sensor_geometry[0].rotating_mount);

  const auto problems = problems_of(write_scenario(
      "miscalibrated.yaml",
      robot_line() +    // 1-2
          "sensors:\n"  // 3
          "  - {preset: rotating_utm30, name: utm30, calibration: short_calibration.yaml}\n"
          "  - {preset: helpmate_spiral, name: spiral, calibration: short_calibration.yaml}\n"
          "  - {preset: rotating_utm30, name: third, calibration: nowhere.yaml}\n"  // 6
          "mission: {goal: {x: 1, y: 0}}\n"));
  const auto in_file = [&](const std::string& key) {
    for (const auto& p : problems)
      if (p.key == key && p.file.find("short_calibration.yaml") != std::string::npos) return &p;
    return static_cast<const robot::InputProblem*>(nullptr);
  };
  ASSERT_NE(in_file("sensor"), nullptr) << "names another sensor";
  EXPECT_EQ(in_file("sensor")->line, 1);
  ASSERT_NE(in_file("characteristic_deg"), nullptr);
  EXPECT_EQ(in_file("characteristic_deg")->line, 2);
  const auto* spiral = find(problems, "sensors[1].calibration");
  ASSERT_NE(spiral, nullptr) << "the spiral has no rotating mount";
  EXPECT_EQ(spiral->line, 5);
  const auto* missing = find(problems, "sensors[2].calibration");
  ASSERT_NE(missing, nullptr);
  EXPECT_EQ(missing->line, 6);
}

TEST(Scenario, BrokenUrdfIsReportedWithTheScenario) {
  const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "scenarios";
  fs::create_directories(dir);
  std::ofstream(dir / "broken.urdf") << "<robot name='r'><link name='base'>";
  const auto file = write_scenario("broken_robot.yaml",
                                   "robot: {urdf: broken.urdf}\nmission: {goal: {x: 1, y: 0}}\n");
  const auto problems = problems_of(file);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].file.find("broken.urdf"), std::string::npos);
  EXPECT_NE(problems[0].message.find("broken_robot.yaml"), std::string::npos);
}

TEST(Scenario, OverridesUseDotsAndIndices) {
  const auto file =
      write_scenario("objects.yaml", robot_line() +
                                         "mission: {goal: {x: 3, y: 1}}\n"
                                         "world:\n"
                                         "  objects:\n"
                                         "    - {shape: box, pose: {x: 1, y: 1}}\n"
                                         "    - {shape: box, pose: {x: 2, y: 2}}\n"
                                         "    - {shape: cylinder, pose: {x: 3, y: 3}}\n");
  const tools::Scenario s =
      tools::load_scenario(file, {"seed=7", "mission.time_limit_s=60", "world.objects[2].pose.x=4",
                                  "robot.urdf=" + rover_urdf(), "mission.goal={x: -2, y: 5}"});
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.simulation.seed, 7u);
  EXPECT_EQ(s.simulation.mission.time_limit_s, 60.0);
  ASSERT_EQ(s.world.objects.size(), 3u);
  EXPECT_EQ(s.world.objects[2].position.x(), 4.0);
  EXPECT_EQ(s.world.objects[1].position.x(), 2.0);
  EXPECT_EQ(s.simulation.mission.waypoints[0], Eigen::Vector2d(-2, 5));
  EXPECT_NE(s.resolved_yaml.find("seed: 7"), std::string::npos);
}

TEST(Scenario, BadOverridesNameTheSet) {
  const auto file = write_scenario(
      "ok2.yaml",
      robot_line() + "mission: {goal: {x: 3, y: 1}}\nworld: {objects: [{shape: box}]}\n");
  const auto problems = problems_of(file, {"world.objects[5].pose.x=1", "mission.time_limit_s=soon",
                                           "seed", "world.objects.0.pose.x=2", "robot.urdf.x=1"});
  ASSERT_EQ(problems.size(), 5u);
  for (const auto& p : problems) EXPECT_EQ(p.file.rfind("--set", 0), 0u) << p.to_string();
  EXPECT_NE(find(problems, "world.objects[5].pose.x")->message.find("past the end"),
            std::string::npos);
  EXPECT_NE(find(problems, "mission.time_limit_s")->message.find("expected a number"),
            std::string::npos);
  // A list item written with a dot: the message says how to write it.
  EXPECT_NE(find(problems, "world.objects.0.pose.x")->message.find("world.objects[0]"),
            std::string::npos)
      << find(problems, "world.objects.0.pose.x")->message;
  EXPECT_NE(find(problems, "robot.urdf.x")->message.find("robot.urdf is a single value"),
            std::string::npos);
}

TEST(Scenario, MeshObjectsAndHeightmapsAreFoundRelativeToTheFile) {
  const std::string mesh = source_dir() + "/tests/data/meshes/tetra.obj";
  const auto ok =
      write_scenario("mesh.yaml", robot_line() +
                                      "mission: {goal: {x: 3, y: 1}}\n"
                                      "world:\n"
                                      "  objects:\n"
                                      "    - {shape: mesh, file: " +
                                      mesh + ", scale: [2, 2, 2], pose: {x: 4, y: 0}}\n");
  const tools::Scenario s = tools::load_scenario(ok);
  const sim::World world = sim::World::build(s.world, s.seed);
  EXPECT_EQ(world.static_mesh().triangles.size(), world.terrain_triangle_count() + 4);

  const auto bad = write_scenario("missing_files.yaml",
                                  robot_line() +
                                      "mission: {goal: {x: 3, y: 1}}\n"
                                      "world:\n"
                                      "  terrain:\n"
                                      "    generators: [{type: heightmap, file: nowhere.png}]\n"
                                      "  objects:\n"
                                      "    - {shape: mesh, file: nothing.stl}\n");
  const auto problems = problems_of(bad);
  const auto* heightmap = find(problems, "world.terrain.generators[0].file");
  ASSERT_NE(heightmap, nullptr);
  EXPECT_EQ(heightmap->line, 6);
  const auto* object = find(problems, "world.objects[0].file");
  ASSERT_NE(object, nullptr);
  EXPECT_EQ(object->line, 8);
}

// A run's scenario.resolved.yaml lies in the run's folder, not beside the scenario: its
// files must still be found from there, and resolving it again changes nothing.
TEST(Scenario, TheResolvedCopyRunsFromAnotherFolder) {
  const fs::path folder = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "scenarios";
  const fs::path source = fs::relative(source_dir(), folder);  // relative paths only
  const auto original = write_scenario(
      "relative_files.yaml",
      "robot:\n  urdf: " + (source / "robot/models/field_rover.urdf").string() + "\n" +
          "mission: {goal: {x: 3, y: 1}}\n"
          "world:\n"
          "  objects:\n"
          "    - {shape: mesh, file: " +
          (source / "tests/data/meshes/tetra.obj").string() + ", pose: {x: 4, y: 0}}\n");
  const tools::Scenario s = tools::load_scenario(original);

  const fs::path run = folder / "runs" / "deeper";
  fs::create_directories(run);
  std::ofstream(run / "scenario.resolved.yaml") << s.resolved_yaml;
  const tools::Scenario again = tools::load_scenario(run / "scenario.resolved.yaml");
  EXPECT_TRUE(fs::equivalent(again.urdf, s.urdf));
  const sim::World world = sim::World::build(again.world, again.seed);
  EXPECT_EQ(world.static_mesh().triangles.size(), world.terrain_triangle_count() + 4);
  EXPECT_EQ(again.resolved_yaml, s.resolved_yaml);
}

}  // namespace
}  // namespace crossbench::test
