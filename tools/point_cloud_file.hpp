#pragma once
// Point clouds as binary PLY, which CloudCompare, MeshLab, Open3D and PCL all read, and the
// point-cloud map also as binary PCD (PCL's own format, v0.7).
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mapping/point_map.hpp"

namespace crossbench::tools {

struct CloudPoint {
  Eigen::Vector3f position;
  double time_s = 0.0;
  float intensity = 0.f;
  std::uint8_t status = 0;  // meaning given by the writer of the file, stated in its header
};

void write_ply(const std::filesystem::path& file, const std::vector<CloudPoint>& points,
               const std::string& comment);

// The global map: fields x, y, z (float, map frame) and count (uint32, returns merged).
void write_map_ply(const std::filesystem::path& file, const std::vector<mapping::MapPoint>& points);
void write_map_pcd(const std::filesystem::path& file, const std::vector<mapping::MapPoint>& points);

}  // namespace crossbench::tools
