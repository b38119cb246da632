// The SE(3) pose graph on trajectories with known truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mapping/pose_graph.hpp"

namespace crossbench::mapping {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A 100 m loop: 25 m squares' sides driven in 1 m steps over gently rolling ground, back to
// the start.
std::vector<Eigen::Isometry3d> square_loop() {
  std::vector<Eigen::Isometry3d> poses;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k < 25; ++k) {
      poses.push_back(T);
      const double pitch = 0.03 * std::sin(0.5 * static_cast<double>(poses.size()));
      T = T * Eigen::Translation3d(1.0, 0, 0) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY());
    }
    T = T * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  }
  poses.push_back(T);  // the start again, up to rounding
  return poses;
}

double rms_position_error(const PoseGraph& graph, const std::vector<Eigen::Isometry3d>& truth) {
  double sum = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    sum += (graph.pose(static_cast<int>(i)).translation() - truth[i].translation()).squaredNorm();
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

TEST(PoseGraph, ExactEdgesRecoverEveryPoseFromAPerturbedStart) {
  const auto truth = square_loop();
  PoseGraph graph;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    Eigen::Isometry3d guess = truth[i];
    if (i > 0)
      guess = Eigen::Translation3d(0.2 * n(rng), 0.2 * n(rng), 0.2 * n(rng)) * guess *
              Eigen::AngleAxisd(5 * kDeg * n(rng),
                                Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
    graph.add_node(guess);
  }
  for (std::size_t i = 0; i + 1 < truth.size(); ++i)
    graph.add_edge(
        {static_cast<int>(i), static_cast<int>(i + 1), truth[i].inverse() * truth[i + 1]});
  graph.add_edge({0, 50, truth[0].inverse() * truth[50]});
  const auto summary = graph.optimize();
  EXPECT_TRUE(summary.converged);
  EXPECT_LT(summary.final_cost, 1e-12);
  // Ceres stops at a relative cost change of 1e-6: micrometres, not zero.
  EXPECT_LT(rms_position_error(graph, truth), 1e-5);
  const Eigen::Isometry3d E = truth[77].inverse() * graph.pose(77);
  EXPECT_LT(Eigen::AngleAxisd(E.linear()).angle(), 1e-6);
}

TEST(PoseGraph, ALoopClosureTakesOutMostOfTheOdometrysDrift) {
  // Odometry that turns 0.3 deg too far per metre and overestimates distance by 1 %: over the
  // 100 m loop it ends metres off. One accurate edge from the last pose to the first (a
  // registration of the two places' maps) closes the loop.
  const auto truth = square_loop();
  PoseGraph graph;
  Eigen::Isometry3d dead_reckoning = truth[0];
  std::vector<PoseGraphEdge> odometry;
  graph.add_node(dead_reckoning);
  for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
    Eigen::Isometry3d step = truth[i].inverse() * truth[i + 1];
    step.translation() *= 1.01;
    step = step * Eigen::AngleAxisd(0.3 * kDeg, Eigen::Vector3d::UnitZ());
    dead_reckoning = dead_reckoning * step;
    graph.add_node(dead_reckoning);
    PoseGraphEdge e{static_cast<int>(i), static_cast<int>(i + 1), step};
    e.information.diagonal() << 100, 100, 100, 1e4, 1e4, 1e4;  // 10 cm, 0.6 deg
    graph.add_edge(e);
  }
  const double before = rms_position_error(graph, truth);
  const double end_before = (graph.pose(100).translation() - truth[100].translation()).norm();
  PoseGraphEdge loop{100, 0, truth[100].inverse() * truth[0]};
  loop.information.diagonal() << 1e4, 1e4, 1e4, 1e6, 1e6, 1e6;  // 1 cm, 0.06 deg
  graph.add_edge(loop);
  const auto summary = graph.optimize();
  const double after = rms_position_error(graph, truth);
  const double end_after = (graph.pose(100).translation() - truth[100].translation()).norm();
  std::printf("RMS position error %.3f m -> %.3f m; end %.3f m -> %.3f m; %d iterations\n", before,
              after, end_before, end_after, summary.iterations);
  EXPECT_GT(end_before, 2.0);
  EXPECT_LT(end_after, 0.05);
  EXPECT_LT(after, 0.25 * before);
}

TEST(PoseGraph, BadEdgesAreRefused) {
  PoseGraph graph;
  graph.add_node(Eigen::Isometry3d::Identity());
  graph.add_node(Eigen::Isometry3d::Identity());
  EXPECT_THROW(graph.add_edge({0, 2, Eigen::Isometry3d::Identity()}), std::invalid_argument);
  EXPECT_THROW(graph.add_edge({1, 1, Eigen::Isometry3d::Identity()}), std::invalid_argument);
  PoseGraphEdge e{0, 1, Eigen::Isometry3d::Identity()};
  e.information(0, 0) = -1.0;
  EXPECT_THROW(graph.add_edge(e), std::invalid_argument);
}

}  // namespace
}  // namespace crossbench::mapping
