// Scan-to-map odometry on one sequence, method by method: 25 half-rotation scans of the
// rotating UTM-30 (with its range noise) along a 15 m curve over the planetary field, the
// sensor 0.8 m over the ground and still during each scan, so that only registration
// differs. Every method starts each scan from the previous estimate moved by a drifting
// odometry (2 % long, 0.3 deg of heading per scan) and registers it to its own map of the
// scans it placed so far: surfel registration to the local multiresolution map (with and
// without the SLAM's prior on the prediction, and with or without the range noise taken out of
// the surfels; and followed by the ground refinement, SurfelThenGround), PCL's ICP, GICP and
// NDT to a 0.1 m voxel map of the registered points. Counters:
// time per scan (registration and map update), ATE (RMS position error, the first pose anchored),
// the final error, and the odometry's own. The *FromTruth variants take drift out: every scan is
// registered from its true pose, without a prior, to a map of the earlier scans at their true
// poses, so that what remains is where each method's optimum lies: its mean error along the
// track (a bias that a chain of registrations accumulates), across it, and in heading;
// SurfelFromTruthBothSides does the same against a map of every other scan, ahead and behind.
// GroundFromTruth is the ground refinement alone, from the true pose under a weak prior.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <unordered_map>

#include "mapping/ground_refinement.hpp"
#include "mapping/pcl_registration.hpp"
#include "mapping/surfel_map.hpp"
#include "mapping/surfel_registration.hpp"
#include "mapping/surfel_slam.hpp"
#include "sim/laser/embree_scene.hpp"
#include "sim/laser/laser_model.hpp"
#include "sim/world.hpp"
#include "tools/bench/bench_main.hpp"
#include "tools/scenario/scenario.hpp"

namespace {

using namespace crossbench;

constexpr int kScans = 25;
constexpr double kStepM = 0.6;  // per scan: 0.6 m/s, one half rotation a second

struct Scan {
  std::vector<Eigen::Vector3d> points;  // sensor frame
};

struct Sequence {
  std::vector<Eigen::Isometry3d> truth;  // T_world_sensor
  std::vector<Scan> scans;
  double sigma_m = 0.0;
};

const Sequence& sequence() {
  static const Sequence seq = [] {
    const auto scenario =
        tools::load_scenario(std::string(CROSSBENCH_SOURCE_DIR) + "/worlds/default.yaml");
    const sim::World world = sim::World::build(scenario.world, scenario.seed);
    sim::laser::EmbreeScene scene(world, scenario.robot);
    scene.update(0, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -100)),
                 std::vector<double>(scenario.robot.wheels.size(), 0.0));
    sim::laser::LaserConfig config = sim::laser::rotating_utm30();
    sim::laser::LaserModel laser(config, world.materials(), sim::Material{}, 1);
    Sequence s;
    s.sigma_m = config.sigma_near_m;
    const robot::TimeNs period = config.pattern->scan_period();
    for (int k = 0; k < kScans; ++k) {
      // A gentle S-curve from the flagship's start towards its goal.
      const double x = -8.0 + kStepM * k, y = 1.5 * std::sin(0.25 * k);
      const double yaw = std::atan2(1.5 * 0.25 * std::cos(0.25 * k), kStepM);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translate(Eigen::Vector3d(x, y, world.terrain().height(x, y) + 0.8));
      T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
      std::vector<robot::LaserReturn> returns;
      laser.scan(k * period, (k + 1) * period, T, T, scene, 1, returns);
      const std::vector<sim::laser::Ray> rays = laser.last_rays();
      Scan scan;
      const Eigen::Isometry3d T_inv = T.inverse();
      for (std::size_t i = 0; i < returns.size(); ++i) {
        if (returns[i].range <= 0.f) continue;
        const Eigen::Vector3d p =
            (rays[i].origin + returns[i].range * rays[i].direction).cast<double>();
        scan.points.push_back(T_inv * p);
      }
      s.truth.push_back(T);
      s.scans.push_back(std::move(scan));
    }
    return s;
  }();
  return seq;
}

// The truth's step between scans as a drifting wheel odometry sees it.
Eigen::Isometry3d odometry_step(int k) {
  const auto& t = sequence().truth;
  Eigen::Isometry3d step =
      t[static_cast<std::size_t>(k - 1)].inverse() * t[static_cast<std::size_t>(k)];
  step.translation() *= 1.02;
  step.rotate(Eigen::AngleAxisd(0.3 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  return step;
}

void report(benchmark::State& state, const std::vector<Eigen::Isometry3d>& estimate,
            double seconds) {
  const auto& truth = sequence().truth;
  double sum = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k)
    sum += (estimate[k].translation() - truth[k].translation()).squaredNorm();
  state.counters["ate_mm"] = 1e3 * std::sqrt(sum / static_cast<double>(truth.size()));
  state.counters["end_mm"] =
      1e3 * (estimate.back().translation() - truth.back().translation()).norm();
  state.counters["ms_per_scan"] = 1e3 * seconds / (kScans - 1);
  const Eigen::Vector3d e = estimate.back().translation() - truth.back().translation();
  state.counters["end_x_mm"] = 1e3 * e.x();
  state.counters["end_y_mm"] = 1e3 * e.y();
  state.counters["end_z_mm"] = 1e3 * e.z();
}

template <typename F>
double timed(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Scan-to-map odometry: the first scan placed at the truth, each later one registered from
// the previous estimate moved by the odometry's step (`align(k, guess)`), then added to the
// method's map (`insert(k, T)`). Returns the estimates; `seconds` gets the time of every
// registration and map update.
template <typename Insert, typename Align>
std::vector<Eigen::Isometry3d> scan_to_map(Insert insert, Align align, double& seconds) {
  std::vector<Eigen::Isometry3d> estimate = {sequence().truth.front()};
  insert(0, estimate.front());
  seconds = 0.0;
  for (int k = 1; k < kScans; ++k) {
    const Eigen::Isometry3d guess = estimate.back() * odometry_step(k);
    Eigen::Isometry3d T = guess;
    seconds += timed([&] {
      T = align(k, guess);
      insert(k, T);
    });
    estimate.push_back(T);
  }
  return estimate;
}

// Errors of registrations from the true pose, in the sensor's frame (x along the track); those
// over 0.5 m counted apart as run away.
struct TruthErrors {
  double along = 0.0, along2 = 0.0, across2 = 0.0, yaw2 = 0.0;
  int n = 0, run_away = 0;
  void add(const Eigen::Isometry3d& truth, const Eigen::Isometry3d& T) {
    const Eigen::Isometry3d e = truth.inverse() * T;
    if (e.translation().head<2>().norm() > 0.5) {
      ++run_away;
      return;
    }
    ++n;
    along += e.translation().x();
    along2 += e.translation().x() * e.translation().x();
    across2 += e.translation().y() * e.translation().y();
    const double yaw = std::atan2(e.linear()(1, 0), e.linear()(0, 0));
    yaw2 += yaw * yaw;
  }
  void report(benchmark::State& state) const {
    const double count = std::max(n, 1);
    state.counters["bias_mm"] = 1e3 * along / count;
    state.counters["along_rms_mm"] = 1e3 * std::sqrt(along2 / count);
    state.counters["across_rms_mm"] = 1e3 * std::sqrt(across2 / count);
    state.counters["yaw_rms_deg"] = std::sqrt(yaw2 / count) * 180.0 / M_PI;
    state.counters["run_away"] = run_away;
  }
};

// Each scan from the second on registered from its true pose (`align(k, truth)`) to a map of
// the earlier scans inserted at theirs (`insert(k, truth)`): the errors, and the time per scan
// of the registration alone.
template <typename Insert, typename Align>
void from_truth(benchmark::State& state, Insert insert, Align align) {
  const auto& truth = sequence().truth;
  TruthErrors errors;
  double seconds = 0.0;
  for (auto _ : state) {
    errors = {};
    seconds = 0.0;
    insert(0, truth.front());
    for (int k = 1; k < kScans; ++k) {
      const auto K = static_cast<std::size_t>(k);
      Eigen::Isometry3d T;
      seconds += timed([&] { T = align(k, truth[K]); });
      insert(k, truth[K]);
      if (k >= 2) errors.add(truth[K], T);  // not against a map of one scan
    }
  }
  errors.report(state);
  state.counters["ms_per_scan"] = 1e3 * seconds / (kScans - 1);
}

// Odometry alone, the figure every method has to beat.
void BM_Odometry(benchmark::State& state) {
  std::vector<Eigen::Isometry3d> estimate;
  for (auto _ : state) {
    estimate = {sequence().truth.front()};
    for (int k = 1; k < kScans; ++k) estimate.push_back(estimate.back() * odometry_step(k));
  }
  report(state, estimate, 0.0);
}

// Scan k as beams from pose T (the points in T's frame: T = identity gives the sensor frame).
std::vector<mapping::ScanBeam> scan_beams(int k, const Eigen::Isometry3d& T, double sigma_m) {
  std::vector<mapping::ScanBeam> beams;
  for (const auto& p : sequence().scans[static_cast<std::size_t>(k)].points)
    beams.push_back({T.translation(), T * p, sigma_m});
  return beams;
}

void BM_Surfel(benchmark::State& state) {
  const bool prior = state.range(0) != 0;
  const Sequence& seq = sequence();
  // Whether the maps take the range noise out of their covariances (the SLAM does not).
  const double sigma_m = state.range(1) != 0 ? seq.sigma_m : 0.0;
  mapping::SurfelRegistrationConfig registration;
  if (prior) {
    registration.prior_information = mapping::prediction_information({});
    registration.prior_horizontal_cauchy = mapping::SurfelSlamConfig{}.prediction_slip_sigmas;
  }
  std::vector<Eigen::Isometry3d> estimate;
  double seconds = 0.0;
  for (auto _ : state) {
    mapping::SurfelMapConfig config;  // the SLAM's: 0.5 / 1 / 2 m cells, R = 16
    mapping::SurfelMap model(config, seq.truth.front().translation());
    const auto insert = [&](int k, const Eigen::Isometry3d& T) {
      model.recentre(T.translation());
      model.insert_scan(scan_beams(k, T, sigma_m));
    };
    // As the SLAM registers: the scan's surfels in the map's own cells (register_scan).
    const auto align = [&](int k, const Eigen::Isometry3d& guess) {
      return mapping::register_scan(scan_beams(k, Eigen::Isometry3d::Identity(), sigma_m), model,
                                    guess, registration)
          .T_model_scene;
    };
    estimate = scan_to_map(insert, align, seconds);
  }
  report(state, estimate, seconds);
}

// As the SLAM does with `ground_refinement`: the surfel registration under its prior, then
// the scan refined on the ground grid of the scans placed so far, under the registration's
// result and information.
void BM_SurfelThenGround(benchmark::State& state) {
  const Sequence& seq = sequence();
  mapping::SurfelRegistrationConfig registration;
  registration.prior_information = mapping::prediction_information({});
  registration.prior_horizontal_cauchy = mapping::SurfelSlamConfig{}.prediction_slip_sigmas;
  mapping::GroundRefinementConfig ground_fit;
  ground_fit.range_sigma_m = seq.sigma_m;
  std::vector<Eigen::Isometry3d> estimate;
  double seconds = 0.0;
  for (auto _ : state) {
    mapping::SurfelMap model(mapping::SurfelMapConfig{}, seq.truth.front().translation());
    mapping::GroundGrid ground;
    const auto insert = [&](int k, const Eigen::Isometry3d& T) {
      model.recentre(T.translation());
      model.insert_scan(scan_beams(k, T, 0.0));
      ground.recentre(T.translation().head<2>());
      ground.insert(scan_beams(k, T, 0.0), seq.sigma_m);
    };
    const auto align = [&](int k, const Eigen::Isometry3d& guess) {
      const auto beams = scan_beams(k, Eigen::Isometry3d::Identity(), 0.0);
      const auto r = mapping::register_scan(beams, model, guess, registration);
      const Eigen::Matrix<double, 6, 6> information = r.covariance.inverse();
      return mapping::refine_on_ground(beams, ground, r.T_model_scene,
                                       0.5 * (information + information.transpose()), ground_fit)
          .T_local_sensor;
    };
    estimate = scan_to_map(insert, align, seconds);
  }
  report(state, estimate, seconds);
}

void BM_SurfelFromTruth(benchmark::State& state) {
  mapping::SurfelMapConfig config;  // the SLAM's
  std::unique_ptr<mapping::SurfelMap> model;
  const auto insert = [&](int k, const Eigen::Isometry3d& T) {
    if (k == 0) model = std::make_unique<mapping::SurfelMap>(config, T.translation());
    model->recentre(T.translation());
    model->insert_scan(scan_beams(k, T, 0.0));
  };
  const auto align = [&](int k, const Eigen::Isometry3d& T) {
    return mapping::register_scan(scan_beams(k, Eigen::Isometry3d::Identity(), 0.0), *model, T)
        .T_model_scene;
  };
  from_truth(state, insert, align);
}

// The ground refinement alone from the true pose, under a weak prior (1 m, 0.1 rad), onto a
// ground grid of the earlier scans at their true poses.
void BM_GroundFromTruth(benchmark::State& state) {
  std::unique_ptr<mapping::GroundGrid> grid;
  const auto insert = [&](int k, const Eigen::Isometry3d& T) {
    if (k == 0) grid = std::make_unique<mapping::GroundGrid>();
    grid->recentre(T.translation().head<2>());
    grid->insert(scan_beams(k, T, 0.0), sequence().sigma_m);
  };
  Eigen::Matrix<double, 6, 1> sigma;
  sigma << 1, 1, 1, 0.1, 0.1, 0.1;
  const Eigen::Matrix<double, 6, 6> weak = sigma.cwiseProduct(sigma).cwiseInverse().asDiagonal();
  const auto align = [&](int k, const Eigen::Isometry3d& T) {
    mapping::GroundRefinementConfig config;
    config.range_sigma_m = sequence().sigma_m;
    return mapping::refine_on_ground(scan_beams(k, Eigen::Isometry3d::Identity(), 0.0), *grid, T,
                                     mapping::information_about(weak, -T.translation()), config)
        .T_local_sensor;
  };
  from_truth(state, insert, align);
}

// As FromTruth, but each scan (the third to the third last) against a map of every other scan
// at its true pose, ahead as well as behind. A map of the past alone has seen what lies ahead
// only from farther back, and draws a scan back along the track (mapping/README.md): this is
// what the registration's bias comes down to when the map has both sides.
void BM_SurfelFromTruthBothSides(benchmark::State& state) {
  const auto& truth = sequence().truth;
  TruthErrors errors;
  for (auto _ : state) {
    errors = {};
    for (int k = 2; k < kScans - 2; ++k) {
      const auto K = static_cast<std::size_t>(k);
      mapping::SurfelMap model(mapping::SurfelMapConfig{}, truth[K].translation());
      for (int j = 0; j < kScans; ++j)
        if (j != k) model.insert_scan(scan_beams(j, truth[static_cast<std::size_t>(j)], 0.0));
      errors.add(truth[K], mapping::register_scan(scan_beams(k, Eigen::Isometry3d::Identity(), 0.0),
                                                  model, truth[K])
                               .T_model_scene);
    }
  }
  errors.report(state);
}

// Points merged per 0.1 m voxel (the first one kept), as a PCL user would downsample.
class VoxelCloud {
 public:
  void add(const Eigen::Vector3d& p) {
    const Eigen::Vector3i v = (p / 0.1).array().floor().cast<int>();
    const std::uint64_t key = (static_cast<std::uint64_t>(v.x() & 0x1FFFFF) << 42) |
                              (static_cast<std::uint64_t>(v.y() & 0x1FFFFF) << 21) |
                              static_cast<std::uint64_t>(v.z() & 0x1FFFFF);
    if (index_.emplace(key, points_.size()).second) points_.push_back(p);
  }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

 private:
  std::unordered_map<std::uint64_t, std::size_t> index_;
  std::vector<Eigen::Vector3d> points_;
};

// Scan k's points at pose T into `map`.
void pcl_insert(VoxelCloud& map, int k, const Eigen::Isometry3d& T) {
  for (const auto& p : sequence().scans[static_cast<std::size_t>(k)].points) map.add(T * p);
}

// Scan k (voxelled as the map) registered to `map` by `method` from `guess`.
Eigen::Isometry3d pcl_align(mapping::PclMethod method, const VoxelCloud& map, int k,
                            const Eigen::Isometry3d& guess) {
  mapping::PclRegistrationSettings settings;
  settings.max_correspondence_m = 1.0;  // as in registration_bench: a step may be 0.3 m off
  settings.transformation_epsilon = 1e-8;
  VoxelCloud source;
  pcl_insert(source, k, Eigen::Isometry3d::Identity());
  Eigen::Isometry3d T;
  T.matrix() =
      mapping::pcl_register(method, source.points(), map.points(), guess.matrix(), settings)
          .T_target_source;
  return T;
}

void BM_Pcl(benchmark::State& state, mapping::PclMethod method) {
  std::vector<Eigen::Isometry3d> estimate;
  double seconds = 0.0;
  for (auto _ : state) {
    VoxelCloud map;
    const auto insert = [&](int k, const Eigen::Isometry3d& T) { pcl_insert(map, k, T); };
    const auto align = [&](int k, const Eigen::Isometry3d& guess) {
      return pcl_align(method, map, k, guess);
    };
    estimate = scan_to_map(insert, align, seconds);
  }
  report(state, estimate, seconds);
}

void BM_PclFromTruth(benchmark::State& state, mapping::PclMethod method) {
  VoxelCloud map;
  const auto insert = [&](int k, const Eigen::Isometry3d& T) {
    if (k == 0) map = VoxelCloud();
    pcl_insert(map, k, T);
  };
  const auto align = [&](int k, const Eigen::Isometry3d& T) {
    return pcl_align(method, map, k, T);
  };
  from_truth(state, insert, align);
}

}  // namespace

BENCHMARK(BM_Odometry)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Surfel)
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_SurfelThenGround)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Pcl, icp, mapping::PclMethod::icp)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Pcl, gicp, mapping::PclMethod::gicp)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Pcl, ndt, mapping::PclMethod::ndt)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_SurfelFromTruth)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_GroundFromTruth)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SurfelFromTruthBothSides)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_PclFromTruth, gicp, mapping::PclMethod::gicp)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

int main(int argc, char** argv) {
  benchmark::ConsoleReporter reporter;
  std::printf(
      "BM_Surfel/P/N: P 1 with the SLAM's prior on the odometry's step; N 1 with the range "
      "noise taken out of the surfels' covariances\n");
  return crossbench::bench::run_benchmarks(argc, argv, reporter);
}
