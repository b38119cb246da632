#pragma once
// The global point-cloud map: every return, in the map frame, merged per voxel into the mean
// of the returns that fell in it. What a run exports (PCD, PLY) and its report shows in 3D.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "mapping/scan_projection.hpp"

namespace crossbench::mapping {

struct MapPoint {
  Eigen::Vector3f position;  // mean of the voxel's returns, map frame
  std::uint32_t count = 0;   // returns merged
};

class PointMap {
 public:
  explicit PointMap(double voxel_m) : inverse_voxel_(1.0 / voxel_m) {}
  void insert(const std::vector<Beam>& beams);
  std::size_t size() const { return voxels_; }
  // Sorted by voxel (x fastest within y within z... by key), so the output never depends on
  // hashing.
  std::vector<MapPoint> points() const;

 private:
  struct Sum {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::uint32_t count = 0;
  };
  // Voxels in dense blocks of 4 x 4 x 4 found by hashing: the returns of a scan line fall
  // into few blocks, so most need no lookup, where one hash lookup per voxel (a cache miss
  // or two) was the point map's whole cost. Blocks of 8^3 were a little faster but mostly
  // empty on surfaces: peak memory +14 MB on the flagship, +24 MB on prior_map (4^3: +4, +8).
  static constexpr int kBlockBits = 2;
  using Block = std::array<Sum, 1u << (3 * kBlockBits)>;
  double inverse_voxel_;
  std::unordered_map<std::uint64_t, std::unique_ptr<Block>> blocks_;
  std::size_t voxels_ = 0;
};

}  // namespace crossbench::mapping
