#pragma once
// One full 3D scan of each of a scenario's scanners from its start pose, after the rover has
// settled onto the ground for a second: what `scan` writes and `preview` draws.
#include <string>
#include <vector>

#include "sim/world.hpp"
#include "tools/point_cloud_file.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::tools {

struct StartScan {
  std::string sensor;
  double period_s = 0.0;
  std::vector<CloudPoint> measured;  // returns, world frame, status 1
  // True hits, status 1 returned, 2 no echo (dark, grazing, glitter), 3 no echo from the
  // robot itself.
  std::vector<CloudPoint> truth;
};

std::vector<StartScan> scan_from_start(const Scenario& scenario, const sim::World& world);

}  // namespace crossbench::tools
