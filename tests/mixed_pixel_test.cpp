// The maps' mixed-pixel filter on the rotating UTM-30's own scans of a gap in a wall, the
// narrow world's: the points the laser model blends between an edge and what lies behind it
// are dropped, the returns of real surfaces are kept, and the gap stays open in the maps.
#include <gtest/gtest.h>

#include <cstdio>

#include "mapping/mixed_pixel_filter.hpp"
#include "tests/mapping_support.hpp"

namespace crossbench {
namespace {

using test::ScanRig;

// A low wall, 0.4 m high and 0.3 m thick, across x = 1.5 with a 1.4 m gap at y = 0.3 .. 1.7
// (the narrow world's), on flat floor: the downward fan lines cross its top edge and go on to
// the floor behind it, a depth jump in every line.
sim::WorldConfig low_wall_world() {
  sim::WorldConfig config = test::world_with(sim::FlatTerrain{}, 20.0);
  sim::ObjectConfig south, north;
  south.box_size = Eigen::Vector3d(0.3, 10.3, 0.4);
  south.position = Eigen::Vector3d(1.5, -4.85, 0.0);
  north.box_size = Eigen::Vector3d(0.3, 8.3, 0.4);
  north.position = Eigen::Vector3d(1.5, 5.85, 0.0);
  config.objects = {south, north};
  return config;
}

sim::laser::LaserConfig utm30(bool mixed_pixels) {
  sim::laser::LaserConfig c = sim::laser::rotating_utm30();
  c.name = "utm30";
  c.mixed_pixels = mixed_pixels;
  return c;
}

TEST(MixedPixelFilter, DropsThePointsBlendedBehindALowWallAndKeepsTheSurfaces) {
  // The same scans twice, with and without blending: the noise streams are the pulses' own,
  // so the ranges differ exactly at the mixed pixels.
  ScanRig mixed(low_wall_world(), utm30(true)), clean(low_wall_world(), utm30(false));
  const Eigen::Isometry3d T = test::base_pose(0.0, 0.0, test::kAxleHeight, 0.0);
  const auto with = mixed.scan(T, 10.0), without = clean.scan(T, 10.0);
  ASSERT_EQ(with.size(), without.size());
  const mapping::SensorMount mount = mixed.mount();
  mapping::MixedPixelFilter filter(mount.neighbour_stride, mount.range_sigma_m);
  // Only what the maps would see: returns off the robot's own body, by the projection's rule.
  const mapping::SelfFilter self(mixed.rover, 0.05);
  const auto on_robot = [&](const robot::LaserReturn& r) {
    const double ce = std::cos(r.elevation);
    const Eigen::Vector3d u(ce * std::cos(r.azimuth), ce * std::sin(r.azimuth),
                            std::sin(r.elevation));
    return self.is_robot(mount.T_base_sensor * (double(r.range) * u),
                         self.margin() + 3.0 * mount.range_sigma_m);
  };
  // Phantoms: blended returns in the air, more than 4 range sigmas off the surface their own
  // beam hit and off their neighbours' returns (blends nearer an edge than that lie on it).
  int phantoms = 0, phantoms_dropped = 0, surfaces = 0, surfaces_dropped = 0;
  std::vector<std::uint8_t> keep;
  for (std::size_t s = 0; s < with.size(); ++s) {
    filter.mark(with[s], keep);
    ASSERT_EQ(with[s].returns.size(), without[s].returns.size());
    for (std::size_t i = 0; i < keep.size(); ++i) {
      const auto& returns = with[s].returns;
      const float a = returns[i].range, b = without[s].returns[i].range;
      if (!(a > 0.f) || on_robot(with[s].returns[i])) continue;
      if (a == b) {
        ++surfaces;
        surfaces_dropped += !keep[i];
      } else if (const float off = 4.f * float(mount.range_sigma_m);
                 std::abs(a - b) > off && (i == 0 || std::abs(a - returns[i - 1].range) > off) &&
                 (i + 1 == keep.size() || std::abs(a - returns[i + 1].range) > off)) {
        ++phantoms;
        phantoms_dropped += !keep[i];
      }
    }
  }
  std::printf("phantoms %d, dropped %d; surface returns %d, dropped %d\n", phantoms,
              phantoms_dropped, surfaces, surfaces_dropped);
  ASSERT_GT(phantoms, 20);
  EXPECT_GT(phantoms_dropped, 0.9 * phantoms);
  EXPECT_LT(surfaces_dropped, 0.002 * surfaces);
}

// The rover parked on flat ground: its chassis and wheels over the ground below are depth
// jumps within every downward fan line, and their blends are points in the air round it.
// Counts the elevation map's known cells 0.6-1.5 m from the rover's centre (outside its body,
// inside what it scans) that stand more than 10 cm above the floor.
int raised_cells_round_the_rover(double max_angle_rad) {
  ScanRig rig(test::world_with(sim::FlatTerrain{}, 20.0), utm30(true));
  mapping::MappingConfig config;
  config.mixed_pixels.max_angle_rad = max_angle_rad;
  mapping::MapBuilder maps(config, rig.rover, {rig.mount()}, Eigen::Vector2d::Zero());
  rig.feed(maps, test::base_pose(0.0, 0.0, test::kAxleHeight, 0.0), 2.0);
  const mapping::HeightGrid& g = maps.local_elevation().grid();
  const int reach = static_cast<int>(std::ceil(1.5 / g.window.resolution()));
  int raised = 0, known = 0;
  for (int y = -reach; y <= reach; ++y) {
    for (int x = -reach; x <= reach; ++x) {
      const mapping::CellIndex c{x, y};
      const double d = g.window.centre_of(c).norm();
      if (d < 0.6 || d > 1.5 || g.state_at(c) != mapping::HeightState::kKnown) continue;
      ++known;
      raised += g.height[g.window.index(c)] > 0.1f;
    }
  }
  std::printf("max angle %.1f deg: %d of %d known cells raised\n", max_angle_rad * 180 / M_PI,
              raised, known);
  return raised;
}

TEST(MixedPixelFilter, TheParkedRoverLeavesNoPhantomObstacleRoundItself) {
  EXPECT_EQ(raised_cells_round_the_rover(mapping::MixedPixelFilterConfig{}.max_angle_rad), 0);
  // Without the filter the blends do stand there: the test sees them.
  EXPECT_GT(raised_cells_round_the_rover(0.0), 0);
}

}  // namespace
}  // namespace crossbench
