#include "sim/laser/laser_model.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

namespace crossbench::sim::laser {

LaserConfig helpmate_spiral(const SpiralConfig& pattern) {
  LaserConfig c;
  c.name = "spiral";
  c.pattern = make_spiral(pattern);
  c.min_range_m = 0.0;
  c.max_range_m = 12.0;  // Table 1: 0-12 m declared
  c.resolution_m = 0.005;
  c.sigma_near_m = c.sigma_far_m = 0.025;  // "accuracy 25 mm", read as one standard deviation
  return c;
}

LaserConfig rotating_utm30(const RotatingFanConfig& pattern) {
  LaserConfig c;
  c.name = "utm30";
  c.pattern = make_rotating_fan(pattern);
  c.min_range_m = 0.1;
  c.max_range_m = 30.0;
  c.resolution_m = 0.001;
  c.sigma_near_m = 0.030;  // datasheet: +-30 mm to 10 m, +-50 mm to 30 m
  c.sigma_far_m = 0.050;
  c.sigma_break_m = 10.0;
  return c;
}

LaserConfig multi_beam16(const MultiBeamConfig& pattern) {
  LaserConfig c;
  c.name = "multibeam16";
  c.pattern = make_multi_beam(pattern);
  c.neighbour_stride = pattern.channels;
  c.min_range_m = 0.5;
  c.max_range_m = 100.0;
  c.resolution_m = 0.002;
  c.sigma_near_m = c.sigma_far_m = 0.03;
  return c;
}

LaserModel::LaserModel(LaserConfig config, std::vector<Material> materials, Material robot_material,
                       std::uint64_t seed)
    : config_(std::move(config)),
      materials_(std::move(materials)),
      noise_(seed, "laser." + config_.name + ".noise"),
      mixing_(seed, "laser." + config_.name + ".mixing") {
  materials_.push_back(robot_material);
  for (const auto& m : materials_) {
    cos_critical_.push_back(std::cos(m.critical_incidence));
    cos_specular_.push_back(std::cos(m.specular_cone));
  }
}

void LaserModel::scan(robot::TimeNs t0, robot::TimeNs t1, const Eigen::Isometry3d& T_world_sensor0,
                      const Eigen::Isometry3d& T_world_sensor1, const EmbreeScene& scene,
                      int threads, std::vector<robot::LaserReturn>& out) {
  pulses_.clear();
  config_.pattern->pulses(t0, t1, pulses_);
  const std::size_t n = pulses_.size();
  rays_.resize(n);
  hits_.resize(n);
  if (n == 0) return;

  // Each pulse leaves from the pose of its own moment: the motion during a sweep skews it
  // exactly as it skews a real one.
  // Within one physics step the sensor turns by milliradians: blending the directions that
  // the two end poses give is the interpolated rotation to within theta^2 / 8 (1e-7 here),
  // at two matrix-vector products a pulse and no normalization.
  const Eigen::Matrix3f R0 = T_world_sensor0.linear().cast<float>();
  const Eigen::Matrix3f R1 = T_world_sensor1.linear().cast<float>();
  const Eigen::Vector3f o0 = T_world_sensor0.translation().cast<float>();
  const Eigen::Vector3f o1 = T_world_sensor1.translation().cast<float>();
  const double span = static_cast<double>(t1 - t0);
  for (std::size_t i = 0; i < n; ++i) {
    const Pulse& p = pulses_[i];
    const float a = span > 0 ? static_cast<float>(static_cast<double>(p.time - t0) / span) : 0.f;
    const Eigen::Vector3f d(p.direction[0], p.direction[1], p.direction[2]);
    rays_[i].origin = (1.f - a) * o0 + a * o1;
    rays_[i].direction = (1.f - a) * (R0 * d) + a * (R1 * d);
    rays_[i].t_near = static_cast<float>(config_.min_range_m);
    rays_[i].t_far = static_cast<float>(config_.max_range_m);
  }

  // Rays are independent and their noise is keyed by pulse number, so splitting the work
  // over threads changes nothing in the result.
  const int workers = std::clamp(threads, 1, 64);
  if (workers == 1 || n < 4096) {
    scene.trace(rays_, hits_, 0, n);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) {
      const std::size_t begin = n * w / workers, end = n * (w + 1) / workers;
      pool.emplace_back([&, begin, end] { scene.trace(rays_, hits_, begin, end); });
    }
    for (auto& t : pool) t.join();
  }

  const std::size_t first = out.size();
  out.resize(first + n);
  const double ref = config_.reference_reflectivity;
  const double max_range_sq = config_.max_range_m * config_.max_range_m;
  // Pulses come in order, so each Box-Muller draw serves two consecutive pulses.
  std::uint64_t cached_pair = ~std::uint64_t{0};
  double pair_noise[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    const Pulse& p = pulses_[i];
    const Hit& h = hits_[i];
    robot::LaserReturn& r = out[first + i];
    r.stamp = p.time;
    r.azimuth = p.azimuth;
    r.elevation = p.elevation;
    r.beam = p.beam;
    r.range = 0.f;
    r.intensity = 0.f;
    if (h.range <= 0.f) continue;
    const std::size_t mi = static_cast<std::size_t>(h.material);
    const Material& m = materials_[mi];
    const double cos_incidence =
        std::clamp(static_cast<double>(-h.normal.dot(rays_[i].direction)), 0.0, 1.0);
    // Beyond the critical angle the beam slides off; a glittering surface mirrors it away
    // unless it meets it nearly head on. (Compared as cosines: no acos per pulse.)
    if (cos_incidence < cos_critical_[mi]) continue;
    if (m.specular && cos_incidence < cos_specular_[mi]) continue;
    // Lidar equation: the echo falls as reflectivity x cos(incidence) / range^2; the
    // detector needs what a reference target gives at the declared range. So a target of
    // reflectivity rho is seen to max_range sqrt(rho cos / ref): 12 m bright, 4 m at 0.1.
    const double echo = m.reflectivity * cos_incidence;
    if (static_cast<double>(h.range) * h.range * ref > max_range_sq * echo) continue;
    double range = h.range;
    if (config_.noise) {
      const double sigma =
          range <= config_.sigma_break_m ? config_.sigma_near_m : config_.sigma_far_m;
      if (p.index / 2 != cached_pair) {
        cached_pair = p.index / 2;
        noise_.gaussian_pair(cached_pair, pair_noise);
      }
      range += sigma * pair_noise[p.index % 2];
    }
    if (config_.quantize && config_.resolution_m > 0.0)
      range = std::round(range / config_.resolution_m) * config_.resolution_m;
    if (range < config_.min_range_m || range > config_.max_range_m) continue;
    r.range = static_cast<float>(range);
    r.intensity = static_cast<float>(std::min(1.0, echo / (ref * std::max(1.0, range * range))));
  }

  if (config_.mixed_pixels) {
    // A beam whose footprint straddles a depth jump returns a blend of the two surfaces.
    const std::size_t stride = static_cast<std::size_t>(std::max(1, config_.neighbour_stride));
    for (std::size_t i = 0; i < n; ++i) {
      float neighbour;
      if (i >= stride) {
        neighbour = out[first + i - stride].range;
      } else if (tail_.size() >= stride - i) {
        neighbour = tail_[tail_.size() - (stride - i)];
      } else {
        continue;
      }
      robot::LaserReturn& r = out[first + i];
      if (r.range <= 0.f || neighbour <= 0.f) continue;
      if (std::abs(r.range - neighbour) <= config_.mixed_pixel_jump_m) continue;
      if (mixing_.uniform(2 * pulses_[i].index) >= config_.mixed_pixel_probability) continue;
      const double u = mixing_.uniform(2 * pulses_[i].index + 1);
      r.range = static_cast<float>(neighbour + u * (r.range - neighbour));
    }
    tail_.clear();
    for (std::size_t i = n > stride ? n - stride : 0; i < n; ++i)
      tail_.push_back(out[first + i].range);
  }
}

}  // namespace crossbench::sim::laser
