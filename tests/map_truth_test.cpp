// The ground truth of the maps against a world whose heights are known by construction.
#include <gtest/gtest.h>

#include "tests/test_support.hpp"
#include "tools/map_truth.hpp"

namespace crossbench::test {
namespace {

TEST(MapTruth, TopHeightsAreTheTerrainAndTheBoxesOnIt) {
  sim::WorldConfig config = world_with(sim::PlaneTerrain{0.1, 0.0, 0.0}, 20.0);
  sim::ObjectConfig box;
  box.box_size = Eigen::Vector3d(1.0, 0.6, 0.5);
  box.position = Eigen::Vector3d(2.0, 1.0, 0.0);
  box.z = 0.0;  // its centre at z = 0: top at 0.25
  config.objects.push_back(box);
  const sim::World world = sim::World::build(config, 1);
  const mapping::GridWindow window(0.05, 200, Eigen::Vector2d::Zero());
  const tools::MapTruth truth = tools::true_heights(world, window);
  const auto at = [&](double x, double y) {
    const mapping::CellIndex c = window.cell_of(x, y);
    EXPECT_EQ(truth.top.state_at(c), mapping::HeightState::kKnown) << x << "," << y;
    return std::pair{truth.top.height[window.index(c)], truth.ground[window.index(c)]};
  };
  // A plane rising 0.1 rad along +x (tan 0.1 per metre): cell centres are exact on it.
  const auto [top, ground] = at(-3.02, 4.0);
  EXPECT_NEAR(top, std::tan(0.1) * -3.025, 1e-4);
  EXPECT_NEAR(ground, top, 1e-6);
  const auto [box_top, under_box] = at(2.0, 1.0);
  EXPECT_NEAR(box_top, 0.25, 1e-4);
  EXPECT_NEAR(under_box, std::tan(0.1) * 2.025, 1e-4);
}

}  // namespace
}  // namespace crossbench::test
