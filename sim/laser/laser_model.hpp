#pragma once
// One laser scanner: a scan pattern cast from the sensor pose at each pulse's own time, and
// what comes back: quantized noisy ranges, intensity, and the report's ways of not seeing
// (critical incidence, dark surfaces out of reach, glitter, mixed pixels at depth jumps).
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "robot/messages.hpp"
#include "sim/laser/embree_scene.hpp"
#include "sim/laser/scan_pattern.hpp"
#include "sim/random_stream.hpp"
#include "sim/world_config.hpp"

namespace crossbench::sim::laser {

struct LaserConfig {
  std::string name = "laser";
  std::string mount_link = "laser_mount";
  Eigen::Isometry3d T_mount_sensor = Eigen::Isometry3d::Identity();  // upside down: roll pi
  std::shared_ptr<const ScanPattern> pattern;
  int neighbour_stride = 1;  // pulses back to the spatial neighbour (channels for multi-beam)
  double min_range_m = 0.0;
  double max_range_m = 12.0;  // declared range, reached by a target of reference reflectivity
  double reference_reflectivity = 0.9;
  double resolution_m = 0.005;
  // Range noise, one standard deviation: `sigma_near_m` up to `sigma_break_m`, then far.
  double sigma_near_m = 0.025;
  double sigma_far_m = 0.025;
  double sigma_break_m = 1e9;
  // A depth jump larger than this between neighbouring pulses makes a mixed pixel (a point
  // between the two surfaces) with this probability.
  double mixed_pixel_jump_m = 0.3;
  double mixed_pixel_probability = 0.3;
  bool noise = true;
  bool quantize = true;
  bool mixed_pixels = true;
};

// The presets of the two seeds and a spinning multi-beam scanner.
LaserConfig helpmate_spiral(const SpiralConfig& pattern = {});
LaserConfig rotating_utm30(const RotatingFanConfig& pattern = {});
LaserConfig multi_beam16(const MultiBeamConfig& pattern = {});

class LaserModel {
 public:
  // `robot_material` is the reflectivity and angles of the robot's own body.
  LaserModel(LaserConfig config, std::vector<Material> materials, Material robot_material,
             std::uint64_t seed);

  // Casts the pulses of [t0, t1) from the sensor pose interpolated between T0 (at t0) and
  // T1 (at t1) and appends one return per pulse, in emission order.
  void scan(robot::TimeNs t0, robot::TimeNs t1, const Eigen::Isometry3d& T_world_sensor0,
            const Eigen::Isometry3d& T_world_sensor1, const EmbreeScene& scene, int threads,
            std::vector<robot::LaserReturn>& out);
  // The rays and true hits (range 0 for none) of every pulse of the last scan() call, for
  // ground truth; built on demand from the traced records.
  std::vector<Ray> last_rays() const;
  std::vector<Hit> last_hits() const;
  const LaserConfig& config() const { return config_; }

 private:
  LaserConfig config_;
  std::vector<Material> materials_;  // the world's, then the robot's
  // Per material: the squared cosine of incidence below which nothing returns, and the
  // reflectivity, as the hot loop reads them.
  struct MaterialResponse {
    float cos_min_sq;
    float reflectivity;
  };
  std::vector<MaterialResponse> response_;
  RandomStream noise_, mixing_;
  std::vector<Pulse> pulses_;  // the pattern's scratch, for patterns not tabulated
  std::vector<PulseRun> runs_;
  std::vector<TracedRay> rays_;
  const EmbreeScene* last_scene_ = nullptr;
  // The robot's base is rigid about the sensor, so a tabulated pulse meets it alike on every
  // pass through the table: its echo is traced once per table row (range -1: not yet, 0:
  // none; normal in the sensor frame), for the base's pose about the sensor at that time.
  // A quarter of the flagship's pulses end on the rover itself.
  struct BaseEcho {
    float range = -1.f;
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();
    unsigned primitive = 0;
  };
  std::vector<BaseEcho> base_echoes_;  // one per table row
  std::size_t echoes_traced_ = 0;      // rows whose echo is known
  std::uint64_t scene_of_echoes_ = 0;  // EmbreeScene::serial(); another scene: traced afresh
  Eigen::Isometry3d T_base_sensor_of_echoes_ = Eigen::Isometry3d::Identity();
  std::vector<TracedRay> base_rays_;
  std::vector<std::size_t> base_rows_;
  // Traces the base's echo of every row in runs_ not traced yet, for the sensor at
  // T_world_sensor and the base where the scene has it; forgets all if that pose or the
  // scene changed.
  void trace_base_echoes(const EmbreeScene& scene, const Eigen::Isometry3d& T_world_sensor);
  // The previous scan's last ranges, so that neighbours across calls are seen too.
  std::vector<float> tail_;
};

}  // namespace crossbench::sim::laser
