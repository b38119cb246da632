// ATE and RPE on trajectories whose errors are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "robot/input_error.hpp"
#include "tools/trajectory_eval.hpp"

namespace crossbench::tools {
namespace {

// A figure-of-eight at 10 Hz for 20 s, with heading along the path and some height.
std::vector<StampedPose> figure_eight() {
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k, w = 2.0 * M_PI / 20.0;
    StampedPose p;
    p.t = t;
    const Eigen::Vector3d position(5.0 * std::sin(w * t), 2.5 * std::sin(2 * w * t),
                                   0.3 * std::sin(w * t));
    const double yaw = std::atan2(5.0 * w * std::cos(2 * w * t), 5.0 * w * std::cos(w * t));
    p.T = Eigen::Translation3d(position) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
    poses.push_back(p);
  }
  return poses;
}

std::vector<StampedPose> transformed(std::vector<StampedPose> poses, const Eigen::Isometry3d& A,
                                     double scale = 1.0) {
  for (auto& p : poses) {
    const Eigen::Vector3d position = scale * (A.linear() * p.T.translation()) + A.translation();
    p.T.linear() = A.linear() * p.T.linear();
    p.T.translation() = position;
  }
  return poses;
}

const Eigen::Isometry3d kOffset = Eigen::Translation3d(1.0, -2.0, 0.5) *
                                  Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.1, 1).normalized());

TEST(TrajectoryEval, Se3AlignmentRemovesARigidOffsetThatNoAlignmentMeasures) {
  const auto gt = figure_eight();
  const auto est = transformed(gt, kOffset);
  EXPECT_LT(absolute_trajectory_error(gt, est, 0.02, Alignment::se3).translation_m.rmse, 1e-9);
  const AteResult raw = absolute_trajectory_error(gt, est, 0.02, Alignment::none);
  EXPECT_EQ(raw.translation_m.count, gt.size());
  EXPECT_GT(raw.translation_m.min, 0.5);  // every pose is off by the offset
}

TEST(TrajectoryEval, Sim3RecoversScaleThatSe3Cannot) {
  const auto gt = figure_eight();
  const auto est = transformed(gt, kOffset, 2.0);
  const AteResult sim3 = absolute_trajectory_error(gt, est, 0.02, Alignment::sim3);
  EXPECT_NEAR(sim3.scale, 0.5, 1e-9);
  EXPECT_LT(sim3.translation_m.rmse, 1e-9);
  EXPECT_GT(absolute_trajectory_error(gt, est, 0.02, Alignment::se3).translation_m.rmse, 1.0);
}

TEST(TrajectoryEval, AteOfAKnownLateralErrorIsThatError) {
  // est = gt shifted 5 cm to the left of every pose: with no alignment every error is 5 cm.
  const auto gt = figure_eight();
  auto est = gt;
  for (auto& p : est) p.T = p.T * Eigen::Translation3d(0, 0.05, 0);
  const auto r = absolute_trajectory_error(gt, est, 0.02, Alignment::none).translation_m;
  EXPECT_NEAR(r.rmse, 0.05, 1e-9);
  EXPECT_NEAR(r.median, 0.05, 1e-9);
  EXPECT_NEAR(r.std, 0.0, 1e-6);
}

TEST(TrajectoryEval, AssociationKeepsPairsWithinMaxDtOnly) {
  const auto gt = figure_eight();
  auto near = gt, far = gt;
  for (auto& p : near) p.t += 0.015;
  for (auto& p : far) p.t += 0.03;
  EXPECT_EQ(associate(gt, near, 0.02).size(), gt.size());
  EXPECT_TRUE(associate(gt, far, 0.02).empty());
  // Each gt pose is used once even when two estimates lie near it.
  std::vector<StampedPose> two(2);
  two[0].t = 1.0 - 0.005;
  two[1].t = 1.0 + 0.006;
  const auto pairs = associate(gt, two, 0.02);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].second, 0u);
}

TEST(TrajectoryEval, RpeMeasuresDriftPerDeltaInEachUnit) {
  // Odometry that overestimates every forward step by 10 %: its RPE over 1 m of travel is
  // 0.1 m whatever its absolute drift, and zero rotation.
  std::vector<StampedPose> gt, est;
  for (int k = 0; k <= 100; ++k) {
    StampedPose g, e;
    g.t = e.t = 0.1 * k;
    g.T = Eigen::Translation3d(0.05 * k, 0, 0) * Eigen::Isometry3d::Identity();
    e.T = Eigen::Translation3d(0.055 * k, 0, 0) * Eigen::Isometry3d::Identity();
    gt.push_back(g);
    est.push_back(e);
  }
  const RpeResult metres = relative_pose_error(gt, est, 0.02, 1.0, DeltaUnit::metres);
  EXPECT_NEAR(metres.translation_m.rmse, 0.1, 1e-6);
  EXPECT_NEAR(metres.rotation_deg.max, 0.0, 1e-9);
  EXPECT_EQ(metres.translation_m.count, 81u);  // 20 frames per metre
  const RpeResult seconds = relative_pose_error(gt, est, 0.02, 1.0, DeltaUnit::seconds);
  EXPECT_NEAR(seconds.translation_m.mean, 0.05, 1e-6);  // 0.5 m per second
  const RpeResult frames = relative_pose_error(gt, est, 0.02, 1.0, DeltaUnit::frames);
  EXPECT_NEAR(frames.translation_m.max, 0.005, 1e-9);
  EXPECT_EQ(frames.translation_m.count, 100u);
}

TEST(TrajectoryEval, RpeSeesAHeadingErrorAsRotation) {
  const auto gt = figure_eight();
  auto est = gt;
  for (std::size_t k = 0; k < est.size(); ++k)  // 1 deg of yaw drift per second
    est[k].T = est[k].T * Eigen::AngleAxisd(0.1 * k * M_PI / 180.0, Eigen::Vector3d::UnitZ());
  const RpeResult r = relative_pose_error(gt, est, 0.02, 1.0, DeltaUnit::seconds);
  EXPECT_NEAR(r.rotation_deg.median, 1.0, 1e-6);
}

TEST(TrajectoryEval, AMalformedLineIsReportedWithItsLine) {
  const auto file = std::filesystem::path(CROSSBENCH_BINARY_DIR) / "test_tmp" / "bad.tum";
  std::filesystem::create_directories(file.parent_path());
  {
    std::ofstream out(file);
    out << "# t x y z qx qy qz qw\n0 0 0 0 0 0 0 1\n0.1 1 2 3 0 0 0\n";
  }
  try {
    read_tum(file);
    FAIL() << "a 7-number line was accepted";
  } catch (const robot::InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].line, 3);
    EXPECT_EQ(e.problems()[0].file, file.string());
  }
}

}  // namespace
}  // namespace crossbench::tools
