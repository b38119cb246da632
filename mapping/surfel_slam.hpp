#pragma once
// The mapping paper's allocentric SLAM on robot messages: each closed 3D scan of one scanner
// is deskewed with the odometry, registered (surfel registration, from the odometry's
// prediction) to a local multiresolution map, and inserted there at the registered pose.
// Every `key_pose_distance_m` of travel the local map's surfels are kept as a key view with
// the key pose. Key poses are nodes of an SE(3) pose graph: each is tied to the previous one
// by the local map's relative pose, and each new key view is registered to the older views
// (their data gone from the local map) within `edge_radius_m`; those registrations are loop
// edges, and the graph is optimized after them. The robot's pose is its registered pose against the
// local map, carried through the latest key pose's correction by the graph: a loop that
// closes on an old key view takes the drift out of the pose the robot drives on.
//
// The local map lives in its own frame ("local"), which starts as the odometry frame and
// drifts as the registrations do; the graph's frame ("map") is the local frame corrected,
// and levelled by gravity's up as the odometry's tilt gives it, averaged over many scans.
#include <Eigen/Geometry>

#include <optional>
#include <utility>
#include <vector>

#include "mapping/ground_grid.hpp"
#include "mapping/ground_patch.hpp"
#include "mapping/ground_refinement.hpp"
#include "mapping/pose_buffer.hpp"
#include "mapping/pose_graph.hpp"
#include "mapping/scan_projection.hpp"
#include "mapping/self_filter.hpp"
#include "mapping/surfel_map.hpp"
#include "mapping/surfel_registration.hpp"
#include "robot/messages.hpp"

namespace crossbench::mapping {

struct SurfelSlamConfig {
  SurfelMapConfig local_map;  // the mapping paper's: 3 levels of 2R = 32 cells
  SurfelRegistrationConfig registration;
  double scan_period_s = 1.0;  // a 3D scan closes after this much of one scanner
  // The first scans wait this long after the first odometry: they set the local map's tilt,
  // and the odometry's tilt filter is still settling when the rover sets off (2 deg off at
  // 1 s on the flagship, whose start is on a 3 deg slope). A robot held still for its first
  // scan (start_hold_s) needs no delay: its tilt is a mean of samples at rest.
  double start_delay_s = 3.0;
  // The autonomy holds the robot still at its start until the first 3D scan is in, at most
  // this long (then it sets off on odometry); 0: it sets off at once. Held, it drives from a
  // pose that registration corrects, and plans from a first scan: on the rubble world, whose
  // wheels slip 0.28 m against a rock in the first 4 s on seed 3 while a SLAM that starts on
  // a moving rover has no scan yet, seeds 1-6 all pass held, 3 of 6 not. Not the default:
  // held on every world, the plans from a first scan led detour and fault_latency (seed 1)
  // the long way round, over their time limit or into a wall.
  double start_hold_s = 0.0;
  // Whether the surfel maps take the scanner's range noise out of their covariances (and
  // match noisy strips as points). On the field it biased the height: the sequence benchmark
  // (tools/bench/sequence_bench) ends 156 mm high after 24 scans with it, 13 mm low without.
  bool model_range_noise = false;
  double key_pose_distance_m = 2.5;    // the mapping paper's key pose spacing
  double edge_radius_m = 4.0;          // key views closer than this get an edge
  double max_range_m = 30.0;           // returns beyond are not used
  double self_filter_margin_m = 0.05;  // returns this close to the robot's body are dropped
  // The prior on each scan's registration: the odometry's prediction, with this uncertainty
  // (one sigma per 3D scan). The surfels of level ground say little about the horizontal
  // position or the heading: two noise-free half-rotation scans of the planetary field from
  // one pose registered 2.9 m and 23 deg apart without it. Over one scan the gyro is good to
  // a tenth of a degree, and the wheels to a centimetre on firm ground (the flagship's
  // odometry drifts 0.3 % of the distance), but they slip by 10-25 cm in a scan against a
  // rock or at a ramp's foot. With each scan's surfels formed in the local map's own cells
  // (register_scan) the registration no longer pulls back towards where the map was scanned
  // from, and 5 cm leaves the position to it where the ground fixes it: slam_loop seeds 1-3
  // ATE 6.9 / 8.7 / 11.0 cm (with 1 cm: 21 / 12 / 17; with 3 cm seed 1 ended off its goal,
  // ATE 28 cm). The prior's tilt is the odometry's own, which a filtered
  // accelerometer ties to gravity (about a degree off on rough ground), not the one carried
  // from the last scan: nothing else levels the local map. Its height is held loosely: the
  // ground's surfels fix it. (Flagship, tilt sigma 3 / 1 / 0.5 deg: ATE 5.0 / 3.4 / 3.4 cm
  // against the odometry's 4.5 / 3.2 / 3.3 in the same runs.)
  double prediction_sigma_m = 0.05;  // horizontal
  double prediction_sigma_heading_rad = 0.002;
  double prediction_sigma_vertical_m = 0.05;
  double prediction_sigma_tilt_rad = 0.017453292519943295;  // 1 deg
  // Wheel slip is not Gaussian: mostly the wheels are good to a centimetre, but at a ramp's
  // foot they spin for tens of centimetres. So the prior's horizontal part is a Cauchy term
  // of this many sigmas (SurfelRegistrationConfig::prior_horizontal_cauchy), which yields
  // where the scan's surfels disagree with it by more. Gaussian (0), a UTM scan of the ramp
  // world registered from 0.4 m off under a prior there kept 14-16 cm of it (tests/surfel_test),
  // the local map followed the slip, and the ramp world with SLAM ended 0.71 m off its goal.
  // Seeds 1-18 with SLAM, Gaussian against 4: ramp 14 against 17 meet their expect: block,
  // rubble 16 either way (with 4, seed 1 brushes a cinder block at 3 cm ATE); slam_loop
  // seeds 1-6, 5 either way, mean online ATE 13.3 against 13.8 cm.
  double prediction_slip_sigmas = 4.0;
  // A skid-steer rover's wheels scrub and slip when it turns in place, so the horizontal
  // sigma grows with the odometry's turn over the scan: sqrt(sigma^2 + (this x turn)^2).
  // Off by default: on slam_loop (seeds 1-16) 0.3 m/rad brought the online ATE from 13.8 to
  // 9.4 cm on average and every seed to its goal (15 of 16 without), but with it the SLAM
  // suite's worlds tracked worse (median ATE 4.2 against 2.6 cm; narrow 1.1 -> 14.3, its scan
  // drawn 28 cm onto a wall's other face at a turn): where the wheels hold at turns, the
  // looser prior only lets the registration's own errors in.
  double turn_slip_m_per_rad = 0.0;
  // The edge to the previous key pose is the local map's own relative pose (both views are
  // of the same local map, so registering them would only repeat it): horizontally and in
  // heading the predictions' sigmas over the scans between, vertically and in tilt these.
  double chain_sigma_vertical_m = 0.02;
  double chain_sigma_tilt_rad = 0.003;
  // Older key views (at least this much travel back, so that their data has left the local
  // map) within `edge_radius_m` are registered for loop edges, from the graph's relative
  // pose under this loose prior, so that a loop closes across a drift.
  double min_loop_travel_m = 16.0;
  double edge_prior_sigma_m = 0.5;
  double edge_prior_sigma_rad = 0.1;
  // A scan's registration whose final stage matched fewer of its surfels than this fraction
  // is not trusted: the scan is placed by odometry.
  double min_matched_fraction = 0.5;
  // Nor is a loop registration that matched fewer than this fraction of the smaller view's
  // surfels. Two views a few metres apart, one of them from a rover's first seconds, share
  // only part of their ground, and a scene surfel counts as matched only where the model has
  // seen its cell (surfel_registration.cpp): on slam_loop's return to its start 26-48 % of
  // the smaller view (seeds 3, 4, 7; the successive candidates' corrections agreed within
  // 2 cm on seeds 3 and 4, and grew from 0.10 to 0.27 m on seed 7).
  double min_loop_matched_fraction = 0.35;
  // A scan's registration that moves the odometry's prediction further than this is a false
  // match; so is a loop registration that moves the graph's relative pose further than the
  // edge's limits (a loop may close on an old view after metres of drift).
  double max_correction_m = 0.5;
  double max_correction_rad = 0.1;
  double max_edge_correction_m = 1.5;
  double max_edge_correction_rad = 0.2;
  // Each registered scan refined on a fine ground grid (ground_refinement.hpp) under the
  // registration's result and information; a refinement that moves it further than these is
  // not taken.
  bool ground_refinement = false;
  GroundGridConfig ground;
  GroundRefinementConfig ground_fit;
  double max_ground_correction_m = 0.2;
  double max_ground_correction_rad = 0.02;
  // With the refinement, each loop edge's surfel registration is refined too: the new key
  // view's ground planes within this radius aligned on the old one's (align_ground), taken
  // if that moves it less than these and the ground planes overlap in at least this many.
  // Each key view keeps its ground (GroundPatch, 100 kB at 8 m), taken again at the next key
  // as its surfel view is. The surfels of slam_loop's return to its start fix the loop
  // edge's heading to about 1.3 deg and its position to 26 cm (seed 15), no finer than the
  // drift they are to take out (1.2 deg there). Smoothed ATE on slam_loop, seeds 1-32: 4.4 cm
  // on average (26 of 32 under 5 cm) against 5.0 (16 of 32) without; radius 10 or 12 m, or the
  // last four keys' patches taken again, gave 4.3-4.4. Tried and not kept: the fit started
  // from headings 2 deg either way and carried on from the least loss (the planes round the
  // start hold two minima a degree apart of nearly one loss: seeds 1-32 4.4 cm either way).
  double loop_ground_radius_m = 8.0;
  GroundRefinementConfig loop_ground;
  double max_loop_ground_correction_m = 0.3;
  double max_loop_ground_correction_rad = 0.05;
  int min_loop_ground_planes = 300;
};

struct SurfelSlamStats {
  int scans = 0;           // 3D scans closed
  int registered = 0;      // of them, placed by registration
  int ground_refined = 0;  // of those, refined on the ground grid
  int rejected = 0;        // registrations not trusted (the scan placed by odometry)
  int key_poses = 0;
  int edges = 0;  // to the previous key pose and loop edges
  int loop_edges = 0;
  int rejected_edges = 0;       // loop registrations not trusted
  int loop_ground_aligned = 0;  // loop edges refined on the ground
  int optimizations = 0;
  double cpu_s = 0.0;  // wall time in on_laser_scan (figures only)
  // What each scan's surfels fixed of its pose by themselves in its registration (trusted
  // or not), without the prior (the inverse of their information, about the sensor): one
  // sigma of its position along the weakest horizontal direction, and of its heading. Level
  // ground fixes little of either; kUnfixedSigma stands for a direction not fixed at all.
  std::vector<double> scan_horizontal_sigma_m;
  std::vector<double> scan_heading_sigma_rad;
};

// One sigma the scan fixes nothing along (the scene's information regularized by 1e-6).
inline constexpr double kUnfixedSigma = 1000.0;

// The prior on a scan's registration from the config's prediction sigmas: its information
// over (x y z roll pitch yaw) about the level.
Eigen::Matrix<double, 6, 6> prediction_information(const SurfelSlamConfig& config);

class SurfelSlam {
 public:
  // `mount`: the scanner whose 3D scans drive SLAM (the others are ignored).
  SurfelSlam(const SurfelSlamConfig& config, const robot::RobotModel& robot,
             const SensorMount& mount);

  void on_odometry(const robot::Odometry& odometry);
  void on_laser_scan(const robot::LaserScan& scan);

  // The correction from the odometry frame into the map frame: the robot's estimate is
  // T_map_odom() * T_odom_base. Identity until the first 3D scan.
  const Eigen::Isometry3d& T_map_odom() const { return T_map_odom_; }
  // Whether the first 3D scan is in: the local map exists and the pose is corrected.
  bool started() const { return started_; }
  const SurfelSlamConfig& config() const { return config_; }
  const SurfelSlamStats& stats() const { return stats_; }
  // The robot's path as the finished pose graph has it: every odometry pose so far, carried
  // through its key pose as the last optimization placed it (the online estimate used the
  // key pose as it was then). A loop closed late thus corrects the poses before it too.
  std::vector<StampedPose> smoothed_trajectory() const;
  const SurfelMap& local_map() const { return local_map_; }

 private:
  struct KeyView {
    Eigen::Isometry3d T_local_base;  // the key pose in the local frame when it was taken
    SurfelMap view;                  // the local map's statistics then, in the local frame
    GroundPatch ground;              // the ground grid's planes round it then (if refining)
    int node = 0;
    double travelled_m = 0.0;  // from the first key pose, key to key
    bool closed = false;       // it has a loop edge
  };
  void close_scan();
  Eigen::Isometry3d refined_on_ground(const std::vector<ScanBeam>& beams,
                                      const SurfelRegistrationResult& registered);
  // A loop registration `registered` of `key`'s view onto `old`'s, refined on their ground
  // patches: its T_model_scene and covariance, or nothing where not taken.
  std::optional<std::pair<Eigen::Isometry3d, Eigen::Matrix<double, 6, 6>>> aligned_on_ground(
      const KeyView& key, const KeyView& old, const SurfelRegistrationResult& registered);
  bool wants_key_view(const Eigen::Isometry3d& T_local_base) const;
  void add_key_view(const Eigen::Isometry3d& T_local_base);
  void update_correction();

  SurfelSlamConfig config_;
  SensorMount mount_;
  SelfFilter self_filter_;
  PoseBuffer odometry_;
  std::vector<robot::LaserReturn> returns_;  // of the 3D scan being gathered
  robot::TimeNs scan_start_ = -1;
  robot::TimeNs first_odometry_ = -1;
  SurfelMap local_map_;
  GroundGrid ground_;
  bool started_ = false;
  int scans_since_key_ = 0;
  // The local frame against the odometry frame, from the last 3D scan's registration.
  Eigen::Isometry3d T_local_odom_ = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> last_scan_T_odom_base_;  // the odometry at the last 3D scan
  Eigen::Isometry3d T_map_odom_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d up_in_local_ = Eigen::Vector3d::UnitZ();  // gravity's, averaged
  int level_samples_ = 0;
  Eigen::Quaterniond level_ = Eigen::Quaterniond::Identity();  // map frame's from local's
  std::vector<KeyView> keys_;
  // Each odometry pose as the key pose it was carried through saw it: the key (-1 before
  // the first: the odometry as it is) and the pose in that key's frame.
  struct PathSample {
    robot::TimeNs stamp;
    int key;
    Eigen::Isometry3d T_key_base;
  };
  std::vector<PathSample> path_;
  PoseGraph graph_;
  SurfelSlamStats stats_;
};

}  // namespace crossbench::mapping
