// Laser benchmark: pulses per second of the whole laser model (pattern, per-pulse poses,
// tracing, noise, materials) against raw Embree tracing of the very same rays on the same
// kind of scene (the static triangles traced directly, as EmbreeScene does), in its fastest
// call pattern (rtcIntersect1M, COHERENT), in the same run, alternating scan by scan. Scene: 100 x
// 100 m of rough terrain at 0.1 m (2,000,000 triangles) and 300 objects; the sensor 1 m above the
// ground at the centre.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "robot/robot_model.hpp"
#include "sim/laser/embree_scene.hpp"
#include "sim/laser/laser_model.hpp"
#include "sim/random_stream.hpp"
#include "sim/world.hpp"
#include "tools/bench/bench_main.hpp"

namespace {

using namespace crossbench;

struct Fixture {
  Fixture()
      : world(make_world()),
        rover(robot::load_robot_model(std::string(CROSSBENCH_SOURCE_DIR) +
                                      "/robot/models/field_rover.urdf")),
        scene(world, rover) {
    // The rover itself is left out (far below): the baseline traces the world alone.
    scene.update(0, Eigen::Isometry3d(Eigen::Translation3d(0, 0, -1000)),
                 std::vector<double>(rover.wheels.size(), 0.0));
    T_world_sensor =
        Eigen::Isometry3d(Eigen::Translation3d(0, 0, world.terrain().height(0, 0) + 1.0));
    build_raw_scene();
  }
  ~Fixture() {
    rtcReleaseScene(raw_static);
    rtcReleaseDevice(device);
  }

  static sim::World make_world() {
    sim::WorldConfig config;
    config.terrain.size_x_m = 100.0;
    config.terrain.size_y_m = 100.0;
    config.terrain.resolution_m = 0.1;
    config.terrain.generators.push_back(sim::FractalTerrain{0.15, 0.8, 0.4, 32.0});
    config.terrain.generators.push_back(sim::RockTerrain{2000, 0.08, 0.3, 0.6});
    config.materials[0].reflectivity = 0.6;
    const sim::RandomStream random(1, "bench.objects");
    for (int i = 0; i < 300; ++i) {
      sim::ObjectConfig o;
      o.kind = i % 2 ? sim::ObjectConfig::Kind::kBox : sim::ObjectConfig::Kind::kCylinder;
      o.box_size = Eigen::Vector3d(0.5 + random.uniform(4 * i), 0.5 + random.uniform(4 * i + 1),
                                   0.4 + random.uniform(4 * i + 2));
      o.radius_m = 0.2 + 0.3 * random.uniform(4 * i + 3);
      o.position = Eigen::Vector3d(random.uniform(8 * i + 5, -48.0, 48.0),
                                   random.uniform(8 * i + 6, -48.0, 48.0), 0.0);
      config.objects.push_back(o);
    }
    return sim::World::build(config, 1);
  }

  void build_raw_scene() {
    device = rtcNewDevice(sim::laser::kEmbreeDeviceConfig);  // the model's own kernels
    raw_static = rtcNewScene(device);
    rtcSetSceneBuildQuality(raw_static, RTC_BUILD_QUALITY_LOW);
    rtcSetSceneFlags(raw_static, RTC_SCENE_FLAG_ROBUST);
    const auto& mesh = world.static_mesh();
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, mesh.vertices.size()));
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      std::memcpy(v + 3 * i, mesh.vertices[i].data(), 12);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      std::memcpy(t + 3 * i, mesh.triangles[i].data(), 12);
    rtcCommitGeometry(g);
    rtcAttachGeometry(raw_static, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(raw_static);
  }

  sim::World world;
  robot::RobotModel rover;
  sim::laser::EmbreeScene scene;
  Eigen::Isometry3d T_world_sensor;
  RTCDevice device = nullptr;
  RTCScene raw_static = nullptr;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

sim::laser::LaserConfig preset(int which) {
  return which == 0 ? sim::laser::helpmate_spiral() : sim::laser::rotating_utm30();
}

constexpr robot::TimeNs kStep =
    6'250'000;  // the simulator's physics step: pulses come in these windows

// One full 3D scan of the model as the simulator runs it: one call per physics step, the
// returns buffer emptied before each (the simulator copies them into its slices).
struct ScanCount {
  std::size_t pulses = 0, returns = 0;
};
ScanCount model_scan(sim::laser::LaserModel& laser, std::vector<robot::LaserReturn>& out,
                     bool count_returns) {
  Fixture& f = fixture();
  ScanCount count;
  const robot::TimeNs scan = laser.config().pattern->scan_period();
  for (robot::TimeNs t = 0; t < scan; t += kStep) {
    out.clear();
    laser.scan(t, t + kStep, f.T_world_sensor, f.T_world_sensor, f.scene, 1, out);
    count.pulses += out.size();
    if (!count_returns) continue;
    for (const auto& r : out) count.returns += r.range > 0.f;
  }
  return count;
}

// The same rays in Embree's layout, one stream per physics step as the model traces them.
std::vector<std::vector<RTCRayHit>> raw_batches(sim::laser::LaserModel& laser) {
  Fixture& f = fixture();
  const robot::TimeNs scan = laser.config().pattern->scan_period();
  std::vector<std::vector<RTCRayHit>> batches;
  std::vector<robot::LaserReturn> out;
  for (robot::TimeNs t = 0; t < scan; t += kStep) {
    laser.scan(t, t + kStep, f.T_world_sensor, f.T_world_sensor, f.scene, 1, out);
    const std::vector<sim::laser::Ray> rays = laser.last_rays();
    std::vector<RTCRayHit> batch(rays.size());
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const auto& r = rays[i];
      RTCRayHit& q = batch[i];
      q.ray.org_x = r.origin.x(), q.ray.org_y = r.origin.y(), q.ray.org_z = r.origin.z();
      q.ray.dir_x = r.direction.x(), q.ray.dir_y = r.direction.y(), q.ray.dir_z = r.direction.z();
      q.ray.tnear = r.t_near, q.ray.tfar = r.t_far, q.ray.time = 0.f, q.ray.mask = 0xFFFFFFFFu;
      q.ray.id = static_cast<unsigned>(i), q.ray.flags = 0;
      q.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    }
    batches.push_back(std::move(batch));
  }
  return batches;
}

std::size_t raw_scan(std::vector<std::vector<RTCRayHit>>& work) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  std::size_t rays = 0;
  for (auto& batch : work) {
    rtcIntersect1M(fixture().raw_static, &context, batch.data(),
                   static_cast<unsigned>(batch.size()), sizeof(RTCRayHit));
    rays += batch.size();
  }
  return rays;
}

// The model and raw Embree on the same rays, alternating scan by scan (each goes first every
// other time), each timed on its own: this VM's speed drifts by tens of percent between
// seconds, which separate benchmarks a few seconds apart would read as a ratio.
void BM_ModelBesideRawEmbree(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  sim::laser::LaserModel laser(preset(static_cast<int>(state.range(0))),
                               fixture().world.materials(), sim::Material{}, 1);
  const std::vector<std::vector<RTCRayHit>> batches = raw_batches(laser);
  std::vector<std::vector<RTCRayHit>> work = batches;
  std::vector<robot::LaserReturn> out;
  double model_s = 0.0, raw_s = 0.0;
  std::size_t pulses = 0, rays = 0, iteration = 0;
  for (auto _ : state) {
    work = batches;  // fresh tfar and hit ids every time, outside both timings
    const bool model_first = iteration++ % 2 == 0;
    for (int k = 0; k < 2; ++k) {
      const auto begin = Clock::now();
      if ((k == 0) == model_first) {
        pulses += model_scan(laser, out, false).pulses;
        model_s += std::chrono::duration<double>(Clock::now() - begin).count();
      } else {
        rays += raw_scan(work);
        raw_s += std::chrono::duration<double>(Clock::now() - begin).count();
      }
    }
  }
  const ScanCount count = model_scan(laser, out, true);  // untimed
  std::size_t hits = 0, traced = 0;
  for (const auto& b : work) {
    for (const auto& q : b) hits += q.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    traced += b.size();
  }
  state.counters["model_pulses_per_s"] = static_cast<double>(pulses) / model_s;
  state.counters["raw_rays_per_s"] = static_cast<double>(rays) / raw_s;
  state.counters["keeps"] =
      (static_cast<double>(pulses) / model_s) / (static_cast<double>(rays) / raw_s);
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(traced);
  state.counters["return_fraction"] =
      static_cast<double>(count.returns) / static_cast<double>(count.pulses);
  state.SetLabel(state.range(0) == 0 ? "helpmate_spiral" : "rotating_utm30");
}

BENCHMARK(BM_ModelBesideRawEmbree)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(3.0);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.run_type != Run::RT_Iteration) continue;
      const auto model = r.counters.find("model_pulses_per_s");
      const auto raw = r.counters.find("raw_rays_per_s");
      if (model != r.counters.end() && raw != r.counters.end())
        lines_.push_back({r.report_label, model->second.value, raw->second.value,
                          r.counters.at("hit_fraction").value});
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nscene: %zu triangles, 300 objects, sensor 1 m above the ground; one thread\n",
                fixture().world.static_mesh().triangles.size());
    for (const auto& l : lines_) {
      std::printf(
          "%s: model %.2f M pulses/s, raw Embree %.2f M rays/s (hit fraction %.2f): the model "
          "keeps %.0f %%\n",
          l.label.c_str(), l.model / 1e6, l.raw / 1e6, l.hit_fraction, 100.0 * l.model / l.raw);
    }
  }

 private:
  struct Line {
    std::string label;
    double model, raw, hit_fraction;
  };
  std::vector<Line> lines_;
};

}  // namespace

int main(int argc, char** argv) {
  RatioReporter reporter;
  return crossbench::bench::run_benchmarks(argc, argv, reporter);
}
