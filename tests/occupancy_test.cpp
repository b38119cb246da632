// The occupancy grids against worlds whose maps are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mapping/occupancy_table.hpp"
#include "tests/mapping_support.hpp"

namespace crossbench::test {
namespace {

using mapping::CellIndex;
using mapping::CellState;
using mapping::OccupancyTable;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(OccupancyTable, LookupsMatchFormula1WithinOneQuantizationStep) {
  const OccupancyTable table(0.7, 0.4, 0.05, 0.97);
  const double step = 1.0 / (OccupancyTable::kLevels - 1);
  for (int q = 0; q < OccupancyTable::kLevels; ++q) {
    const double p = OccupancyTable::probability(static_cast<mapping::OccupancyLevel>(q));
    const auto expect = [&](double measurement) {
      return std::clamp(OccupancyTable::fuse(p, measurement), 0.05, 0.97);
    };
    // Half a step from rounding the result, half from rounding the clamps.
    EXPECT_NEAR(OccupancyTable::probability(table.hit(static_cast<mapping::OccupancyLevel>(q))),
                expect(0.7), step)
        << "q " << q;
    EXPECT_NEAR(OccupancyTable::probability(table.pass(static_cast<mapping::OccupancyLevel>(q))),
                expect(0.4), step)
        << "q " << q;
  }
  // The formula itself: an unknown cell takes the measurement; two hits compound.
  EXPECT_DOUBLE_EQ(OccupancyTable::fuse(0.5, 0.7), 0.7);
  EXPECT_NEAR(OccupancyTable::fuse(0.7, 0.7), 0.49 / (0.49 + 0.09), 1e-12);
  EXPECT_EQ(OccupancyTable::probability(OccupancyTable::kUnknown), 0.5);
}

TEST(OccupancyTable, ChangeAndFuseReproduceALocalCellsHistory) {
  const OccupancyTable table(0.7, 0.4, 0.05, 0.97);
  mapping::OccupancyLevel local = OccupancyTable::kUnknown;
  for (int i = 0; i < 3; ++i) local = table.hit(local);
  // A composite cell that had seen nothing learns what the local cell learnt.
  const auto composite =
      table.fuse(OccupancyTable::kUnknown, table.change(OccupancyTable::kUnknown, local));
  EXPECT_NEAR(OccupancyTable::probability(composite), OccupancyTable::probability(local), 0.01);
  EXPECT_EQ(table.change(local, local), OccupancyTable::kUnknown);  // nothing new
}

TEST(GridWindow, ScrollingKeepsCellsThatStayAndResetsThoseThatLeave) {
  mapping::GridWindow w(1.0, 10, Eigen::Vector2d(0.5, 0.5));
  std::vector<int> value(w.cell_count(), 0);
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 10; ++i)
      value[w.index(w.at(i, j))] = 100 * w.at(i, j).x + w.at(i, j).y + 10000;
  }
  std::vector<std::size_t> reset;
  ASSERT_TRUE(w.move_to(Eigen::Vector2d(3.5, -1.5), [&](std::size_t i) {
    value[i] = 0;
    reset.push_back(i);
  }));
  EXPECT_EQ(reset.size(), 3u * 10 + 2 * 10 - 3 * 2);  // three columns and two rows leave
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 10; ++i) {
      const CellIndex c = w.at(i, j);
      const bool was_inside = c.x >= -5 && c.x <= 4 && c.y >= -5 && c.y <= 4;
      EXPECT_EQ(value[w.index(c)], was_inside ? 100 * c.x + c.y + 10000 : 0);
      EXPECT_EQ(w.cell_at_storage(w.index(c)), c);
    }
  }
}

TEST(GridWindow, EveryStorageIndexMapsBackToItsCell) {
  // Composite-sized and odd windows, scrolled so that storage wraps in both axes: every map
  // update that walks a list of changed storage indices relies on it.
  for (const int cells : {7, 480, 2001, 2000}) {
    mapping::GridWindow w(0.05, cells, Eigen::Vector2d(1.0, -2.0));
    w.move_origin(CellIndex{w.origin().x + cells / 3, w.origin().y - cells / 5},
                  [](std::size_t) {});
    int wrong = 0;
    for (std::size_t k = 0; k < w.cell_count(); ++k) {
      const CellIndex c = w.cell_at_storage(k);
      wrong += !w.contains(c) || w.index(c) != k;
    }
    EXPECT_EQ(wrong, 0) << cells << " cells";
  }
}

// The report's world: carton boxes on a flat floor, the spiral scanner on a rover that
// turns on the spot. At 750 rpm the nod moves 9 deg per revolution, so a parked scanner sees
// the floor and the box tops in rings 9 deg apart; turning shifts the rings by 9 deg per turn
// of relative azimuth, so one turn in 48 nod cycles shifts them 0.19 deg per cycle, less than
// a 5 cm cell at the boxes' range. The mast stands 0.25 m ahead of the turning centre, so the
// sensor moves on a circle.
struct Box {
  Eigen::Vector2d centre;
  Eigen::Vector3d size;
};
const std::vector<Box> kBoxes = {
    {{2.5, 0.5}, {0.6, 0.4, 0.4}}, {{-1.5, 2.5}, {0.5, 0.5, 0.5}}, {{0.5, -3.0}, {0.8, 0.4, 0.3}}};

// Matte carton returns an echo up to 86 deg of incidence: the box tops are seen at 8-12 deg
// below the horizontal. (With the default 80 deg the far box's top would return nothing,
// the report's critical-angle failure, and its cells would be occluded, not occupied.)
sim::WorldConfig carton_world() {
  sim::WorldConfig w = world_with(sim::FlatTerrain{}, 20.0, 0.1);
  w.materials.push_back(sim::Material{"carton", 0.6, 0.1, 0.7, 86 * kDeg});
  for (const Box& b : kBoxes) {
    sim::ObjectConfig o;
    o.material = "carton";
    o.box_size = b.size;
    o.position = Eigen::Vector3d(b.centre.x(), b.centre.y(), 0.0);
    w.objects.push_back(o);
  }
  return w;
}

// Does the segment from `a` to `b` pass through the box (slab test)?
bool blocked_by(const Box& box, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d lo(box.centre.x() - box.size.x() / 2, box.centre.y() - box.size.y() / 2, 0);
  const Eigen::Vector3d hi(box.centre.x() + box.size.x() / 2, box.centre.y() + box.size.y() / 2,
                           box.size.z());
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = b[k] - a[k];
    if (std::abs(d) < 1e-12) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d, tb = (hi[k] - a[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

double distance_to_footprint(const Box& box, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = ((p - box.centre).cwiseAbs() - box.size.head<2>() / 2).cwiseMax(0.0);
  return d.norm();
}

struct CartonMaps {
  CartonMaps() : rig(carton_world(), spiral()) {
    maps = std::make_unique<mapping::MapBuilder>(mapping::MappingConfig{}, rig.rover,
                                                 std::vector{rig.mount()}, Eigen::Vector2d::Zero());
    const auto path = rig.feed_turning(*maps, 0, 0, kAxleHeight, 48 * 0.8, 1.0);
    for (std::size_t i = 0; i < path.size(); i += path.size() / 64) sensors.push_back(path[i]);
  }
  static sim::laser::LaserConfig spiral() {
    auto c = sim::laser::helpmate_spiral();
    c.mixed_pixels = false;  // a mixed pixel puts a point inside the shadow: not this test
    return c;
  }
  // Is the point at `height` over `p` hidden from every sensor position?
  bool hidden(const Eigen::Vector2d& p, double height) const {
    for (const Box& b : kBoxes) {
      if (distance_to_footprint(b, p) < 1e-9) return false;  // in a box: not a shadow
    }
    const Eigen::Vector3d q(p.x(), p.y(), height);
    for (const Eigen::Vector3d& sensor : sensors) {
      bool blocked = false;
      for (const Box& b : kBoxes) blocked = blocked || blocked_by(b, sensor, q);
      if (!blocked) return false;
    }
    return true;
  }
  // How many of the corner samples of cell c grown by `margin` cells are hidden at `height`.
  int hidden_samples(const mapping::GridWindow& w, CellIndex c, double height, int margin) const {
    const double r = w.resolution();
    int n = 0;
    for (int j = -margin; j <= margin + 1; ++j) {
      for (int i = -margin; i <= margin + 1; ++i) {
        n += hidden(Eigen::Vector2d((c.x + i) * r, (c.y + j) * r), height);
      }
    }
    return n;
  }
  static int samples(int margin) { return (2 * margin + 2) * (2 * margin + 2); }
  ScanRig rig;
  std::unique_ptr<mapping::MapBuilder> maps;
  std::vector<Eigen::Vector3d> sensors;
};

void expect_carton_map(const CartonMaps& m, const mapping::OccupancyGrid& grid, const char* which) {
  const auto& config = m.maps->config().occupancy;
  const mapping::GridWindow& w = grid.window();
  int box_cells = 0, box_occupied = 0, shadow_cells = 0, shadow_occluded = 0, shadow_free = 0;
  int floor_cells = 0, floor_free = 0, floor_wrong = 0;
  const double r = w.resolution();
  for (int y = -100; y < 100; ++y) {
    for (int x = -100; x < 100; ++x) {
      const CellIndex c{x, y};
      const Eigen::Vector2d p = w.centre_of(c);
      const CellState s = grid.state(c, config);
      double to_box = 1e9;
      for (const Box& b : kBoxes) to_box = std::min(to_box, distance_to_footprint(b, p));
      // Box cells: wholly inside a footprint, one cell (two noise sigmas) from its edge.
      bool inside = false;
      for (const Box& b : kBoxes) {
        inside = inside || ((p - b.centre).cwiseAbs() - b.size.head<2>() / 2).maxCoeff() < -1.5 * r;
      }
      if (inside) {
        ++box_cells;
        box_occupied += s == CellState::kOccupied;
        continue;
      }
      if (to_box < 3 * r) continue;  // edges: a range error of 3 sigma moves a point 1.5 cells
      if (m.hidden_samples(w, c, config.clear_height_m, 2) == CartonMaps::samples(2)) {
        ++shadow_cells;
        shadow_occluded += s == CellState::kOccluded;
        shadow_free += s == CellState::kFree;
        continue;
      }
      const double d = p.norm();
      // Floor: seen at floor level from somewhere, two cells from any shadow; beyond the
      // chassis' own shadow on the floor (1.2 m) and within 3.5 m: the floor's echo fades at
      // 4-4.3 m, where the reach model's sqrt(reflectivity * cos(incidence)) meets the range.
      if (d > 1.2 && d < 3.5 && m.hidden_samples(w, c, 0.0, 2) == 0) {
        ++floor_cells;
        floor_free += s == CellState::kFree;
        floor_wrong += s == CellState::kOccupied || s == CellState::kOccluded;
      }
    }
  }
  SCOPED_TRACE(which);
  ASSERT_GT(box_cells, 100);
  EXPECT_EQ(box_occupied, box_cells);
  ASSERT_GT(shadow_cells, 200);
  EXPECT_EQ(shadow_occluded, shadow_cells);
  EXPECT_EQ(shadow_free, 0);
  ASSERT_GT(floor_cells, 5000);
  // No floor cell may look occupied or occluded; a few stay unknown between the spiral's rings.
  EXPECT_EQ(floor_wrong, 0);
  EXPECT_GT(floor_free, 0.95 * floor_cells) << floor_free << " of " << floor_cells;
}

TEST(OccupancyMap, CartonBoxesAreOccupiedTheFloorFreeAndTheirShadowsOccluded) {
  const CartonMaps m;
  expect_carton_map(m, m.maps->local_occupancy().grid(), "local");
  expect_carton_map(m, m.maps->composite_occupancy().grid(), "composite");
  EXPECT_GT(m.maps->projection_stats().self_hits, 1000u);  // the mast and chassis were seen
}

TEST(OccupancyMap, ProjectingTwiceWithoutNewDataLeavesTheCompositeUnchanged) {
  CartonMaps m;
  const auto levels = m.maps->composite_occupancy().grid().levels();
  const auto flags = m.maps->composite_occupancy().grid().flags();
  const auto heights = m.maps->composite_elevation().grid().height;
  m.maps->update_composites();
  m.maps->update_composites();
  EXPECT_EQ(m.maps->composite_occupancy().grid().levels(), levels);
  EXPECT_EQ(m.maps->composite_occupancy().grid().flags(), flags);
  EXPECT_EQ(m.maps->composite_elevation().grid().height, heights);
}

TEST(OccupancyMap, TheRobotsOwnBodyNeverEntersTheMap) {
  const CartonMaps m;
  const auto& grid = m.maps->local_occupancy().grid();
  // The chassis is 0.8 x 0.6 m around the origin; at every heading it stays within 0.5 m.
  for (int y = -10; y < 10; ++y) {
    for (int x = -10; x < 10; ++x) {
      EXPECT_NE(grid.state(CellIndex{x, y}, m.maps->config().occupancy), CellState::kOccupied)
          << x << "," << y;
    }
  }
}

// The local map moves with the robot and drops what falls behind; the composite keeps it.
TEST(OccupancyMap, TheLocalMapFollowsTheRobotAndTheCompositeKeepsWhatItDropped) {
  ScanRig rig(carton_world(), CartonMaps::spiral());
  mapping::MapBuilder maps(mapping::MappingConfig{}, rig.rover, {rig.mount()},
                           Eigen::Vector2d::Zero());
  rig.feed_turning(maps, 0, 0, kAxleHeight, 4 * 0.8, 0.0);
  const auto& config = maps.config().occupancy;
  // An occupied cell of the first carton (x 2.2-2.8, y 0.3-0.7).
  CellIndex box{0, 0};
  bool found = false;
  for (int y = 6; y < 14 && !found; ++y) {
    for (int x = 44; x < 56 && !found; ++x) {
      box = CellIndex{x, y};
      found = maps.local_occupancy().grid().state(box, config) == CellState::kOccupied;
    }
  }
  ASSERT_TRUE(found);
  // 16 m further east the local map (24 m) spans x from 4 to 28 m: the carton is gone.
  rig.feed_turning(maps, 16.0, 0, kAxleHeight, 0.8, 0.0);
  const mapping::GridWindow& local = maps.local_occupancy().grid().window();
  EXPECT_FALSE(local.contains(box));
  EXPECT_TRUE(local.contains(local.cell_of(16.0, 0.0)));
  EXPECT_EQ(maps.composite_occupancy().grid().state(box, config), CellState::kOccupied);
}

TEST(OccupancyMap, PoseUncertaintySpreadsAnUpdateOverTheErrorEllipse) {
  mapping::OccupancyConfig config;
  mapping::LocalOccupancyMap local(config, Eigen::Vector2d::Zero());
  mapping::CompositeOccupancyMap sharp(config, Eigen::Vector2d::Zero());
  mapping::CompositeOccupancyMap blurred(config, Eigen::Vector2d::Zero());
  // One beam from 1 m up onto a post at (3.025, 0.025), 0.5 m high.
  mapping::Beam b;
  b.origin = Eigen::Vector3f(0, 0, 1);
  b.end = Eigen::Vector3f(3.025f, 0.025f, 0.5f);
  b.origin_height = 1.f;
  b.end_height = 0.5f;
  local.insert(std::span(&b, 1));
  mapping::LocalOccupancyMap copy = local;
  sharp.project(local, Eigen::Vector2d::Zero(), Eigen::Matrix3d::Zero());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(0, 0) = cov(1, 1) = 0.1 * 0.1;  // 10 cm: two cells
  blurred.project(copy, Eigen::Vector2d::Zero(), cov);
  const CellIndex hit{60, 0};
  const auto p = [](const mapping::CompositeOccupancyMap& m, CellIndex c) {
    return OccupancyTable::probability(m.grid().level(c));
  };
  EXPECT_NEAR(p(sharp, hit), 0.7, 0.01);
  EXPECT_EQ(p(sharp, CellIndex{60, 2}), 0.5);
  EXPECT_NEAR(p(blurred, hit), 0.7, 0.01);
  EXPECT_GT(p(blurred, CellIndex{60, 2}), 0.55);  // one sigma off: weaker
  EXPECT_LT(p(blurred, CellIndex{60, 2}), p(blurred, CellIndex{60, 1}));
  EXPECT_EQ(p(blurred, CellIndex{60, 6}), 0.5);  // three sigma: untouched
}

}  // namespace
}  // namespace crossbench::test
