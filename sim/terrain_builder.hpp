#pragma once
#include <cstdint>

#include "sim/heightfield.hpp"
#include "sim/terrain_config.hpp"

namespace crossbench::sim {

// Evaluates the generators on the grid; generator i draws from stream "terrain[i]" of `seed`.
// Throws InputError for unreadable heightmaps and non-finite results.
Heightfield build_heightfield(const TerrainConfig& config, std::uint64_t seed);

}  // namespace crossbench::sim
