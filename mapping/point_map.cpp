#include "mapping/point_map.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::mapping {
namespace {

// 21 bits per axis, offset so that +-1 million voxels fit.
constexpr int kAxisBits = 21;
std::array<std::uint64_t, 3> voxel_of(const Eigen::Vector3f& p, double inverse_voxel) {
  constexpr std::int64_t kOffset = 1 << 20;
  const auto axis = [&](float v) {
    const std::int64_t i = static_cast<std::int64_t>(std::floor(v * inverse_voxel)) + kOffset;
    return static_cast<std::uint64_t>(std::clamp<std::int64_t>(i, 0, (1 << kAxisBits) - 1));
  };
  return {axis(p.x()), axis(p.y()), axis(p.z())};
}

std::uint64_t pack(std::uint64_t x, std::uint64_t y, std::uint64_t z, int bits) {
  return (z << (2 * bits)) | (y << bits) | x;
}

}  // namespace

void PointMap::insert(const std::vector<Beam>& beams) {
  constexpr std::uint64_t kInner = (1u << kBlockBits) - 1;
  std::uint64_t last_key = 0;
  Block* last = nullptr;
  for (const Beam& b : beams) {
    const auto [x, y, z] = voxel_of(b.end, inverse_voxel_);
    const std::uint64_t key =
        pack(x >> kBlockBits, y >> kBlockBits, z >> kBlockBits, kAxisBits - kBlockBits);
    if (last == nullptr || key != last_key) {
      std::unique_ptr<Block>& block = blocks_[key];
      if (!block) block = std::make_unique<Block>();
      last = block.get();
      last_key = key;
    }
    Sum& s = (*last)[pack(x & kInner, y & kInner, z & kInner, kBlockBits)];
    voxels_ += s.count == 0;
    s.sum += b.end.cast<double>();
    ++s.count;
  }
}

std::vector<MapPoint> PointMap::points() const {
  constexpr std::uint64_t kInner = (1u << kBlockBits) - 1;
  constexpr int kOuterBits = kAxisBits - kBlockBits;
  constexpr std::uint64_t kOuter = (std::uint64_t{1} << kOuterBits) - 1;
  std::vector<std::pair<std::uint64_t, MapPoint>> keyed;
  keyed.reserve(voxels_);
  for (const auto& [key, block] : blocks_) {
    const std::uint64_t bx = key & kOuter, by = (key >> kOuterBits) & kOuter,
                        bz = key >> (2 * kOuterBits);
    for (std::size_t k = 0; k < block->size(); ++k) {
      const Sum& s = (*block)[k];
      if (s.count == 0) continue;
      const std::uint64_t x = (bx << kBlockBits) | (k & kInner),
                          y = (by << kBlockBits) | ((k >> kBlockBits) & kInner),
                          z = (bz << kBlockBits) | (k >> (2 * kBlockBits));
      keyed.push_back({pack(x, y, z, kAxisBits), {(s.sum / s.count).cast<float>(), s.count}});
    }
  }
  std::sort(keyed.begin(), keyed.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<MapPoint> out;
  out.reserve(keyed.size());
  for (const auto& k : keyed) out.push_back(k.second);
  return out;
}

}  // namespace crossbench::mapping
