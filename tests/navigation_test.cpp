// Planning and path following: A* against Dijkstra, lethal cells and one-way cells, and the
// follower driving the simulated rover along straight and curved paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "navigation/grid_astar.hpp"
#include "navigation/ompl_planner.hpp"
#include "navigation/path_follower.hpp"
#include "navigation/planning_grid.hpp"
#include "navigation/prior_route.hpp"
#include "sim/random_stream.hpp"
#include "tests/test_support.hpp"

namespace crossbench::test {
namespace {

using mapping::CellIndex;
using navigation::CostMap;
using navigation::kLethal;

CostMap random_map(std::uint64_t seed, int cells, double lethal_fraction) {
  CostMap map(mapping::GridWindow(0.1, cells, Eigen::Vector2d::Zero()));
  const sim::RandomStream random(seed, "test.costs");
  const auto& w = map.window();
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      const std::uint64_t k = static_cast<std::uint64_t>(j) * cells + i;
      const bool lethal = random.uniform(2 * k) < lethal_fraction;
      map.set(w.at(i, j), lethal ? kLethal : static_cast<float>(2.0 * random.uniform(2 * k + 1)));
    }
  }
  return map;
}

TEST(PlanningGrid, PoolsTheHighestSeenHeightAndFillsGapsWithTheMeanOfSeenCellsInReach) {
  // A fine map whose storage wraps, with seen, occluded and unknown cells and a hole wider
  // than the fill radius; the coarse grid is checked cell by cell against the definition.
  mapping::HeightGrid fine(mapping::GridWindow(0.05, 80, Eigen::Vector2d::Zero()));
  fine.window.move_origin(CellIndex{fine.window.origin().x + 13, fine.window.origin().y - 7},
                          [](std::size_t) {});
  const sim::RandomStream random(4, "test.planning_grid");
  for (int j = 0; j < 80; ++j) {
    for (int i = 0; i < 80; ++i) {
      const CellIndex c = fine.window.at(i, j);
      const std::size_t k = fine.window.index(c);
      const std::uint64_t n = static_cast<std::uint64_t>(j) * 80 + i;
      fine.height[k] = static_cast<float>(random.uniform(3 * n) - 0.5);
      const double u = random.uniform(3 * n + 1);
      const bool hole = std::abs(i - 50) < 12 && std::abs(j - 30) < 12;  // 1.2 m across
      fine.state[k] = hole || u < 0.5 ? mapping::HeightState::kUnknown
                      : u < 0.6       ? mapping::HeightState::kOccluded
                                      : mapping::HeightState::kKnown;
    }
  }
  const navigation::PlanningGridConfig config{0.1, 0.3};  // three cells
  const mapping::HeightGrid coarse = navigation::planning_grid(fine, config);
  const mapping::GridWindow& cw = coarse.window;
  ASSERT_EQ(cw.cells(), 40);
  // Pooling by definition: the highest seen fine cell whose centre lies in the coarse cell.
  std::vector<float> pooled(cw.cell_count(), -1e9f);
  std::vector<bool> seen(cw.cell_count(), false);
  for (int j = 0; j < 80; ++j) {
    for (int i = 0; i < 80; ++i) {
      const CellIndex f = fine.window.at(i, j);
      if (fine.state[fine.window.index(f)] != mapping::HeightState::kKnown) continue;
      const Eigen::Vector2d p = fine.window.centre_of(f);
      const CellIndex c = cw.cell_of(p.x(), p.y());
      if (!cw.contains(c)) continue;
      pooled[cw.index(c)] = std::max(pooled[cw.index(c)], fine.height[fine.window.index(f)]);
      seen[cw.index(c)] = true;
    }
  }
  int filled = 0, left_unknown = 0;
  for (int j = 0; j < 40; ++j) {
    for (int i = 0; i < 40; ++i) {
      const CellIndex c = cw.at(i, j);
      const std::size_t k = cw.index(c);
      if (seen[k]) {
        EXPECT_EQ(coarse.state[k], mapping::HeightState::kKnown);
        EXPECT_EQ(coarse.height[k], pooled[k]);
        continue;
      }
      double sum = 0.0;
      int n = 0;
      for (int dy = -3; dy <= 3; ++dy) {
        for (int dx = -3; dx <= 3; ++dx) {
          const CellIndex q{c.x + dx, c.y + dy};
          if (dx * dx + dy * dy > 9 || !cw.contains(q) || !seen[cw.index(q)]) continue;
          sum += pooled[cw.index(q)];
          ++n;
        }
      }
      if (n == 0) {
        EXPECT_EQ(coarse.state[k], mapping::HeightState::kUnknown) << i << "," << j;
        ++left_unknown;
      } else {
        EXPECT_EQ(coarse.state[k], mapping::HeightState::kOccluded) << i << "," << j;
        EXPECT_NEAR(coarse.height[k], sum / n, 1e-6) << i << "," << j;
        ++filled;
      }
    }
  }
  EXPECT_GT(filled, 20);       // gaps between seen cells, and the hole's rim
  EXPECT_GT(left_unknown, 4);  // the hole's middle: nothing seen within 0.3 m
}

TEST(CostMap, InflationAndCautionFollowTheDistanceToTheNearestHazard) {
  // Lethal blobs, lone lethal cells and one-way cells on a window whose storage wraps; each
  // cell is checked against the definitions by brute force over every hazard.
  mapping::GridWindow w(0.1, 60, Eigen::Vector2d::Zero());
  w.move_origin(CellIndex{w.origin().x - 17, w.origin().y + 9}, [](std::size_t) {});
  CostMap map(w);
  const sim::RandomStream random(8, "test.inflation");
  std::vector<CellIndex> lethal, hazards;
  for (int j = 0; j < 60; ++j) {
    for (int i = 0; i < 60; ++i) {
      const CellIndex c = w.at(i, j);
      const double u = random.uniform(static_cast<std::uint64_t>(j) * 60 + i);
      const bool blob = (i - 20) * (i - 20) + (j - 30) * (j - 30) < 25;
      if (blob || u < 0.01) {
        map.set(c, kLethal, 0);
        lethal.push_back(c);
        hazards.push_back(c);
      } else if (u < 0.02) {
        map.set(c, 0.25f, 0x0F);  // one way only
        hazards.push_back(c);
      } else {
        map.set(c, 0.25f);
      }
    }
  }
  const double inflation = 0.15, caution = 0.6;
  const float extra = 1.0f;
  map.inflate(inflation);
  map.add_caution(caution, extra);
  const auto distance = [&](CellIndex c, const std::vector<CellIndex>& to) {
    double best = 1e9;
    for (const CellIndex& h : to) best = std::min(best, std::hypot(h.x - c.x, h.y - c.y) * 0.1);
    return best;
  };
  // The inflated cells are lethal, so hazards too: caution is measured from them.
  int lethal_cells = 0, cautious_cells = 0;
  for (int j = 0; j < 60; ++j) {
    for (int i = 0; i < 60; ++i) {
      const CellIndex c = w.at(i, j);
      if (distance(c, lethal) <= inflation + 1e-9) hazards.push_back(c);
    }
  }
  for (int j = 0; j < 60; ++j) {
    for (int i = 0; i < 60; ++i) {
      const CellIndex c = w.at(i, j);
      if (distance(c, lethal) <= inflation + 1e-9) {
        EXPECT_EQ(map.cost(c), kLethal) << i << "," << j;
        ++lethal_cells;
        continue;
      }
      const double d = distance(c, hazards);
      const double expected = 0.25 + (d < caution ? extra * (1.0 - d / caution) : 0.0);
      EXPECT_NEAR(map.cost(c), expected, 1e-5) << i << "," << j;
      cautious_cells += d < caution;
    }
  }
  EXPECT_GT(lethal_cells, 150);
  EXPECT_GT(cautious_cells, 1000);
}

TEST(GridAStar, FindsDijkstrasCostWhileExpandingFewerNodes) {
  std::size_t astar_expanded = 0, dijkstra_expanded = 0;
  int planned = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    CostMap map = random_map(seed, 80, 0.2);
    const auto& w = map.window();
    const CellIndex start = w.at(3, 5), goal = w.at(75, 70);
    map.set(start, 0.f);
    map.set(goal, 0.f);
    const auto a = navigation::plan_grid_path(map, start, goal);
    const auto d = navigation::plan_grid_path(map, start, goal, {.dijkstra = true});
    ASSERT_EQ(a.has_value(), d.has_value()) << seed;
    if (!a) continue;
    ++planned;
    EXPECT_NEAR(a->cost, d->cost, 1e-9) << seed;
    EXPECT_LE(a->expanded, d->expanded) << seed;
    astar_expanded += a->expanded;
    dijkstra_expanded += d->expanded;
    for (const CellIndex& c : a->cells) EXPECT_FALSE(std::isinf(map.cost(c))) << seed;
    EXPECT_EQ(a->cells.front(), start);
    EXPECT_EQ(a->cells.back(), goal);
  }
  EXPECT_GE(planned, 8);
  // The octile heuristic assumes free ground; with costs of 0-2 per metre it still saves a
  // good part of the search.
  EXPECT_LT(astar_expanded, dijkstra_expanded * 9 / 10);
}

TEST(GridAStar, GoesThroughTheGapNeverThroughTheWall) {
  CostMap map(mapping::GridWindow(0.1, 60, Eigen::Vector2d::Zero()));
  const auto& w = map.window();
  for (int j = 0; j < 60; ++j) {
    if (j >= 45 && j < 49) continue;  // the gap
    map.set(w.at(30, j), kLethal);
  }
  const auto path = navigation::plan_grid_path(map, w.at(5, 10), w.at(55, 10));
  ASSERT_TRUE(path);
  bool through_gap = false;
  for (const CellIndex& c : path->cells) {
    EXPECT_FALSE(std::isinf(map.cost(c)));
    if (c.x == w.at(30, 0).x) through_gap = c.y >= w.at(0, 45).y && c.y < w.at(0, 49).y;
  }
  EXPECT_TRUE(through_gap);
  // Walled off completely: no path at all.
  for (int j = 45; j < 49; ++j) map.set(w.at(30, j), kLethal);
  EXPECT_FALSE(navigation::plan_grid_path(map, w.at(5, 10), w.at(55, 10)));
}

TEST(GridAStar, NeverLeavesTheOperatingArea) {
  // A wall across the window with its gap beyond the mission's area (past the terrain's
  // edge, say): the plan through the gap exists until the area rules the gap out.
  CostMap map(mapping::GridWindow(0.1, 60, Eigen::Vector2d::Zero()));
  const auto& w = map.window();
  for (int j = 0; j < 55; ++j) map.set(w.at(30, j), kLethal);  // the gap: rows 55-59
  const CellIndex start = w.at(5, 10), goal = w.at(55, 10);
  const auto around = navigation::plan_grid_path(map, start, goal);
  ASSERT_TRUE(around);
  const Eigen::Vector2d lo = w.centre_of(w.at(0, 0)), hi = w.centre_of(w.at(59, 50));
  bool left_area = false;
  for (const CellIndex& c : around->cells) left_area = left_area || w.centre_of(c).y() > hi.y();
  EXPECT_TRUE(left_area);
  map.keep_inside(lo, hi);
  EXPECT_FALSE(navigation::plan_grid_path(map, start, goal));
  for (int j = 0; j < 60; ++j) {  // inside the area nothing changed; outside is lethal
    EXPECT_EQ(std::isinf(map.cost(w.at(10, j))), j > 50) << j;
  }
}

TEST(GridAStar, OneWayCellsArePassedOnlyTheirWay) {
  // A band across the map that may be entered heading south only (a step down, seen from
  // the north): from the south the planner must find the detour round its end.
  CostMap map(mapping::GridWindow(0.1, 60, Eigen::Vector2d::Zero()));
  const auto& w = map.window();
  constexpr std::uint8_t kSouthOnly = 1 << 6;
  for (int i = 0; i < 50; ++i) map.set(w.at(i, 30), 0.f, kSouthOnly);
  const CellIndex south = w.at(10, 10), north = w.at(10, 50);
  const auto down = navigation::plan_grid_path(map, north, south);
  const auto up = navigation::plan_grid_path(map, south, north);
  ASSERT_TRUE(down && up);
  EXPECT_NEAR(down->length_m, 4.0, 1e-9);  // straight down through the band
  // Round its end, 40 cells east and back: two octile legs of 4 x 2 m, 9.66 m.
  EXPECT_NEAR(up->length_m, 2 * (2.0 * std::sqrt(2.0) + 2.0), 1e-9);
  for (const CellIndex& c : up->cells) EXPECT_FALSE(c.y == w.at(0, 30).y && c.x < w.at(50, 0).x);
}

// A ramp across an 8 x 8 m map, y in [-1, 1], steeper than the roll limit: crossable heading
// north or south only. From (-2.5, -3) to (2.5, 3) the straight line crosses it at 50 deg.
CostMap ramp_map(bool one_way) {
  CostMap map(mapping::GridWindow(0.1, 80, Eigen::Vector2d::Zero()));
  const auto& w = map.window();
  constexpr std::uint8_t kNorthSouth = (1 << 2) | (1 << 6);
  for (int j = 0; j < 80; ++j) {
    for (int i = 0; i < 80; ++i) {
      const double y = w.centre_of(w.at(i, j)).y();
      map.set(w.at(i, j), 0.f, one_way && std::abs(y) <= 1.0 ? kNorthSouth : 0xFF);
    }
  }
  return map;
}

TEST(GridAStar, WithFreeTurnsTheHeadingSearchFindsTheGridSearchsCost) {
  // Every heading allowed and turns free: every 8-connected path can be driven, so keeping
  // the heading as state must not change the optimum.
  int planned = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    CostMap map = random_map(seed, 60, 0.2);
    const auto& w = map.window();
    const CellIndex start = w.at(3, 5), goal = w.at(55, 50);
    map.set(start, 0.f);
    map.set(goal, 0.f);
    const auto grid = navigation::plan_grid_path(map, start, goal);
    const auto turned = navigation::plan_heading_path(map, start, 3, goal, 0.0);
    ASSERT_EQ(grid.has_value(), turned.has_value()) << seed;
    if (!grid) continue;
    ++planned;
    EXPECT_NEAR(turned->cost, grid->cost, 1e-9) << seed;
    EXPECT_EQ(turned->cells.front(), start);
    EXPECT_EQ(turned->cells.back(), goal);
  }
  EXPECT_GE(planned, 4);
}

TEST(GridAStar, TheHeadingSearchNeverTurnsThroughAForbiddenHeading) {
  // The ramp that may be driven heading north or south only, crossed from (-2.5, -3) to
  // (2.5, 3) by a robot facing north-east. The 8-connected path climbs it heading north but
  // turns north-east in its last row, on the ramp; the heading search leaves it heading
  // north and turns beyond.
  const CostMap map = ramp_map(true);
  const auto& w = map.window();
  const CellIndex start = w.cell_of(-2.5, -3.0), goal = w.cell_of(2.5, 3.0);
  const auto grid = navigation::plan_grid_path(map, start, goal);
  ASSERT_TRUE(grid);
  EXPECT_TRUE(navigation::turns_through_forbidden(map, grid->cells, 1));
  const auto turned = navigation::plan_heading_path(map, start, 1, goal, 0.2);
  ASSERT_TRUE(turned);
  EXPECT_FALSE(navigation::turns_through_forbidden(map, turned->cells, 1));
  EXPECT_EQ(turned->cells.front(), start);
  EXPECT_EQ(turned->cells.back(), goal);
  EXPECT_GE(turned->cost, grid->cost);
  for (std::size_t i = 1; i < turned->cells.size(); ++i) {
    const CellIndex a = turned->cells[i - 1], b = turned->cells[i];
    const bool on_ramp = std::abs(w.centre_of(a).y()) <= 1.0 || std::abs(w.centre_of(b).y()) <= 1.0;
    if (on_ramp) {
      EXPECT_TRUE(a.x == b.x && b.y == a.y + 1) << i;  // north, one row at a time
    }
  }
  // A robot on the ramp facing east may not turn there at all: no path.
  EXPECT_FALSE(navigation::plan_heading_path(map, w.cell_of(0.0, 0.0), 0, goal, 0.2));
}

// A 40 m prior map at 1 m cells, flat, with a ridge 0.6 m high and 4 m wide across it at
// x = -2..2, from the south edge up to y = `ridge_to_y`.
mapping::HeightGrid ridge_prior(double ridge_to_y) {
  mapping::HeightGrid prior(mapping::GridWindow(1.0, 40, Eigen::Vector2d::Zero()));
  const auto& w = prior.window;
  w.for_each_position([&](int i, int j, std::size_t s) {
    const Eigen::Vector2d c = w.centre_of(w.at(i, j));
    prior.height[s] = std::abs(c.x()) < 2.0 && c.y() < ridge_to_y ? 0.6f : 0.f;
    prior.state[s] = mapping::HeightState::kKnown;
  });
  return prior;
}

TEST(PriorRoute, GoesThroughTheRidgesGapAndNeverOverIt) {
  const navigation::PriorRoute prior(ridge_prior(10.0), mapping::CrossabilityLimits{},
                                     navigation::CostMapConfig{});
  const Eigen::Vector2d from(-15, -10), goal(15, -10);
  const auto route = prior.route(from, goal);
  ASSERT_TRUE(route);
  EXPECT_EQ(route->front(), from);
  EXPECT_EQ(route->back(), goal);
  bool through_gap = false;
  for (const Eigen::Vector2d& p : *route) {
    EXPECT_FALSE(std::abs(p.x()) < 2.0 && p.y() < 10.0) << p.transpose();
    through_gap = through_gap || (std::abs(p.x()) < 2.0 && p.y() > 10.0);
  }
  EXPECT_TRUE(through_gap);
  // The ridge across the whole map: no way; a goal off the map: no route.
  const navigation::PriorRoute closed(ridge_prior(100.0), mapping::CrossabilityLimits{},
                                      navigation::CostMapConfig{});
  EXPECT_FALSE(closed.route(from, goal));
  EXPECT_FALSE(prior.route(from, Eigen::Vector2d(50, 0)));
}

// Headings (0..7) in which the path moves while on the ramp.
std::set<int> headings_on_ramp(const navigation::OmplPath& path) {
  std::set<int> seen;
  for (std::size_t i = 1; i < path.poses.size(); ++i) {
    const Eigen::Vector3d a = path.poses[i - 1], b = path.poses[i];
    if (std::abs(a.y()) > 1.0 || std::abs(b.y()) > 1.0) continue;
    if ((b - a).head<2>().norm() < 1e-6) continue;
    seen.insert(navigation::heading_bin(std::atan2(b.y() - a.y(), b.x() - a.x())));
  }
  return seen;
}

// Poses a tenth of a metre apart from `from` to `to`, each heading along the line.
std::vector<Eigen::Vector3d> straight_poses(const Eigen::Vector2d& from,
                                            const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  const int n = static_cast<int>(std::lround(d.norm() / 0.1));
  std::vector<Eigen::Vector3d> poses;
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = from + d * (static_cast<double>(i) / n);
    poses.emplace_back(p.x(), p.y(), std::atan2(d.y(), d.x()));
  }
  return poses;
}

TEST(OmplPlanner, APathsCostIsItsLengthTimesOnePlusTheCostAndNoneWhereItMayNotGo) {
  CostMap map = ramp_map(true);  // |y| <= 1 may be driven north or south only
  const auto& w = map.window();
  w.for_each_position([&](int, int, std::size_t k) {
    map.set_stored(k, 0.5f, map.allows(w.cell_at_storage(k), 0) ? 0xFF : (1 << 2) | (1 << 6));
  });
  const auto along = navigation::ompl_path_cost(map, straight_poses({-2, -3}, {2, -3}));
  ASSERT_TRUE(along);
  EXPECT_NEAR(*along, 4.0 * 1.5, 1e-6);
  // Up the one-way band, as it allows, and across it, as it does not.
  const auto up = navigation::ompl_path_cost(map, straight_poses({0, -2}, {0, 2}));
  ASSERT_TRUE(up);
  EXPECT_NEAR(*up, 4.0 * 1.5, 1e-6);
  EXPECT_FALSE(navigation::ompl_path_cost(map, straight_poses({-2, 0}, {2, 0})));
  // Through a lethal cell.
  map.set(w.cell_of(0.0, -3.0), navigation::kLethal);
  EXPECT_FALSE(navigation::ompl_path_cost(map, straight_poses({-2, -3}, {2, -3})));
}

TEST(OmplPlanner, CrossesARampOnlyAlongItsSlope) {
  const Eigen::Vector3d start(-2.5, -3.0, 0.0);
  const Eigen::Vector2d goal(2.5, 3.0);
  using navigation::OmplMotion;
  using navigation::OmplPlannerType;
  const std::pair<OmplPlannerType, OmplMotion> cases[] = {
      {OmplPlannerType::kRrtStar, OmplMotion::kSkidSteer},
      {OmplPlannerType::kInformedRrtStar, OmplMotion::kSkidSteer},
      {OmplPlannerType::kBitStar, OmplMotion::kSkidSteer},
      {OmplPlannerType::kRrtStar, OmplMotion::kDubins}};
  const CostMap ramp = ramp_map(true), open = ramp_map(false);
  const auto& w = ramp.window();
  // The grid A*'s optimum on the one-way map: up the ramp heading north, diagonals beside it.
  const auto grid = navigation::plan_grid_path(ramp, w.cell_of(start.x(), start.y()),
                                               w.cell_of(goal.x(), goal.y()));
  ASSERT_TRUE(grid);
  for (const auto& [type, motion] : cases) {
    SCOPED_TRACE(static_cast<int>(type) * 10 + static_cast<int>(motion));
    navigation::OmplPlannerConfig config;
    config.type = type;
    config.motion = motion;
    // Dubins RRT* finds its neighbours by a linear scan (the Dubins distance is no metric),
    // so its iterations grow dearer with the tree: 1000 of them.
    config.iterations = motion == OmplMotion::kDubins ? 1000 : 3000;
    const auto constrained = navigation::plan_ompl_path(ramp, start, goal, config);
    ASSERT_TRUE(constrained);
    EXPECT_LE(constrained->iterations, config.iterations + 1);
    EXPECT_LE((constrained->poses.back().head<2>() - goal).norm(), config.goal_tolerance_m + 1e-9);
    for (int k : headings_on_ramp(*constrained)) EXPECT_TRUE(k == 2 || k == 6) << k;
    // Near the optimum: asymptotically optimal planners after their iterations, against an
    // 8-connected grid whose own paths run up to 8 % long.
    EXPECT_LT(constrained->cost, 1.25 * grid->cost);
    // Where every heading is allowed the same planner cuts across: the check above can fail.
    const auto free = navigation::plan_ompl_path(open, start, goal, config);
    ASSERT_TRUE(free);
    const std::set<int> across = headings_on_ramp(*free);
    EXPECT_TRUE(std::any_of(across.begin(), across.end(), [](int k) { return k != 2 && k != 6; }));
    EXPECT_LT(free->cost, constrained->cost);
  }
}

// The follower on the simulated rover, steering on its odometry.
class FollowerDriver : public robot::Autonomy {
 public:
  explicit FollowerDriver(std::vector<Eigen::Vector2d> path) : follower_(config()) {
    follower_.set_path(std::move(path));
  }
  static navigation::FollowerConfig config() {
    navigation::FollowerConfig c;
    c.goal_tolerance_m = 0.15;  // inside the mission's 0.3 m, so that the verdict sees it
    return c;
  }
  std::string name() const override { return "follower"; }
  void start(const robot::MissionGoal&) override {}
  void on_odometry(const robot::Odometry& o) override { odom_ = o; }
  robot::DriveCommand command(robot::TimeNs) override {
    const Eigen::Vector3d pose(odom_.T_odom_base.translation().x(),
                               odom_.T_odom_base.translation().y(), yaw_of(odom_.T_odom_base));
    return follower_.command(pose);
  }

 private:
  navigation::PathFollower follower_;
  robot::Odometry odom_;
};

class TrackLog : public sim::SimulatorObserver {
 public:
  void on_sample(const sim::TrajectorySample& s) override {
    xy.push_back(s.T_world_base.translation().head<2>());
  }
  std::vector<Eigen::Vector2d> xy;
};

double distance_to_path(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& path) {
  double best = 1e9;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d a = path[i], b = path[i + 1];
    const double u = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + u * (b - a) - p).norm());
  }
  return best;
}

void follow(const std::vector<Eigen::Vector2d>& path, double max_cross_track_m) {
  const auto rover = load_rover();
  const sim::World world = sim::World::build(world_with(sim::FlatTerrain{}, 30.0), 1);
  sim::SimulatorConfig config;
  config.mission.time_limit_s = 30.0;
  config.mission.waypoints = {path.back()};
  config.mission.tolerance_m = 0.3;
  sim::Simulator simulator(world, rover, config);
  FollowerDriver driver(path);
  TrackLog log;
  const sim::RunOutcome outcome = simulator.run(driver, &log, nullptr);
  EXPECT_EQ(outcome.reason, sim::EndReason::kGoalReached);
  double worst = 0.0;
  for (const auto& p : log.xy) worst = std::max(worst, distance_to_path(p, path));
  EXPECT_LT(worst, max_cross_track_m);
}

// The skid-steer paths from `start` to `goal` of RRT*, Informed RRT* and BIT*, each with its
// planner's type as a number.
std::vector<std::pair<int, navigation::OmplPath>> paths_of_each_planner(
    const CostMap& map, const Eigen::Vector3d& start, const Eigen::Vector2d& goal) {
  using navigation::OmplPlannerType;
  std::vector<std::pair<int, navigation::OmplPath>> paths;
  for (const auto type :
       {OmplPlannerType::kRrtStar, OmplPlannerType::kInformedRrtStar, OmplPlannerType::kBitStar}) {
    navigation::OmplPlannerConfig config;
    config.type = type;
    auto path = navigation::plan_ompl_path(map, start, goal, config);
    EXPECT_TRUE(path) << static_cast<int>(type);
    if (path) paths.emplace_back(static_cast<int>(type), std::move(*path));
  }
  return paths;
}

TEST(OmplPlanner, OneWayBandIsNotCrossedAgainstItsWay) {
  // |y| <= 1 may be driven south only, as a step is driven down, but for a gap at x >= 3
  // that may be crossed either way, as a ramp beside the step: from the south, the way
  // north goes round by the gap.
  CostMap map = ramp_map(false);
  const auto& w = map.window();
  const auto in_band = [](const Eigen::Vector2d& p) {
    return std::abs(p.y()) <= 1.0 && p.x() < 3.0;
  };
  w.for_each_position([&](int, int, std::size_t k) {
    map.set_stored(
        k, 0.f,
        in_band(w.centre_of(w.cell_at_storage(k))) ? std::uint8_t{1 << 6} : std::uint8_t{0xFF});
  });
  const Eigen::Vector3d start(-2.5, -3.0, 0.0);
  const Eigen::Vector2d goal(-2.5, 3.0);
  for (const auto& [type, path] : paths_of_each_planner(map, start, goal)) {
    std::printf("type %d: a path of %.2f m\n", type, path.length_m);
    int against = 0;
    for (std::size_t i = 1; i < path.poses.size(); ++i) {
      const Eigen::Vector2d a = path.poses[i - 1].head<2>(), b = path.poses[i].head<2>();
      if (b.y() > a.y() + 1e-6 && (in_band(a) || in_band(b))) ++against;
    }
    EXPECT_EQ(against, 0) << type;
    EXPECT_TRUE(navigation::ompl_path_cost(map, path.poses)) << type;
  }
}

// An 18 cm step along x = 0, its top to the west, for y < 2.5, and north of it a gentle slope
// between the same levels (3.4 deg, climbable at any heading): the step world's edge.
mapping::HeightGrid step_edge_heights() {
  mapping::HeightGrid g(mapping::GridWindow(0.1, 100, Eigen::Vector2d::Zero()));
  g.window.for_each_position([&](int, int, std::size_t k) {
    const Eigen::Vector2d p = g.window.centre_of(g.window.cell_at_storage(k));
    g.height[k] = p.y() < 2.5
                      ? (p.x() < 0.0 ? 0.18f : 0.f)
                      : static_cast<float>(0.18 * std::clamp((1.5 - p.x()) / 3.0, 0.0, 1.0));
    g.state[k] = mapping::HeightState::kKnown;
  });
  return g;
}

TEST(OmplPlanner, NeverClimbsAStepAtAShallowAngleFromAlongIt) {
  const mapping::HeightGrid heights = step_edge_heights();
  const mapping::CrossabilityLimits limits;
  mapping::CrossabilityMap crossability(heights.window, limits);
  crossability.update_all(heights);
  // Pessimistic: the headings that the window's edge leaves unknown are no way round.
  navigation::CostMapConfig careful;
  careful.unknown = navigation::UnknownPolicy::kPessimistic;
  CostMap map = navigation::build_cost_map(heights, crossability, careful);
  // Driven north along the edge, the rover straddles it within its roll limit: the bin at
  // 90 deg allows the edge's cells, as the bin at 180 deg (up the step) does not.
  const CellIndex edge = heights.window.cell_of(0.05, -1.0);
  ASSERT_TRUE(map.allows(edge, 2));
  ASSERT_FALSE(map.allows(edge, 4));
  // A segment at 104 deg lies in the 90 deg bin yet climbs the step: once the map knows its
  // steps apart from its slopes, it is not drivable; one due north beside the edge still is.
  const auto shallow = straight_poses({0.5, -3.0}, {-0.5, 1.0});
  const auto beside = straight_poses({0.5, -3.0}, {0.5, 1.0});
  EXPECT_TRUE(navigation::ompl_path_cost(map, shallow));
  mapping::CrossabilityMap steps(heights.window, navigation::steps_only(limits));
  steps.update_all(heights);
  map.set_step_free(steps);
  EXPECT_FALSE(navigation::ompl_path_cost(map, shallow));
  EXPECT_TRUE(navigation::ompl_path_cost(map, beside));

  // From the foot of the step to its top: every planner goes round by the slope.
  const Eigen::Vector3d start(2.0, -3.5, M_PI / 2);
  const Eigen::Vector2d goal(-2.0, -1.0);
  for (const auto& [type, path] : paths_of_each_planner(map, start, goal)) {
    double lowest_crossing = 1e9;
    for (std::size_t i = 1; i < path.poses.size(); ++i) {
      const Eigen::Vector2d a = path.poses[i - 1].head<2>(), b = path.poses[i].head<2>();
      if (a.x() > 0.0 && b.x() <= 0.0)
        lowest_crossing =
            std::min(lowest_crossing, a.y() + (b.y() - a.y()) * a.x() / (a.x() - b.x()));
    }
    std::printf("type %d: a path of %.2f m, crossing x = 0 westwards at y = %.2f m\n", type,
                path.length_m, lowest_crossing);
    EXPECT_GE(lowest_crossing, 2.5) << type;
  }
}

TEST(PathFollower, TracksAStraightPath) {
  // 5 m ahead; the rover is 0.6 m wide, so 5 cm off the line is a tight tolerance.
  follow({{0.0, 0.0}, {5.0, 0.0}}, 0.05);
}

TEST(PathFollower, TracksACurvedPath) {
  // A quarter circle of 2 m radius after a straight metre. Pure pursuit cuts a curve by
  // about lookahead^2 / (8 R) = 2 cm; 15 cm leaves room for the tyres' scrub.
  std::vector<Eigen::Vector2d> path{{0.0, 0.0}, {1.0, 0.0}};
  for (int k = 1; k <= 18; ++k) {
    const double a = k * M_PI / 36.0;
    path.emplace_back(1.0 + 2.0 * std::sin(a), 2.0 - 2.0 * std::cos(a));
  }
  follow(path, 0.15);
}

}  // namespace
}  // namespace crossbench::test
