#pragma once
// A mission's coarse prior map, as the mapping paper's field test was given one: the field's
// terrain surveyed at a coarse cell size before the robot came (a digital elevation model:
// the ground's heights, not the objects standing on it).
#include "mapping/elevation_map.hpp"
#include "sim/heightfield.hpp"

namespace crossbench::tools {

// Each cell of `cell_m` the mean height of the terrain nodes in it; cells not wholly on the
// terrain unknown. The window is square and covers the terrain.
mapping::HeightGrid prior_map_from_terrain(const sim::Heightfield& terrain, double cell_m);

}  // namespace crossbench::tools
