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

}  // namespace crossbench::tools
