// The 2.5D elevation and crossability maps against terrain known by construction.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <utility>

#include "mapping/crossability.hpp"
#include "mapping/crossability_sweep.hpp"
#include "mapping/drivability.hpp"
#include "tests/mapping_support.hpp"

namespace crossbench::test {
namespace {

using mapping::CellIndex;
using mapping::Crossing;
using mapping::HeightState;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kEast = 0, kNorth = 2, kWest = 4, kSouth = 6;

sim::laser::LaserConfig spiral(bool noise) {
  auto c = sim::laser::helpmate_spiral();
  c.noise = noise;
  c.quantize = false;  // 5 mm range steps would add a uniform error of their own
  c.mixed_pixels = false;
  return c;
}

mapping::MapBuilder make_maps(const ScanRig& rig, mapping::SensorMount mount) {
  return mapping::MapBuilder(mapping::MappingConfig{}, rig.rover, {std::move(mount)},
                             Eigen::Vector2d::Zero());
}

double known_rmse(const mapping::HeightGrid& g, double max_distance, int* count = nullptr) {
  double sum = 0.0;
  int n = 0;
  const int reach = static_cast<int>(max_distance / g.window.resolution());
  for (int y = -reach; y <= reach; ++y) {
    for (int x = -reach; x <= reach; ++x) {
      const CellIndex c{x, y};
      if (g.window.centre_of(c).norm() > max_distance || g.state_at(c) != HeightState::kKnown)
        continue;
      const double h = g.height[g.window.index(c)];
      sum += h * h;
      ++n;
    }
  }
  if (count) *count = n;
  return n ? std::sqrt(sum / n) : 0.0;
}

TEST(ElevationMap, PlanarFloorWithoutNoiseIsFlatToUnderOneCentimetre) {
  ScanRig rig(world_with(sim::FlatTerrain{}, 20.0), spiral(false));
  auto maps = make_maps(rig, rig.mount());
  rig.feed_turning(maps, 0, 0, kAxleHeight, 8 * 0.8, 1.0);
  int n = 0;
  EXPECT_LT(known_rmse(maps.local_elevation().grid(), 4.0, &n), 0.01);
  EXPECT_GT(n, 5000);  // half the annulus after 8 nod cycles
  EXPECT_LT(known_rmse(maps.composite_elevation().grid(), 4.0), 0.01);
}

// With noise, a cell's fused height is the weighted mean of its n returns, so its error
// falls like sigma / sqrt(n), sigma being each return's vertical spread (the range noise
// times the sine of its elevation) and the weights the map's own. The spiral's beams, 10-45
// deg down, move a noisy point up to 2 cm sideways, so which returns land in a cell depends
// on their own noise, and a cell's returns share a bias (measured: twice sigma / sqrt(n) at
// n > 64). So this scanner, a CSV pattern on a boom, aims one beam at the centre of each
// floor cell within 0.25 m of the point below it: 3 sigma of sideways error (2 cm) keeps
// every return in its cell, and n is the number of pattern periods.
struct FloorFusion {
  double rmse = 0.0, predicted = 0.0, mean_n = 0.0;
  int cells = 0;
};

FloorFusion fuse_floor(int periods) {
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const auto file = std::filesystem::path(CROSSBENCH_BINARY_DIR) / "test_tmp" /
                    ("downward_" + test + std::to_string(periods) + ".csv");
  std::filesystem::create_directories(file.parent_path());
  auto laser = sim::laser::helpmate_spiral();
  laser.name = "downward";
  laser.quantize = laser.mixed_pixels = false;
  laser.T_mount_sensor = Eigen::Translation3d(1.5, 0.0, 0.0);  // on a boom, clear of the chassis
  const Eigen::Vector3d sensor =
      (base_pose(0, 0, kAxleHeight, 0) * load_rover().T_base_link(laser.mount_link).value() *
       laser.T_mount_sensor)
          .translation();
  const double res = 0.05, radius = 0.25;
  {
    std::ofstream out(file);
    out << "time_s,azimuth_deg,elevation_deg\n";
    int row = 0;
    for (int j = -10; j <= 10; ++j) {
      for (int i = -10; i <= 10; ++i) {
        const Eigen::Vector2d cell_centre((std::floor(sensor.x() / res) + i + 0.5) * res,
                                          (j + 0.5) * res);
        const Eigen::Vector2d d = cell_centre - sensor.head<2>();
        if (d.norm() > radius) continue;
        out << row++ * 2.5e-4 << "," << std::atan2(d.y(), d.x()) / kDeg << ","
            << -std::atan2(sensor.z(), d.norm()) / kDeg << "\n";
      }
    }
  }
  laser.pattern = sim::laser::make_csv_pattern(file, 0.1);
  ScanRig rig(world_with(sim::FlatTerrain{}, 20.0), laser);
  mapping::SensorMount mount = rig.mount();
  mount.angle_sigma_rad = 0.0;  // the simulated scanner has range noise only
  auto maps = make_maps(rig, mount);
  // The same projection as the maps', to count each cell's returns and their spreads.
  mapping::ScanProjection projection({mount}, mapping::SelfFilter(rig.rover, 0.05),
                                     mapping::ground_height_in_base(rig.rover), 60.0,
                                     maps.config().noise_surface_slope);
  mapping::PoseBuffer poses;
  struct Cell {
    int n = 0;
    double w = 0, w2_var = 0, wz = 0;
  };
  std::map<std::pair<int, int>, Cell> cells;
  const auto& ec = maps.config().elevation;
  const double floor_var = std::pow(ec.min_height_sigma_m, 2);
  const double cell_var = std::pow(ec.resolution_m * ec.cell_slope, 2) / 12.0;
  const auto observe = [&](const robot::LaserScan& s, const Eigen::Isometry3d& T0,
                           const Eigen::Isometry3d&) {
    poses.add({s.stamp, T0});
    std::vector<mapping::Beam> beams;
    projection.project(s, poses, beams);
    for (const auto& b : beams) {
      const Eigen::Vector3f d = b.end - b.origin;
      const double var = std::pow(laser.sigma_near_m * d.z() / d.norm(), 2);
      const double w =
          1.0 / std::max<double>(b.height_sigma * b.height_sigma + cell_var, floor_var);
      Cell& c = cells[{static_cast<int>(std::floor(b.end.x() / res)),
                       static_cast<int>(std::floor(b.end.y() / res))}];
      ++c.n;
      c.w += w;
      c.w2_var += w * w * var;
      c.wz += w * b.end.z();
    }
  };
  rig.feed_turning(maps, 0, 0, kAxleHeight, periods * 0.1, 0.0, observe, 0.01);
  const auto& g = maps.local_elevation().grid();
  FloorFusion f;
  for (const auto& [key, c] : cells) {
    const CellIndex ci{key.first, key.second};
    if (g.state_at(ci) != HeightState::kKnown) continue;
    const double h = g.height[g.window.index(ci)];
    f.rmse += h * h;
    f.predicted += c.w2_var / (c.w * c.w);
    f.mean_n += c.n;
    ++f.cells;
  }
  f.rmse = std::sqrt(f.rmse / f.cells);
  f.predicted = std::sqrt(f.predicted / f.cells);
  f.mean_n /= f.cells;
  return f;
}

TEST(ElevationMap, NoisyFloorErrorFallsLikeSigmaOverRootN) {
  double previous = 1e9;
  for (const int periods : {1, 4, 16, 64}) {
    const FloorFusion f = fuse_floor(periods);
    std::printf("%2d returns per cell: rmse %.2f mm, sigma/sqrt(n) %.2f mm over %d cells\n",
                periods, 1e3 * f.rmse, 1e3 * f.predicted, f.cells);
    SCOPED_TRACE(::testing::Message()
                 << periods << " periods: " << f.cells << " cells, mean n " << f.mean_n << ", rmse "
                 << f.rmse << " predicted " << f.predicted);
    EXPECT_GT(f.cells, 70);
    EXPECT_NEAR(f.mean_n, periods, 1e-9);  // one beam per cell
    EXPECT_GT(f.rmse, f.predicted / 1.5);
    EXPECT_LT(f.rmse, f.predicted * 1.5);
    EXPECT_LT(f.rmse, previous / 1.5);  // four times the returns: about half the error
    previous = f.rmse;
  }
}

// Behind a 0.4 m box, seen from 0.93 m, the floor is hidden: both of the report's methods
// give its cells a height between the floor and the box top, the minimisation method the
// lowest passing beam (an upper bound of the floor), the linear one a ramp down from the box.
TEST(ElevationMap, OccludedCellsGetHeightsByBothMethods) {
  sim::WorldConfig world = world_with(sim::FlatTerrain{}, 20.0);
  sim::ObjectConfig box;
  box.box_size = Eigen::Vector3d(0.4, 1.0, 0.4);
  box.position = Eigen::Vector3d(2.5, 0.0, 0.0);
  world.objects.push_back(box);
  for (const auto fill : {mapping::OcclusionFill::kMinimum, mapping::OcclusionFill::kLinear}) {
    SCOPED_TRACE(fill == mapping::OcclusionFill::kMinimum ? "minimum" : "linear");
    ScanRig rig(world, spiral(false));
    mapping::MappingConfig config;
    config.elevation.fill = fill;
    mapping::MapBuilder maps(config, rig.rover, {rig.mount()}, Eigen::Vector2d::Zero());
    rig.feed_turning(maps, 0, 0, kAxleHeight, 16 * 0.8, 0.0);
    const auto& g = maps.local_elevation().grid();
    int occluded = 0;
    double sum = 0.0;
    // Straight behind the box, from 0.1 m past its back to where its shadow surely lasts.
    for (int y = -5; y < 5; ++y) {
      for (int x = 56; x < 62; ++x) {
        const CellIndex c{x, y};
        if (g.state_at(c) != HeightState::kOccluded) continue;
        const double h = g.height[g.window.index(c)];
        EXPECT_GE(h, -0.01);
        EXPECT_LE(h, 0.41);
        sum += h;
        ++occluded;
      }
    }
    EXPECT_GT(occluded, 40);  // of 60
    // Each method's mean: both above the floor (the beams pass over it), below the top.
    EXPECT_GT(sum / occluded, 0.02);
    EXPECT_LT(sum / occluded, 0.4);
  }
}

// Crossability on exact heights: a grid filled from a height function.
mapping::HeightGrid exact_grid(const std::function<double(double, double)>& height,
                               double resolution = 0.05) {
  mapping::HeightGrid g(mapping::GridWindow(resolution, 200, Eigen::Vector2d::Zero()));
  for (int j = 0; j < 200; ++j) {
    for (int i = 0; i < 200; ++i) {
      const CellIndex c = g.window.at(i, j);
      const Eigen::Vector2d p = g.window.centre_of(c);
      g.height[g.window.index(c)] = static_cast<float>(height(p.x(), p.y()));
      g.state[g.window.index(c)] = HeightState::kKnown;
    }
  }
  return g;
}

Crossing crossing(std::uint16_t bits, int heading) {
  return static_cast<Crossing>((bits >> (2 * heading)) & 3);
}

const mapping::CrossabilityLimits kLimits{};  // climb 25, descent 30, roll 15 deg; steps 8 / 20 cm

TEST(Crossability, ARampBetweenRollAndClimbLimitsIsCrossableAlongItButNotAcross) {
  const double slope = std::tan(20 * kDeg);  // uphill to the north
  const auto g = exact_grid([&](double, double y) { return slope * y; });
  const auto bits = mapping::CrossabilityMap::evaluate(g, CellIndex{0, 0}, kLimits);
  EXPECT_EQ(crossing(bits, kNorth), Crossing::kTraversable);
  EXPECT_EQ(crossing(bits, kSouth), Crossing::kTraversable);
  EXPECT_EQ(crossing(bits, kEast), Crossing::kBlocked);
  EXPECT_EQ(crossing(bits, kWest), Crossing::kBlocked);
  // Steeper than the climb limit but within the descent limit: down only.
  const double steep = std::tan(28 * kDeg);
  const auto s = mapping::CrossabilityMap::evaluate(
      exact_grid([&](double, double y) { return steep * y; }), CellIndex{0, 0}, kLimits);
  EXPECT_EQ(crossing(s, kNorth), Crossing::kBlocked);
  EXPECT_EQ(crossing(s, kSouth), Crossing::kTraversable);
}

TEST(Crossability, AStepBetweenTheLimitsIsCrossableDownButNotUp) {
  const auto g = exact_grid([](double, double y) { return y > 0.0 ? 0.15 : 0.0; });
  for (int y = -5; y <= 5; ++y) {  // every cell whose wheelbase straddles the edge
    const auto bits = mapping::CrossabilityMap::evaluate(g, CellIndex{0, y}, kLimits);
    EXPECT_EQ(crossing(bits, kNorth), Crossing::kBlocked) << y;
    EXPECT_EQ(crossing(bits, kSouth), Crossing::kTraversable) << y;
    EXPECT_EQ(crossing(bits, kEast), Crossing::kTraversable) << y;
  }
  // A cell whose baselines touch an unknown cell is unknown.
  auto holed = g;
  holed.state[holed.window.index(CellIndex{2, 2})] = HeightState::kUnknown;
  const auto bits = mapping::CrossabilityMap::evaluate(holed, CellIndex{0, 0}, kLimits);
  EXPECT_EQ(crossing(bits, 1), Crossing::kUnknown);  // north-east: its wheelbase crosses it
  EXPECT_EQ(crossing(bits, 5), Crossing::kUnknown);
  EXPECT_EQ(crossing(bits, kNorth), Crossing::kBlocked);  // the baselines of N, S, E and W miss it
  EXPECT_EQ(crossing(bits, kEast), Crossing::kTraversable);
}

// On the navigator's 0.1 m planning grid, whose step window is two cells (0.2 m).
constexpr double kPlanningGrid = 0.1;

TEST(Crossability, ARampsOwnRiseIsNotAStepOnThePlanningGrid) {
  // 22 deg, under the 25 deg climb limit: it rises 8.1 cm over the window, more than the
  // 8 cm step limit, which is the climb check's business, not the step check's.
  const double slope = std::tan(22 * kDeg);  // uphill to the east
  const auto g = exact_grid([&](double x, double) { return slope * x; }, kPlanningGrid);
  const auto bits = mapping::CrossabilityMap::evaluate(g, CellIndex{0, 0}, kLimits);
  EXPECT_EQ(crossing(bits, kEast), Crossing::kTraversable);
  EXPECT_EQ(crossing(bits, kWest), Crossing::kTraversable);
  EXPECT_EQ(crossing(bits, kNorth), Crossing::kBlocked);  // rolls 22 deg
  // A 15 deg ramp mapped with 2 cm of noise (uniform, +-2.5 cm at most): climbable in every
  // cell; measured from the level instead (no ramp credit), noise blocks most (69 %).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-0.025, 0.025);
  const double ramp = std::tan(15 * kDeg);
  const auto noisy =
      exact_grid([&](double x, double) { return ramp * x + noise(rng); }, kPlanningGrid);
  mapping::CrossabilityLimits level = kLimits;
  level.ramp_rad = 89 * kDeg;
  int climbable = 0, climbable_from_level = 0, cells = 0;
  for (int y = -20; y <= 20; ++y) {
    for (int x = -20; x <= 20; ++x, ++cells) {
      climbable += crossing(mapping::CrossabilityMap::evaluate(noisy, CellIndex{x, y}, kLimits),
                            kEast) == Crossing::kTraversable;
      climbable_from_level +=
          crossing(mapping::CrossabilityMap::evaluate(noisy, CellIndex{x, y}, level), kEast) ==
          Crossing::kTraversable;
    }
  }
  EXPECT_EQ(climbable, cells);
  EXPECT_LT(climbable_from_level, cells / 2) << climbable_from_level << " of " << cells;
}

TEST(Crossability, AStepOnARampIsStillAStep) {
  // 12 cm up at x = 0 on a 15 deg ramp: blocked up wherever the wheelbase straddles it, as on
  // the level; allowed down (under the 20 cm drop limit).
  const double ramp = std::tan(15 * kDeg);
  const auto g = exact_grid([&](double x, double) { return ramp * x + (x > 0.0 ? 0.12 : 0.0); },
                            kPlanningGrid);
  for (int x = -2; x <= 2; ++x) {
    const auto bits = mapping::CrossabilityMap::evaluate(g, CellIndex{x, 0}, kLimits);
    EXPECT_EQ(crossing(bits, kEast), Crossing::kBlocked) << x;
    EXPECT_EQ(crossing(bits, kWest), Crossing::kTraversable) << x;
  }
}

TEST(Crossability, AStepsOccludedFootIsNotARamp) {
  // 20 cm up over three cells whose heights are guesses (occluded: the lowest beams over a
  // step's foot, seen from its top), the rest level: seen, those cells would be a short
  // 27 deg ramp the rover may climb; guessed, they are a step.
  const auto height = [](double x, double) { return std::clamp(0.5 * (x + 0.05), 0.0, 0.2); };
  auto g = exact_grid(height, kPlanningGrid);
  const auto east_at = [&](const mapping::HeightGrid& grid) {
    return crossing(mapping::CrossabilityMap::evaluate(grid, CellIndex{1, 0}, kLimits), kEast);
  };
  EXPECT_EQ(east_at(g), Crossing::kTraversable);
  for (int y = -10; y <= 10; ++y) {
    for (int x = 0; x <= 2; ++x) g.state[g.window.index(CellIndex{x, y})] = HeightState::kOccluded;
  }
  EXPECT_EQ(east_at(g), Crossing::kBlocked);
}

// Rough random ground with steps, spikes and holes of unknown cells, on a window whose
// storage wraps: every kind of answer occurs, and the rectangle reaches past the window.
mapping::HeightGrid rough_grid(double resolution, int cells, unsigned seed) {
  mapping::HeightGrid g(mapping::GridWindow(resolution, cells, Eigen::Vector2d::Zero()));
  g.window.move_origin(CellIndex{g.window.origin().x + 37, g.window.origin().y - 23},
                       [](std::size_t) {});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const CellIndex c = g.window.at(i, j);
      const Eigen::Vector2d p = g.window.centre_of(c);
      double z =
          0.5 * std::sin(1.3 * p.x()) * std::cos(0.9 * p.y()) + 0.12 * std::floor(p.y() / 1.5);
      if (u(rng) < 0.02) z += 0.3 * (u(rng) - 0.5);  // spikes
      const std::size_t k = g.window.index(c);
      g.height[k] = static_cast<float>(z);
      g.state[k] = u(rng) < 0.002 ? HeightState::kUnknown
                   : u(rng) < 0.2 ? HeightState::kOccluded
                                  : HeightState::kKnown;
    }
  }
  return g;
}

TEST(Crossability, ARectangleSweptAtOnceEqualsEveryCellEvaluatedAlone) {
  mapping::CrossabilityLimits wide = kLimits;
  wide.step_window_m = 0.3;  // six cells at 5 cm: the window longer than the profile's tail
  mapping::CrossabilityLimits wider = kLimits;
  wider.step_window_m = 0.5;  // at 20 cm, longer than the whole 3-cell profile along an axis
  const struct {
    double resolution;
    mapping::CrossabilityLimits limits;
  } cases[] = {{0.05, kLimits}, {0.1, kLimits}, {0.05, wide}, {0.2, kLimits}, {0.2, wider}};
  for (const auto& k : cases) {
    SCOPED_TRACE(testing::Message() << k.resolution << " m, window " << k.limits.step_window_m);
    const auto g = rough_grid(k.resolution, 90, 5);
    const mapping::CrossabilityMap::Rules rules(k.resolution, k.limits);
    const CellIndex lo{g.window.origin().x - 6, g.window.origin().y + 10};
    std::vector<std::uint16_t> swept;
    mapping::evaluate_rectangle(g, rules, lo, 100, 70, swept);
    int differ = 0, counts[3] = {};
    for (int j = 0; j < 70; ++j) {
      for (int i = 0; i < 100; ++i) {
        const auto alone =
            mapping::CrossabilityMap::evaluate(g, CellIndex{lo.x + i, lo.y + j}, rules);
        differ += swept[static_cast<std::size_t>(j) * 100 + i] != alone;
        for (int h = 0; h < mapping::kHeadings; ++h) ++counts[static_cast<int>(crossing(alone, h))];
      }
    }
    EXPECT_EQ(differ, 0);
    for (const int n : counts) EXPECT_GT(n, 2000);  // unknown, traversable and blocked all occur
  }
}

TEST(Crossability, MarkedCellsAreEvaluatedWhenReadAfterTheWindowScrolled) {
  // A window that scrolls by more than a block between marks, as a local map does between
  // reads: every cell read afterwards is what evaluating it alone gives.
  const auto height = [](CellIndex c) {
    return static_cast<float>(0.2 * std::sin(0.31 * c.x) + (c.y % 17 == 0 ? 0.15 : 0.0));
  };
  mapping::HeightGrid g(mapping::GridWindow(0.05, 120, Eigen::Vector2d::Zero()));
  mapping::CrossabilityMap map(g.window, kLimits);
  std::vector<std::uint32_t> changed;
  const auto fill = [&](std::size_t k) {
    g.height[k] = height(g.window.cell_at_storage(k));
    g.state[k] = HeightState::kKnown;
    changed.push_back(static_cast<std::uint32_t>(k));
  };
  for (std::size_t k = 0; k < g.window.cell_count(); ++k) fill(k);
  map.mark(g, changed);
  for (int move = 1; move <= 6; ++move) {
    std::vector<std::size_t> entered;
    g.window.move_origin(
        CellIndex{g.window.origin().x + 9, g.window.origin().y + (move % 2 ? 5 : -3)},
        [&](std::size_t k) { entered.push_back(k); });
    changed.clear();
    for (const std::size_t k : entered) fill(k);
    map.mark(g, changed);
  }
  map.refresh(g);
  int differ = 0;
  for (int j = 0; j < 120; ++j) {
    for (int i = 0; i < 120; ++i) {
      const CellIndex c = g.window.at(i, j);
      std::uint16_t bits = 0;
      for (int h = 0; h < mapping::kHeadings; ++h)
        bits |= static_cast<std::uint16_t>(static_cast<int>(map.at(c, h)) << (2 * h));
      differ += bits != mapping::CrossabilityMap::evaluate(g, c, kLimits);
    }
  }
  EXPECT_EQ(differ, 0);
}

TEST(Crossability, CellsThatReachedWhatScrolledOutAreEvaluatedAgain) {
  // As a local map scrolls: the cells that enter are unknown, and nothing is marked. A cell
  // by the side the window left had baselines over cells that are gone; it must now read
  // as evaluating it alone does (unknown for those headings), not keep its old bits.
  mapping::HeightGrid g(mapping::GridWindow(0.05, 120, Eigen::Vector2d::Zero()));
  for (std::size_t k = 0; k < g.window.cell_count(); ++k) {
    const CellIndex c = g.window.cell_at_storage(k);
    g.height[k] = static_cast<float>(0.02 * std::sin(0.2 * c.x + 0.1 * c.y));
    g.state[k] = HeightState::kKnown;
  }
  mapping::CrossabilityMap map(g.window, kLimits);
  map.update_all(g);
  for (const CellIndex step : {CellIndex{7, 0}, CellIndex{0, -5}, CellIndex{-3, 4}}) {
    g.window.move_origin(CellIndex{g.window.origin().x + step.x, g.window.origin().y + step.y},
                         [&](std::size_t k) { g.state[k] = HeightState::kUnknown; });
    map.refresh(g);
    int differ = 0;
    for (int j = 0; j < 120; ++j) {
      for (int i = 0; i < 120; ++i) {
        const CellIndex c = g.window.at(i, j);
        const std::uint16_t alone = mapping::CrossabilityMap::evaluate(g, c, kLimits);
        differ += map.bits_at(c) != alone;
      }
    }
    SCOPED_TRACE(testing::Message() << "step " << step.x << ", " << step.y);
    EXPECT_EQ(differ, 0);
  }
}

TEST(Crossability, ChangesAtBothEdgesOfTheWindowAreBothEvaluated) {
  // Posts by the left and the right edge and one by the top: few blocks in a wide box, so
  // they are evaluated block by block. The left post reaches blocks beyond its edge, whose
  // slots in the wrapped block grid are those of the blocks by the right edge, which the
  // right post changes (marking beyond the window let the first hide the second).
  constexpr int kCells = 240;
  mapping::HeightGrid g(mapping::GridWindow(0.05, kCells, Eigen::Vector2d::Zero()));
  for (std::size_t k = 0; k < g.window.cell_count(); ++k) g.state[k] = HeightState::kKnown;
  mapping::CrossabilityMap map(g.window, kLimits);
  map.update_all(g);
  const CellIndex o = g.window.origin();
  std::vector<std::uint32_t> changed;
  // 30 cm posts, the left one first: first column, first row, width in cells (4 rows).
  for (const auto& [x0, y0, w] :
       {std::array{0, 120, 2}, std::array{kCells - 4, 120, 4}, std::array{118, kCells - 4, 4}}) {
    for (int j = y0; j < y0 + 4; ++j) {
      for (int i = x0; i < x0 + w; ++i) {
        const std::size_t k = g.window.index(CellIndex{o.x + i, o.y + j});
        g.height[k] = 0.3f;
        changed.push_back(static_cast<std::uint32_t>(k));
      }
    }
  }
  map.mark(g, changed);
  map.refresh(g);
  int differ = 0, blocked = 0;
  for (int j = 0; j < kCells; ++j) {
    for (int i = 0; i < kCells; ++i) {
      const CellIndex c = g.window.at(i, j);
      std::uint16_t bits = 0;
      for (int h = 0; h < mapping::kHeadings; ++h)
        bits |= static_cast<std::uint16_t>(static_cast<int>(map.at(c, h)) << (2 * h));
      const std::uint16_t alone = mapping::CrossabilityMap::evaluate(g, c, kLimits);
      differ += bits != alone;
      blocked += crossing(alone, kEast) == Crossing::kBlocked;
    }
  }
  EXPECT_GT(blocked, 20);  // the posts are seen
  EXPECT_EQ(differ, 0);
}

// The same two worlds, mapped by the spiral scanner from a rover turning on the spot.
struct Region {
  double x0, x1, y0, y1;
};

void expect_region(const mapping::CrossabilityMap& map, const Region& r,
                   const std::vector<std::pair<int, Crossing>>& expected, int min_cells) {
  const double res = map.window().resolution();
  int cells = 0, wrong = 0;
  std::ostringstream first_wrong;
  const char* names[] = {"unknown", "traversable", "blocked"};
  for (int y = static_cast<int>(std::floor(r.y0 / res)); y < r.y1 / res; ++y) {
    for (int x = static_cast<int>(std::floor(r.x0 / res)); x < r.x1 / res; ++x) {
      ++cells;
      for (const auto& [heading, value] : expected) {
        const Crossing got = map.at(CellIndex{x, y}, heading);
        if (got == value) continue;
        if (wrong++ < 8) {
          first_wrong << " (" << x << "," << y << ") heading " << heading << ": " << names[int(got)]
                      << ";";
        }
      }
    }
  }
  EXPECT_GE(cells, min_cells);
  EXPECT_EQ(wrong, 0) << "of " << cells * expected.size() << " checks:" << first_wrong.str();
}

TEST(Crossability, MappedRampIsCrossableUpAndDownButNotAcross) {
  sim::WorldConfig world =
      world_with(sim::RampTerrain{90 * kDeg, 1.5, 1.5 + 1.0 / std::tan(20 * kDeg), 1.0, {}}, 20.0);
  ScanRig rig(world, spiral(true));
  auto maps = make_maps(rig, rig.mount());
  rig.feed_turning(maps, 0, 0, kAxleHeight, 48 * 0.8, 1.0);  // one turn in 48 nod cycles
  // On the ramp, a wheelbase in from its foot; the sensor (0.93 m up) sees it to 3.5 m.
  const Region ramp{-0.8, 0.8, 1.5 + 0.35, 2.8};
  for (const auto* map : {&maps.local_crossability(), &maps.composite_crossability()}) {
    SCOPED_TRACE(map == &maps.local_crossability() ? "local" : "composite");
    expect_region(*map, ramp,
                  {{kNorth, Crossing::kTraversable},
                   {kSouth, Crossing::kTraversable},
                   {kEast, Crossing::kBlocked},
                   {kWest, Crossing::kBlocked}},
                  500);
  }
}

TEST(Crossability, MappedStepIsCrossableDownButNotUp) {
  // A 15 cm platform from y = 2.5 m on: a step up for a robot going north.
  sim::WorldConfig world = world_with(sim::FlatTerrain{}, 20.0);
  sim::ObjectConfig platform;
  platform.box_size = Eigen::Vector3d(4.0, 4.0, 0.15);
  platform.position = Eigen::Vector3d(0.0, 4.5, 0.0);
  world.objects.push_back(platform);
  ScanRig rig(world, spiral(true));
  auto maps = make_maps(rig, rig.mount());
  rig.feed_turning(maps, 0, 0, kAxleHeight, 48 * 0.8, 1.0);  // one turn in 48 nod cycles
  // Cells within 15 cm of the edge: their wheelbase (56 cm) straddles it.
  const Region edge{-1.0, 1.0, 2.35, 2.65};
  for (const auto* map : {&maps.local_crossability(), &maps.composite_crossability()}) {
    SCOPED_TRACE(map == &maps.local_crossability() ? "local" : "composite");
    expect_region(*map, edge, {{kNorth, Crossing::kBlocked}, {kSouth, Crossing::kTraversable}},
                  200);
  }
  // Short of the edge both ways are fine: the baselines end 10 cm before it, where range
  // noise has spread the step's face over a cell or two.
  expect_region(maps.local_crossability(), Region{-1.0, 1.0, 1.6, 2.1},
                {{kNorth, Crossing::kTraversable}, {kSouth, Crossing::kTraversable}}, 200);
}

TEST(Drivability, CostGrowsWithHeightDifferencesAndAStepIsLethal) {
  mapping::DrivabilityConfig config;
  const auto flat = exact_grid([](double, double) { return 0.0; });
  const auto rough =
      exact_grid([](double x, double y) { return 0.02 * std::sin(20 * x) * std::cos(20 * y); });
  const auto step = exact_grid([](double, double y) { return y > 0.0 ? 0.15 : 0.0; });
  const std::size_t centre = flat.window.index(CellIndex{0, 0});
  EXPECT_EQ(mapping::drivability_cost(flat, config)[centre], 0.f);
  const float r = mapping::drivability_cost(rough, config)[centre];
  EXPECT_GT(r, 0.1f);
  EXPECT_LT(r, 1.0f);
  EXPECT_EQ(mapping::drivability_cost(step, config)[centre], mapping::kLethalCost);
  // Far from the step, only the large scale sees it: costly but drivable.
  const float near_step =
      mapping::drivability_cost(step, config)[step.window.index(CellIndex{0, -5})];
  EXPECT_GT(near_step, 0.2f);
  EXPECT_LT(near_step, 1.0f);
}

TEST(Drivability, EveryCellsCostIsItsSquaresHeightRangesByDefinition) {
  // On a wrapped window with unknown cells, against the definition cell by cell: each scale's
  // range is max - min over the square of its radius clipped at the grid's edges, unknown if
  // the square holds an unknown cell. Radii 1 and 4 cells (the default), swapped, and equal.
  const auto g = rough_grid(0.1, 60, 7);
  const int n = g.window.cells();
  const auto range = [&](int i, int j, int r) {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (int dj = -r; dj <= r; ++dj) {
      for (int di = -r; di <= r; ++di) {
        if (i + di < 0 || i + di >= n || j + dj < 0 || j + dj >= n) continue;
        const std::size_t k = g.window.index(g.window.at(i + di, j + dj));
        if (g.state[k] == HeightState::kUnknown) return std::numeric_limits<float>::quiet_NaN();
        lo = std::min(lo, g.height[k]), hi = std::max(hi, g.height[k]);
      }
    }
    return hi - lo;
  };
  const std::pair<double, double> radii[] = {{0.1, 0.4}, {0.4, 0.1}, {0.2, 0.2}};
  for (const auto& [small_m, large_m] : radii) {
    SCOPED_TRACE(testing::Message() << small_m << " and " << large_m << " m");
    mapping::DrivabilityConfig config;
    config.small.radius_m = small_m;
    config.large.radius_m = large_m;
    const std::vector<float> cost = mapping::drivability_cost(g, config);
    int differ = 0, unknown = 0, lethal = 0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const float small = range(i, j, static_cast<int>(std::lround(small_m / 0.1)));
        const float large = range(i, j, static_cast<int>(std::lround(large_m / 0.1)));
        float expected;
        if (std::isnan(small)) {
          expected = small;
        } else if (small > config.lethal_step_m) {
          expected = mapping::kLethalCost;
        } else {
          const double s = std::min(1.0, small / config.small.full_cost_difference_m);
          const double l =
              std::isnan(large) ? s : std::min(1.0, large / config.large.full_cost_difference_m);
          expected = static_cast<float>(config.small.weight * s + config.large.weight * l);
        }
        const float got = cost[g.window.index(g.window.at(i, j))];
        differ += !(got == expected || (std::isnan(got) && std::isnan(expected)));
        unknown += std::isnan(expected);
        lethal += std::isinf(expected);
      }
    }
    EXPECT_EQ(differ, 0);
    EXPECT_GT(unknown, 20);  // the grid's unknown cells reach the squares around them
    EXPECT_GT(lethal, 100);  // its spikes and steps
  }
}

}  // namespace
}  // namespace crossbench::test
