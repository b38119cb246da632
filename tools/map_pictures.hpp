#pragma once
// Pictures of a run's composite maps, cropped to what was seen (plus a metre): occupancy in
// four colours, elevation as a colour map with hill shading, crossability (all headings,
// some, none, unknown), an axonometric view of the 2.5D map, and the occupancy grid in the
// ROS map_server convention (PGM and YAML), with the driven path drawn on the pictures.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "mapping/map_builder.hpp"

namespace crossbench::tools {

// Writes the files into `dir` and returns their names.
std::vector<std::string> write_map_pictures(const std::filesystem::path& dir,
                                            mapping::MapBuilder& maps,
                                            const std::vector<Eigen::Vector2d>& path);

}  // namespace crossbench::tools
