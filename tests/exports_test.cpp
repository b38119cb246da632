// Exports that the ecosystem reads: the point-cloud map as PCD and PLY, read back by PCL's own
// readers; the map merges the returns of a voxel into their mean.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <filesystem>

#include "mapping/point_map.hpp"
#include "tools/point_cloud_file.hpp"

namespace crossbench::test {
namespace {

namespace fs = std::filesystem;

mapping::Beam beam_to(float x, float y, float z) {
  mapping::Beam b;
  b.origin = Eigen::Vector3f::Zero();
  b.end = Eigen::Vector3f(x, y, z);
  return b;
}

TEST(PointMap, MergesTheReturnsOfAVoxelIntoTheirMean) {
  mapping::PointMap map(0.1);
  map.insert({beam_to(1.01f, 2.01f, 0.02f), beam_to(1.03f, 2.05f, 0.06f),  // one voxel
              beam_to(-0.05f, 0.05f, 0.05f)});                              // another
  map.insert({beam_to(1.05f, 2.08f, 0.07f)});                              // the first again
  const auto points = map.points();
  ASSERT_EQ(points.size(), 2u);
  const auto& merged = points[0].count == 3 ? points[0] : points[1];
  EXPECT_EQ(merged.count, 3u);
  EXPECT_NEAR(merged.position.x(), 1.03f, 1e-6);
  EXPECT_NEAR(merged.position.y(), 2.0467f, 1e-4);
  EXPECT_NEAR(merged.position.z(), 0.05f, 1e-6);
}

TEST(PointMap, PclReadsThePcdAndThePlyWithEveryPoint) {
  const fs::path dir = fs::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "exports";
  fs::create_directories(dir);
  mapping::PointMap map(0.05);
  std::vector<mapping::Beam> beams;
  for (int i = 0; i < 500; ++i)
    beams.push_back(beam_to(0.1f * i, 0.07f * (i % 13), 0.01f * (i % 7)));
  map.insert(beams);
  const auto points = map.points();
  tools::write_map_pcd(dir / "map.pcd", points);
  tools::write_map_ply(dir / "map.ply", points);

  pcl::PointCloud<pcl::PointXYZ> pcd, ply;
  ASSERT_EQ(pcl::io::loadPCDFile(dir / "map.pcd", pcd), 0);
  ASSERT_EQ(pcl::io::loadPLYFile((dir / "map.ply").string(), ply), 0);
  ASSERT_EQ(pcd.size(), points.size());
  ASSERT_EQ(ply.size(), points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    EXPECT_EQ(pcd[k].getVector3fMap(), points[k].position) << k;
    EXPECT_EQ(ply[k].getVector3fMap(), points[k].position) << k;
  }
}

}  // namespace
}  // namespace crossbench::test
