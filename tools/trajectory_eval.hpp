#pragma once
// Trajectory accuracy as the TUM RGB-D benchmark and evo measure it: poses associated by
// timestamp, absolute trajectory error after Umeyama alignment, relative pose error over
// pose pairs a fixed delta apart.
#include <Eigen/Geometry>

#include <filesystem>
#include <string>
#include <vector>

namespace crossbench::tools {

struct StampedPose {
  double t = 0.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};

// Reads "t x y z qx qy qz qw" lines ('#' starts a comment). Throws robot::InputError naming
// the file and line for a malformed line, a non-unit quaternion or stamps out of order.
std::vector<StampedPose> read_tum(const std::filesystem::path& file);

// Index pairs (gt, est) whose stamps differ by at most max_dt, each pose used once, closest
// pairs first (as the TUM tools' associate.py), returned in time order.
std::vector<std::pair<std::size_t, std::size_t>> associate(const std::vector<StampedPose>& gt,
                                                           const std::vector<StampedPose>& est,
                                                           double max_dt);

enum class Alignment { none, se3, sim3 };
bool parse_alignment(const std::string& text, Alignment& out);

struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0, mean = 0.0, median = 0.0, std = 0.0, min = 0.0, max = 0.0;
};
ErrorStats error_stats(std::vector<double> errors);

struct AteResult {
  ErrorStats translation_m;
  Eigen::Isometry3d T_gt_est = Eigen::Isometry3d::Identity();  // the alignment applied
  double scale = 1.0;
};
// Translation error of each associated pose after aligning est onto gt. Throws
// std::invalid_argument with fewer than 3 associated poses for se3/sim3.
AteResult absolute_trajectory_error(const std::vector<StampedPose>& gt,
                                    const std::vector<StampedPose>& est, double max_dt,
                                    Alignment alignment);

enum class DeltaUnit { seconds, metres, frames };
bool parse_delta_unit(const std::string& text, DeltaUnit& out);

struct RpeResult {
  ErrorStats translation_m;
  ErrorStats rotation_deg;
};
// For each associated pose i, the pair (i, j) with j the first associated pose at least
// delta past i (in time, in distance travelled on gt, or in frames); the error is
// (gt_i^-1 gt_j)^-1 (est_i^-1 est_j). Needs no alignment.
RpeResult relative_pose_error(const std::vector<StampedPose>& gt,
                              const std::vector<StampedPose>& est, double max_dt, double delta,
                              DeltaUnit unit);

}  // namespace crossbench::tools
