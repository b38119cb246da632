// The wrappers that tools/run_command.cpp puts round an autonomy stack (maps beside it, the
// localization in front of it) pass on what the stack says of the mission.
#include <gtest/gtest.h>

#include <filesystem>

#include "mapping/map_builder.hpp"
#include "tests/test_support.hpp"
#include "tools/localized_autonomy.hpp"
#include "tools/mapped_autonomy.hpp"

namespace crossbench::test {
namespace {

class Verdicts : public robot::Autonomy {
 public:
  std::string name() const override { return "verdicts"; }
  void start(const robot::MissionGoal&) override {}
  robot::DriveCommand command(robot::TimeNs) override { return {}; }
  std::optional<std::string> gave_up() const override { return "no path"; }
  std::optional<std::string> stopped_safely() const override { return "scanner failed"; }
  bool arrived() const override { return true; }
};

TEST(AutonomyWrappers, PassOnTheInnerStacksGiveUpSafeStopAndArrival) {
  Verdicts inner;
  mapping::MapBuilder maps(mapping::MappingConfig{}, load_rover(), {}, Eigen::Vector2d::Zero());
  tools::MappedAutonomy mapped(inner, maps);
  EXPECT_EQ(mapped.gave_up(), "no path");
  EXPECT_EQ(mapped.stopped_safely(), "scanner failed");
  EXPECT_TRUE(mapped.arrived());
  const std::filesystem::path dir =
      std::filesystem::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "wrappers";
  std::filesystem::create_directories(dir);
  tools::LocalizedAutonomy localized(mapped, nullptr, dir / "trajectory_est.tum");
  EXPECT_EQ(localized.gave_up(), "no path");
  EXPECT_EQ(localized.stopped_safely(), "scanner failed");
  EXPECT_TRUE(localized.arrived());
}

}  // namespace
}  // namespace crossbench::test
