// The authoring commands as a user runs them (validate, preview, new) and the suite's index
// of run reports.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/png_image.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

namespace fs = std::filesystem;

const std::string kBinary = std::string(CROSSBENCH_BINARY_DIR) + "/bin/crossbench";

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "authoring" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

Result crossbench(const std::vector<std::string>& args) {
  std::string command = kBinary;
  for (const auto& a : args) command += " '" + a + "'";
  command += " 2>&1";
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

bool has_line(const std::string& output, const std::string& text) {
  return output.find(text) != std::string::npos;
}

TEST(Validate, ReportsEveryProblemOfOneFileWithItsLineInOneRun) {
  const fs::path dir = scratch("validate");
  const fs::path bad = dir / "bad.yaml";
  write(bad,
        "robot:\n"  // 1
        "  urdf: " +
            rover_urdf() +
            "\n"                                                            // 2
            "  laser_mount: no_such_link\n"                                 // 3: robot
            "world:\n"                                                      // 4
            "  terrain: {resolution_m: -1}\n"                               // 5: world
            "sensors:\n"                                                    // 6
            "  - {preset: spiral_9000}\n"                                   // 7: sensors
            "faults:\n"                                                     // 8
            "  - {type: breakdown, sensor: utm30, at_s: 2, severity: 3}\n"  // 9: faults
            "mission:\n"                                                    // 10
            "  goal: {x: 3, y: 1}\n"                                        // 11
            "  time_limit_s: never\n"                                       // 12: mission
            "expect:\n"                                                     // 13
            "  reason: arrived\n");                                         // 14: expect
  const fs::path good = dir / "good.yaml";
  write(good, "robot: {urdf: " + rover_urdf() + "}\nmission: {goal: {x: 3, y: 1}}\n");

  const Result r = crossbench({"validate", good.string(), bad.string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has_line(r.output, good.string() + ": valid")) << r.output;
  const std::string at = bad.string() + ":";
  for (const std::string where : {"3:", "5:", "7:", "9:", "12:", "14:"})
    EXPECT_TRUE(has_line(r.output, at + where)) << "no problem on line " << where << "\n"
                                                << r.output;
  EXPECT_TRUE(has_line(r.output, "1 of 2 files valid")) << r.output;

  EXPECT_EQ(crossbench({"validate", good.string()}).exit_code, 0);
  EXPECT_EQ(crossbench({"validate"}).exit_code, 2);
}

TEST(Validate, ABrokenTerrainFileIsFoundByBuildingTheWorld) {
  const fs::path dir = scratch("validate_world");
  write(dir / "not_a.png", "this is text");
  const fs::path file = dir / "heightmap.yaml";
  write(file, "robot: {urdf: " + rover_urdf() +
                  "}\nmission: {goal: {x: 3, y: 1}}\n"
                  "world: {terrain: {generators: [{type: heightmap, file: not_a.png}]}}\n");
  const Result r = crossbench({"validate", file.string()});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has_line(r.output, "not_a.png")) << r.output;
}

TEST(Validate, EveryShippedWorldIsValid) {
  std::vector<std::string> args{"validate"};
  for (const auto& entry : fs::directory_iterator(source_dir() + "/worlds"))
    if (entry.path().extension() == ".yaml") args.push_back(entry.path().string());
  const Result r = crossbench(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(Preview, DrawsTheGoalWhereTheScenarioPutsIt) {
  const fs::path dir = scratch("preview");
  const fs::path file = dir / "goal.yaml";
  // 20 m x 10 m at 10 px/m: pixel (x + 10) * 10, (5 - y) * 10.
  write(file, "robot: {urdf: " + rover_urdf() +
                  "}\nworld: {terrain: {size_x_m: 20, size_y_m: 10, generators: [{type: fractal, "
                  "rms_height_m: 0.05}]}, objects: [{shape: box, size_m: [1, 1, 1], pose: {x: "
                  "-4, y: -2}}]}\n"
                  "sensors: [{preset: rotating_utm30}]\n"
                  "mission: {waypoints: [{x: -6, y: 3}, {x: 7, y: -2.5}]}\n");
  ASSERT_EQ(
      crossbench({"preview", file.string(), "--out", (dir / "p.png").string(), "--px-per-m", "10"})
          .exit_code,
      0);
  const sim::RgbImage image = sim::read_rgb_png(dir / "p.png");
  ASSERT_EQ(image.width, 200);
  ASSERT_EQ(image.height, 100);
  const auto pixel = [&](double x, double y) {
    const int px = static_cast<int>((x + 10) * 10), py = static_cast<int>((5 - y) * 10);
    const std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(py) * image.width + px) * 3];
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  const std::array<int, 3> goal{255, 0, 255}, waypoint{255, 150, 0}, start{255, 255, 255};
  EXPECT_EQ(pixel(7, -2.5), goal);
  EXPECT_EQ(pixel(-6, 3), waypoint);
  EXPECT_EQ(pixel(0, 0.3), start) << "the start disc, above its heading line";
  // Nowhere else is the goal's colour, and the box stands out of the terrain's colours.
  int goal_pixels = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      if (p[0] == 255 && p[1] == 0 && p[2] == 255) {
        ++goal_pixels;
        EXPECT_LT(std::hypot(x + 0.5 - 170, y + 0.5 - 75), 7.0) << x << "," << y;
      }
    }
  EXPECT_GT(goal_pixels, 100);
  EXPECT_NE(pixel(-4, -2), pixel(-6, -2)) << "the box is drawn in its material's colour";
}

TEST(Suite, IndexLinksEveryRunsReport) {
  const fs::path dir = scratch("suite");
  const Result r =
      crossbench({"suite", source_dir() + "/worlds/flat.yaml", source_dir() + "/worlds/narrow.yaml",
                  "-j", "2", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "index.html");
  std::stringstream index;
  index << in.rdbuf();
  for (const std::string name : {"flat", "narrow"}) {
    EXPECT_NE(index.str().find("href=\"" + name + "/report.html\""), std::string::npos)
        << index.str();
    EXPECT_TRUE(fs::exists(dir / name / "report.html")) << name;
    EXPECT_TRUE(fs::exists(dir / name / "report_data.js")) << name;
  }
  EXPECT_NE(index.str().find("narrow/elevation.png"), std::string::npos)
      << "a thumbnail of the run that mapped";
}

// The table gives each run's localization error: the flat world's odometry ATE from its
// summary, in centimetres, on its row.
TEST(Suite, TheTableGivesEachRunsAte) {
  const fs::path dir = scratch("suite_ate");
  const Result r = crossbench({"suite", source_dir() + "/worlds/flat.yaml", "--out", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "flat" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  const double ate = summary["localization"]["ate_m"]["rmse"].get<double>();
  ASSERT_GT(ate, 0.0);
  char cell[32];
  std::snprintf(cell, sizeof cell, "%.1f  met", 100.0 * ate);
  EXPECT_NE(r.output.find("ATE [cm]"), std::string::npos) << r.output;
  const std::size_t row = r.output.find("\nflat ", r.output.find("ATE [cm]"));
  ASSERT_NE(row, std::string::npos) << r.output;
  const std::string line = r.output.substr(row + 1, r.output.find('\n', row + 1) - row - 1);
  EXPECT_NE(line.find(cell), std::string::npos) << line;
}

// Every --set reaches every run: the same two scenarios that pass above, with a time limit
// of 1 s, both end in failure, and the suite says so.
TEST(Suite, OverridesReachEveryRun) {
  const fs::path dir = scratch("suite_set");
  const Result r =
      crossbench({"suite", source_dir() + "/worlds/flat.yaml", source_dir() + "/worlds/narrow.yaml",
                  "-j", "2", "--out", dir.string(), "--set", "mission.time_limit_s=1"});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  for (const std::string name : {"flat", "narrow"}) {
    std::ifstream in(dir / name / "summary.json");
    std::stringstream summary;
    summary << in.rdbuf();
    EXPECT_NE(summary.str().find("\"reason\": \"time_limit\""), std::string::npos) << name;
  }
  EXPECT_EQ(crossbench({"suite", source_dir() + "/worlds/flat.yaml", "--set", "mission"}).exit_code,
            2);
}

TEST(New, EveryTemplateIsAValidCommentedScenario) {
  const fs::path dir = scratch("new");
  std::vector<std::string> validate{"validate"};
  for (const std::string name : {"flat", "planetary", "lab", "rubble"}) {
    const fs::path file = dir / (name + ".yaml");
    ASSERT_EQ(crossbench({"new", "--template", name, "--out", file.string()}).exit_code, 0);
    std::ifstream in(file);
    std::string first;
    std::getline(in, first);
    EXPECT_EQ(first.rfind("# ", 0), 0u) << name << " starts with a comment";
    validate.push_back(file.string());
  }
  const Result r = crossbench(validate);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // It does not overwrite without --force, and names the templates when asked for another.
  EXPECT_EQ(
      crossbench({"new", "--template", "flat", "--out", (dir / "flat.yaml").string()}).exit_code,
      2);
  const Result unknown = crossbench({"new", "--template", "moon"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(has_line(unknown.output, "planetary")) << unknown.output;
}

TEST(New, TheFlatTemplateRunsToItsGoal) {
  const fs::path dir = scratch("new_run");
  ASSERT_EQ(
      crossbench({"new", "--template", "flat", "--out", (dir / "flat.yaml").string()}).exit_code,
      0);
  const Result r =
      crossbench({"run", (dir / "flat.yaml").string(), "--out", (dir / "run").string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has_line(r.output, "expectations: met")) << r.output;
}

}  // namespace
}  // namespace crossbench::test
