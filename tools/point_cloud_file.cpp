#include "tools/point_cloud_file.hpp"

#include <fstream>
#include <stdexcept>

namespace crossbench::tools {

void write_ply(const std::filesystem::path& file, const std::vector<CloudPoint>& points,
               const std::string& comment) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << "ply\nformat binary_little_endian 1.0\ncomment " << comment << "\nelement vertex "
      << points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty double time\n"
         "property float intensity\nproperty uchar status\nend_header\n";
  for (const auto& p : points) {
    out.write(reinterpret_cast<const char*>(p.position.data()), 3 * sizeof(float));
    out.write(reinterpret_cast<const char*>(&p.time_s), sizeof(double));
    out.write(reinterpret_cast<const char*>(&p.intensity), sizeof(float));
    out.write(reinterpret_cast<const char*>(&p.status), 1);
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

namespace {

void write_points(std::ofstream& out, const std::vector<mapping::MapPoint>& points) {
  for (const auto& p : points) {
    out.write(reinterpret_cast<const char*>(p.position.data()), 3 * sizeof(float));
    out.write(reinterpret_cast<const char*>(&p.count), sizeof(std::uint32_t));
  }
}

}  // namespace

void write_map_ply(const std::filesystem::path& file,
                   const std::vector<mapping::MapPoint>& points) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << "ply\nformat binary_little_endian 1.0\ncomment crossbench point-cloud map, map frame "
         "(odometry), one point per voxel: the mean of its returns\nelement vertex "
      << points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uint count\n"
         "end_header\n";
  write_points(out, points);
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void write_map_pcd(const std::filesystem::path& file,
                   const std::vector<mapping::MapPoint>& points) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + file.string());
  out << "# .PCD v0.7 - crossbench point-cloud map, map frame (odometry)\n"
         "VERSION 0.7\nFIELDS x y z count\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH "
      << points.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size()
      << "\nDATA binary\n";
  write_points(out, points);
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace crossbench::tools
