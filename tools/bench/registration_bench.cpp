// Registration benchmark: two full 3D scans of the rotating UTM-30 in the industrial lab,
// taken 0.3 m and 5 deg apart, the second placed as if taken from the first pose; each
// method starts from the identity. Surfel registration (both multiresolution maps built
// inside the timing, as in the loop) beside PCL's ICP, GICP and NDT on the same points.
// Counters: the error against the known offset (mm, deg). Noise-free and with the UTM's
// range noise.
#include <benchmark/benchmark.h>

#include <octomap/OcTree.h>

#include <cstdio>

#include "mapping/pcl_registration.hpp"
#include "mapping/surfel_map.hpp"
#include "mapping/surfel_registration.hpp"
#include "sim/laser/embree_scene.hpp"
#include "sim/laser/laser_model.hpp"
#include "sim/world.hpp"
#include "tools/bench/bench_main.hpp"
#include "tools/scenario/scenario.hpp"

namespace {

using namespace crossbench;

struct ScanPair {
  std::vector<Eigen::Vector3d> model, scene;
  std::vector<Eigen::Vector3d> model_beams, scene_beams;
  double sigma_m = 0.0;
  Eigen::Isometry3d T_model_scene;  // the truth
  Eigen::Vector3d centre;
  Eigen::Vector3d origin;  // of the model scan
};

ScanPair make_pair(bool noise) {
  const auto scenario =
      tools::load_scenario(std::string(CROSSBENCH_SOURCE_DIR) + "/worlds/lab.yaml");
  const sim::World world = sim::World::build(scenario.world, scenario.seed);
  sim::laser::EmbreeScene scene(world, scenario.robot);
  scene.update(0, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -100)),
               std::vector<double>(scenario.robot.wheels.size(), 0.0));
  sim::laser::LaserConfig config = sim::laser::rotating_utm30();
  config.noise = config.quantize = noise;
  config.mixed_pixels = false;
  const Eigen::Isometry3d T1(Eigen::Translation3d(0, 0, world.terrain().height(0, 0) + 0.8));
  const Eigen::Isometry3d T2 =
      T1 * Eigen::Translation3d(0.2, -0.2, 0.1) *
      Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d(0.1, 0.1, 1).normalized());
  ScanPair pair;
  pair.origin = T1.translation();
  pair.sigma_m = noise ? config.sigma_near_m : 0.0;
  pair.T_model_scene = T2 * T1.inverse();
  pair.centre = T1.translation();
  const Eigen::Isometry3d T_believed_true = pair.T_model_scene.inverse();
  for (int k = 0; k < 2; ++k) {
    sim::laser::LaserModel laser(config, world.materials(), sim::Material{},
                                 static_cast<std::uint64_t>(k + 1));
    std::vector<robot::LaserReturn> returns;
    const Eigen::Isometry3d& T = k == 0 ? T1 : T2;
    laser.scan(0, config.pattern->scan_period(), T, T, scene, 1, returns);
    const std::vector<sim::laser::Ray> rays = laser.last_rays();
    for (std::size_t i = 0; i < returns.size(); ++i) {
      if (returns[i].range <= 0.f) continue;
      const auto& ray = rays[i];
      const Eigen::Vector3d p = (ray.origin + returns[i].range * ray.direction).cast<double>();
      if (k == 0) {
        pair.model.push_back(p);
        pair.model_beams.push_back(ray.direction.cast<double>());
      } else {
        pair.scene.push_back(T_believed_true * p);
        pair.scene_beams.push_back(T_believed_true.linear() * ray.direction.cast<double>());
      }
    }
  }
  return pair;
}

const ScanPair& pair(bool noise) {
  static const ScanPair exact = make_pair(false), noisy = make_pair(true);
  return noise ? noisy : exact;
}

void report_error(benchmark::State& state, const Eigen::Isometry3d& estimate,
                  const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d E = truth.inverse() * estimate;
  state.counters["err_mm"] = 1e3 * E.translation().norm();
  state.counters["err_deg"] = Eigen::AngleAxisd(E.linear()).angle() * 180 / M_PI;
}

mapping::SurfelMap model_map(const ScanPair& p) {
  mapping::SurfelMapConfig config;
  config.finest_cell_m = 0.25;
  mapping::SurfelMap model(config, p.centre);
  for (std::size_t i = 0; i < p.model.size(); ++i)
    model.insert(p.model[i], p.model_beams[i], p.sigma_m);
  return model;
}

// The new scan's own map (statistics only) and its registration to the model, from the
// identity.
Eigen::Isometry3d register_scene(const ScanPair& p, const mapping::SurfelMap& model) {
  mapping::SurfelMapConfig config = model.config();
  config.max_points_per_cell = 0;
  mapping::SurfelMap scene(config, p.centre);
  for (std::size_t i = 0; i < p.scene.size(); ++i)
    scene.insert(p.scene[i], p.scene_beams[i], p.sigma_m);
  return mapping::register_surfels(scene, model, Eigen::Isometry3d::Identity()).T_model_scene;
}

// Both maps built in the timing, as the PCL methods get both clouds.
void BM_Surfel(benchmark::State& state) {
  const ScanPair& p = pair(state.range(0) != 0);
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  for (auto _ : state) estimate = register_scene(p, model_map(p));
  report_error(state, estimate, p.T_model_scene);
}

// What each new scan costs in the loop, where the model is the local map that is there
// already: the scan's own map and its registration.
void BM_SurfelPerScan(benchmark::State& state) {
  const ScanPair& p = pair(state.range(0) != 0);
  const mapping::SurfelMap model = model_map(p);
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  for (auto _ : state) estimate = register_scene(p, model);
  report_error(state, estimate, p.T_model_scene);
}

void BM_Pcl(benchmark::State& state, mapping::PclMethod method) {
  const ScanPair& p = pair(state.range(0) != 0);
  mapping::PclRegistrationSettings settings;
  settings.max_correspondence_m = 1.0;  // the offset is 0.3 m: PCL's 5 cm would see nothing
  settings.transformation_epsilon = 1e-8;
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  for (auto _ : state) {
    const auto r =
        mapping::pcl_register(method, p.scene, p.model, Eigen::Matrix4d::Identity(), settings);
    estimate.matrix() = r.T_target_source;
  }
  report_error(state, estimate, p.T_model_scene);
}

// The beam-based occupancy update of one whole scan (about 21k returns) into a map that
// already holds it, at all three levels, beside OctoMap's insertPointCloud of the same
// returns from the same origin at the finest cell size (one level); both update occupancy
// only. BM_SurfelScanInsert is the whole insert_scan, the points' statistics included.
mapping::SurfelMap map_holding(const std::vector<mapping::ScanBeam>& beams, const ScanPair& p) {
  mapping::SurfelMapConfig config;
  config.finest_cell_m = 0.25;
  mapping::SurfelMap map(config, p.centre);
  map.insert_scan(beams);
  return map;
}

std::vector<mapping::ScanBeam> model_beams(const ScanPair& p) {
  std::vector<mapping::ScanBeam> beams;
  for (const auto& q : p.model) beams.push_back({p.origin, q, 0.0});
  return beams;
}

void BM_SurfelOccupancy(benchmark::State& state) {
  const ScanPair& p = pair(false);
  const std::vector<mapping::ScanBeam> beams = model_beams(p);
  mapping::SurfelMap map = map_holding(beams, p);
  for (auto _ : state) map.update_occupancy(beams);
  state.counters["returns"] = static_cast<double>(beams.size());
}

void BM_SurfelScanInsert(benchmark::State& state) {
  const ScanPair& p = pair(false);
  const std::vector<mapping::ScanBeam> beams = model_beams(p);
  mapping::SurfelMap map = map_holding(beams, p);
  for (auto _ : state) map.insert_scan(beams);
  state.counters["returns"] = static_cast<double>(beams.size());
}

void BM_OctoMapInsert(benchmark::State& state) {
  const ScanPair& p = pair(false);
  octomap::Pointcloud cloud;
  for (const auto& q : p.model)
    cloud.push_back(static_cast<float>(q.x()), static_cast<float>(q.y()),
                    static_cast<float>(q.z()));
  const octomap::point3d origin(static_cast<float>(p.origin.x()), static_cast<float>(p.origin.y()),
                                static_cast<float>(p.origin.z()));
  octomap::OcTree tree(0.25);
  tree.insertPointCloud(cloud, origin);
  for (auto _ : state) tree.insertPointCloud(cloud, origin);
  state.counters["returns"] = static_cast<double>(cloud.size());
}

}  // namespace

BENCHMARK(BM_SurfelOccupancy)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfelScanInsert)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OctoMapInsert)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Surfel)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_SurfelPerScan)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_Pcl, icp, mapping::PclMethod::icp)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK_CAPTURE(BM_Pcl, gicp, mapping::PclMethod::gicp)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);
BENCHMARK_CAPTURE(BM_Pcl, ndt, mapping::PclMethod::ndt)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

int main(int argc, char** argv) {
  benchmark::ConsoleReporter reporter;
  std::printf("Arg 0: noise-free scans, 1: with the UTM-30's range noise\n");
  return crossbench::bench::run_benchmarks(argc, argv, reporter);
}
