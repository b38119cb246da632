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
    const double critical = std::cos(m.critical_incidence);
    const double cos_min = m.specular ? std::max(critical, std::cos(m.specular_cone)) : critical;
    response_.push_back(
        {static_cast<float>(cos_min * cos_min), static_cast<float>(m.reflectivity)});
  }
}

std::vector<Ray> LaserModel::last_rays() const {
  std::vector<Ray> rays;
  rays.reserve(rays_.size());
  for (const TracedRay& r : rays_) {
    rays.push_back(r.ray());
    rays.back().t_far = static_cast<float>(config_.max_range_m);
  }
  return rays;
}

std::vector<Hit> LaserModel::last_hits() const {
  std::vector<Hit> hits;
  hits.reserve(rays_.size());
  for (const TracedRay& r : rays_) hits.push_back(last_scene_ ? last_scene_->hit(r) : Hit{});
  return hits;
}

void LaserModel::trace_base_echoes(const EmbreeScene& scene,
                                   const Eigen::Isometry3d& T_world_sensor) {
  const Eigen::Isometry3d T_base_sensor = scene.T_world_base().inverse() * T_world_sensor;
  if (scene.serial() != scene_of_echoes_ ||
      !(T_base_sensor.matrix() - T_base_sensor_of_echoes_.matrix()).isZero(1e-9)) {
    base_echoes_.clear();
    echoes_traced_ = 0;
    scene_of_echoes_ = scene.serial();
    T_base_sensor_of_echoes_ = T_base_sensor;
  }
  if (!runs_.empty() && echoes_traced_ == runs_.front().table_rows) return;  // every row known
  const Eigen::Matrix3f R = T_base_sensor.linear().cast<float>();
  const Eigen::Vector3f o = T_base_sensor.translation().cast<float>();
  const float near = static_cast<float>(config_.min_range_m);
  const float far = static_cast<float>(config_.max_range_m);
  base_rays_.clear();
  base_rows_.clear();
  for (const PulseRun& run : runs_) {
    const std::size_t first = static_cast<std::size_t>(run.first_row);
    base_echoes_.resize(run.table_rows);
    for (std::size_t j = 0; j < run.count; ++j) {
      BaseEcho& echo = base_echoes_[first + j];
      if (echo.range >= 0.f) continue;
      echo.range = 0.f;  // traced below, once even if the row comes twice
      ++echoes_traced_;
      const Pulse& p = run.first[j];
      base_rays_.emplace_back().set(
          o, R * Eigen::Vector3f(p.direction[0], p.direction[1], p.direction[2]), near, far);
      base_rows_.push_back(first + j);
    }
  }
  scene.trace_base(base_rays_);
  const Eigen::Matrix3f R_sensor_base = R.transpose();
  for (std::size_t k = 0; k < base_rays_.size(); ++k) {
    const TracedRay& r = base_rays_[k];
    if (!r.hit()) continue;
    base_echoes_[base_rows_[k]] = {r.t_far, R_sensor_base * Eigen::Vector3f(r.ng_x, r.ng_y, r.ng_z),
                                   r.prim_id};
  }
}

void LaserModel::scan(robot::TimeNs t0, robot::TimeNs t1, const Eigen::Isometry3d& T_world_sensor0,
                      const Eigen::Isometry3d& T_world_sensor1, const EmbreeScene& scene,
                      int threads, std::vector<robot::LaserReturn>& out) {
  pulses_.clear();
  runs_.clear();
  config_.pattern->pulse_runs(t0, t1, pulses_, runs_);
  std::size_t n = 0;
  for (const PulseRun& run : runs_) n += run.count;
  rays_.resize(n);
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
  const double per_ns = t1 > t0 ? 1.0 / static_cast<double>(t1 - t0) : 0.0;
  // How far into [t0, t1] a pulse leaves, 0 to 1.
  const auto fraction = [&](const Pulse& p, const PulseRun& run) {
    return static_cast<float>(static_cast<double>(p.time + run.time_offset - t0) * per_ns);
  };
  const float near = static_cast<float>(config_.min_range_m);
  const float far = static_cast<float>(config_.max_range_m);
  bool tabulated = true;
  for (const PulseRun& run : runs_) tabulated = tabulated && run.first_row >= 0;
  if (tabulated) trace_base_echoes(scene, T_world_sensor1);
  TracedRay* ray = rays_.data();
  for (const PulseRun& run : runs_) {
    const Pulse* const end = run.first + run.count;
    // A pulse with an echo on the base looks for nearer hits only.
    const BaseEcho* echo = tabulated ? base_echoes_.data() + run.first_row : nullptr;
    const auto reach = [&] {
      const float base = echo != nullptr ? (echo++)->range : 0.f;
      return base > 0.f ? base : far;
    };
    if (R0 == R1 && o0 == o1) {
      // A sensor at rest (a standing robot, the scan command): one pose for all pulses.
      for (const Pulse* p = run.first; p != end; ++p, ++ray) {
        const Eigen::Vector3f d(p->direction[0], p->direction[1], p->direction[2]);
        ray->set(o0, R0 * d, near, reach());
      }
      continue;
    }
    for (const Pulse* p = run.first; p != end; ++p, ++ray) {
      const float a = fraction(*p, run);
      const Eigen::Vector3f d(p->direction[0], p->direction[1], p->direction[2]);
      ray->set((1.f - a) * o0 + a * o1, (1.f - a) * (R0 * d) + a * (R1 * d), near, reach());
    }
  }

  // Rays are independent and their noise is keyed by pulse number, so splitting the work
  // over threads changes nothing in the result.
  const auto trace = [&](std::size_t begin, std::size_t end) {
    if (tabulated)
      scene.trace_except_base(rays_, begin, end);
    else
      scene.trace(rays_, begin, end);
  };
  const int workers = std::clamp(threads, 1, 64);
  if (workers == 1 || n < 4096) {
    trace(0, n);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) {
      const std::size_t begin = n * w / workers, end = n * (w + 1) / workers;
      pool.emplace_back([&, begin, end] { trace(begin, end); });
    }
    for (auto& t : pool) t.join();
  }
  // Where nothing nearer was hit, a known echo on the base is the hit, its normal turned
  // with the sensor as the pulse's direction was.
  if (tabulated) {
    std::size_t i = 0;
    for (const PulseRun& run : runs_) {
      for (std::size_t j = 0; j < run.count; ++j, ++i) {
        const BaseEcho& echo = base_echoes_[static_cast<std::size_t>(run.first_row) + j];
        if (echo.range <= 0.f || rays_[i].hit()) continue;
        const float a = fraction(run.first[j], run);
        scene.set_base_hit(rays_[i], echo.range,
                           (1.f - a) * (R0 * echo.normal) + a * (R1 * echo.normal), echo.primitive);
      }
    }
  }
  last_scene_ = &scene;
  const HitLookup lookup = scene.lookup();

  const std::size_t first = out.size();
  out.reserve(first + n);
  const double inverse_resolution = config_.resolution_m > 0.0 ? 1.0 / config_.resolution_m : 0.0;
  const bool quantize = config_.quantize && config_.resolution_m > 0.0;
  // The configuration in locals: the loop's stores into `out` would make the compiler
  // reload every member on every pulse.
  const bool noise = config_.noise;
  const double sigma_near = config_.sigma_near_m, sigma_far = config_.sigma_far_m;
  const double sigma_break = config_.sigma_break_m, resolution = config_.resolution_m;
  const double min_range = config_.min_range_m, max_range = config_.max_range_m;
  const float reference = static_cast<float>(config_.reference_reflectivity);
  const float inverse_ref = static_cast<float>(1.0 / config_.reference_reflectivity);
  const float max_range_sq = static_cast<float>(config_.max_range_m * config_.max_range_m);
  const std::size_t stride = static_cast<std::size_t>(std::max(1, config_.neighbour_stride));
  const float jump = static_cast<float>(config_.mixed_pixel_jump_m);
  const bool mixed_pixels = config_.mixed_pixels;
  const double mixed_pixel_probability = config_.mixed_pixel_probability;
  std::size_t i = 0;
  for (const PulseRun& run : runs_) {
    for (std::size_t j = 0; j < run.count; ++j, ++i) {
      const Pulse& p = run.first[j];
      const std::uint64_t index = p.index + run.index_offset;
      const TracedRay& ray = rays_[i];
      robot::LaserReturn& r = out.emplace_back(
          robot::LaserReturn{p.time + run.time_offset, p.azimuth, p.elevation, 0.f, 0.f, p.beam});
      if (!ray.hit()) continue;
      const Incidence incidence = lookup.incidence(ray);
      const std::size_t mi = static_cast<std::size_t>(incidence.material);
      const MaterialResponse& m = response_[mi];
      // Both tests below on squares, as |n . d| against cos * |n|: the branches wait for no
      // square root or division (those then run beside the noise).
      // Beyond the critical angle the beam slides off; a glittering surface mirrors it away
      // unless it meets it nearly head on (the tighter of the two cosines per material).
      const float dot = incidence.abs_dot, norm_sq = incidence.normal_norm_sq;
      if (dot * dot < m.cos_min_sq * norm_sq) continue;
      // Lidar equation: the echo falls as reflectivity x cos(incidence) / range^2; the
      // detector needs what a reference target gives at the declared range. So a target of
      // reflectivity rho is seen to max_range sqrt(rho cos / ref): 12 m bright, 4 m at 0.1.
      // Here range^2 ref > max_range^2 rho |n . d| / |n|, squared.
      const float t = ray.t_far;
      const float lhs = t * t * reference, rhs = max_range_sq * m.reflectivity * dot;
      if (lhs * lhs * norm_sq > rhs * rhs) continue;
      double range = t;
      // The echo's strength at the true range: rho cos / (ref max(1, range^2)), cos clamped
      // at 1 (a direction blended between two poses is a unit vector only to 1e-7), with one
      // square root and one division: the divider was this loop's hot spot (perf annotate).
      const float norm = std::sqrt(norm_sq);
      const float intensity = std::min(
          1.f, m.reflectivity * inverse_ref * std::min(dot, norm) / (norm * std::max(1.f, t * t)));
      if (noise)
        range += (range <= sigma_break ? sigma_near : sigma_far) * noise_.gaussian_ziggurat(index);
      if (range < min_range || range <= 0.0) continue;
      // Rounding to the nearest step by adding and taking away 2^52 (exact for ranges below
      // 2^51 steps): two additions, no conversion to integer and back, no libm call.
      if (quantize) range = ((range * inverse_resolution + 0x1p52) - 0x1p52) * resolution;
      if (range < min_range || range > max_range) continue;
      r.range = static_cast<float>(range);
      r.intensity = intensity;

      if (!mixed_pixels) continue;
      // A beam whose footprint straddles a depth jump returns a blend of the two surfaces
      // (the neighbour as returned, after its own blending: pulses are taken in order).
      float neighbour;
      if (i >= stride) {
        neighbour = out[first + i - stride].range;
      } else if (tail_.size() >= stride - i) {
        neighbour = tail_[tail_.size() - (stride - i)];
      } else {
        continue;
      }
      if (neighbour <= 0.f || std::abs(r.range - neighbour) <= jump) continue;
      if (mixing_.uniform(2 * index) >= mixed_pixel_probability) continue;
      const double u = mixing_.uniform(2 * index + 1);
      r.range = static_cast<float>(neighbour + u * (r.range - neighbour));
    }
  }

  if (config_.mixed_pixels) {
    tail_.clear();
    for (std::size_t i = n > stride ? n - stride : 0; i < n; ++i)
      tail_.push_back(out[first + i].range);
  }
}

}  // namespace crossbench::sim::laser
