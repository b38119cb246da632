#include "mapping/point_map.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::mapping {
namespace {

// 21 bits per axis, offset so that +-1 million voxels fit.
std::uint64_t voxel_key(const Eigen::Vector3f& p, double inverse_voxel) {
  constexpr std::int64_t kOffset = 1 << 20;
  const auto axis = [&](float v) {
    const std::int64_t i = static_cast<std::int64_t>(std::floor(v * inverse_voxel)) + kOffset;
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(i, 0, (1 << 21) - 1));
  };
  return (axis(p.z()) << 42) | (axis(p.y()) << 21) | axis(p.x());
}

}  // namespace

void PointMap::insert(const std::vector<Beam>& beams) {
  for (const Beam& b : beams) {
    Sum& s = voxels_[voxel_key(b.end, inverse_voxel_)];
    s.sum += b.end.cast<double>();
    ++s.count;
  }
}

std::vector<MapPoint> PointMap::points() const {
  std::vector<std::pair<std::uint64_t, MapPoint>> keyed;
  keyed.reserve(voxels_.size());
  for (const auto& [key, s] : voxels_)
    keyed.push_back({key, {(s.sum / s.count).cast<float>(), s.count}});
  std::sort(keyed.begin(), keyed.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<MapPoint> out;
  out.reserve(keyed.size());
  for (const auto& k : keyed) out.push_back(k.second);
  return out;
}

}  // namespace crossbench::mapping
