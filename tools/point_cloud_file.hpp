#pragma once
// Point clouds as binary PLY, which CloudCompare, MeshLab, Open3D and PCL all read.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace crossbench::tools {

struct CloudPoint {
  Eigen::Vector3f position;
  double time_s = 0.0;
  float intensity = 0.f;
  std::uint8_t status = 0;  // meaning given by the writer of the file, stated in its header
};

void write_ply(const std::filesystem::path& file, const std::vector<CloudPoint>& points,
               const std::string& comment);

}  // namespace crossbench::tools
