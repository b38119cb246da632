#pragma once
// Pictures of a run's composite maps, cropped to what was seen (plus a metre): occupancy in
// four colours, elevation as a colour map with hill shading, crossability (all headings,
// some, none, unknown), an axonometric view of the 2.5D map, and the occupancy grid in the
// ROS map_server convention (PGM and YAML), the navigator's cost map, and the elevation as
// GeoTIFF; the driven path drawn on the pictures.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "mapping/map_builder.hpp"
#include "navigation/cost_map.hpp"
#include "navigation/planning_grid.hpp"

namespace crossbench::tools {

struct MapPictures {
  std::vector<std::string> files;
  // The map-frame rectangle that every picture covers, x to the right, y up; empty when
  // nothing was seen.
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();
};

// The navigator's cost map (its planning grid and cost settings) of the composite maps.
navigation::CostMap composite_cost_map(mapping::MapBuilder& maps,
                                       const navigation::PlanningGridConfig& grid,
                                       const navigation::CostMapConfig& cost);

// Writes the files into `dir`; the elevation also goes out as GeoTIFF.
MapPictures write_map_pictures(const std::filesystem::path& dir, mapping::MapBuilder& maps,
                               const std::vector<Eigen::Vector2d>& path,
                               const navigation::CostMap& cost);

}  // namespace crossbench::tools
