#include "mapping/scan_projection.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::mapping {

namespace {
// Returns of one chunk share one pose: at 40 lines/s a chunk of 32 UTM returns lasts 0.7 ms,
// 0.7 mm of travel at 1 m/s, far below the range noise; one pose per return would cost more
// than the maps themselves.
constexpr std::size_t kChunk = 32;
}  // namespace

ScanProjection::ScanProjection(std::vector<SensorMount> mounts, SelfFilter self_filter,
                               double ground_z_base, double max_range_m, double surface_slope,
                               const MixedPixelFilterConfig& mixed_pixels)
    : mounts_(std::move(mounts)),
      self_filter_(std::move(self_filter)),
      ground_z_base_(ground_z_base),
      max_range_m_(max_range_m),
      slope2_(surface_slope * surface_slope) {
  for (const SensorMount& m : mounts_)
    mixed_pixel_filters_.emplace_back(m.neighbour_stride, m.range_sigma_m, mixed_pixels);
}

void ScanProjection::project(const robot::LaserScan& scan, const PoseBuffer& poses,
                             std::vector<Beam>& out) {
  const auto mount = std::find_if(mounts_.begin(), mounts_.end(),
                                  [&](const SensorMount& m) { return m.name == scan.frame; });
  if (mount == mounts_.end()) {
    ++stats_.unknown_sensor;
    return;
  }
  if (poses.empty()) {
    ++stats_.no_pose;
    return;
  }
  MixedPixelFilter& mixed_pixels = mixed_pixel_filters_[mount - mounts_.begin()];
  const std::uint64_t mixed_before = mixed_pixels.dropped();
  mixed_pixels.mark(scan, keep_);
  stats_.mixed_pixels += mixed_pixels.dropped() - mixed_before;
  const std::vector<ReturnTrig>& trig = mixed_pixels.trig();
  const Eigen::Isometry3d& T_base_sensor = mount->T_base_sensor;
  const float origin_height = static_cast<float>(T_base_sensor.translation().z() - ground_z_base_);
  const double range_var = mount->range_sigma_m * mount->range_sigma_m;
  const double angle_var = mount->angle_sigma_rad * mount->angle_sigma_rad;
  // Three range sigmas more than the filter's margin, or the noisy returns from the robot's
  // own body that land just outside it would be mapped as an obstacle around the robot.
  const double self_margin = self_filter_.margin() + 3.0 * mount->range_sigma_m;
  const auto& returns = scan.returns;
  for (std::size_t first = 0; first < returns.size(); first += kChunk) {
    const std::size_t last = std::min(first + kChunk, returns.size());
    const robot::TimeNs mid =
        returns[first].stamp + (returns[last - 1].stamp - returns[first].stamp) / 2;
    const Eigen::Isometry3d T_map_sensor = *poses.T_map_base(mid) * T_base_sensor;
    const Eigen::Vector3f origin = T_map_sensor.translation().cast<float>();
    for (std::size_t i = first; i < last; ++i) {
      const robot::LaserReturn& r = returns[i];
      if (!(r.range > 0.f)) {
        ++stats_.no_returns;
        continue;
      }
      if (r.range > max_range_m_) {
        ++stats_.out_of_range;
        continue;
      }
      if (!keep_[i]) continue;
      const ReturnTrig& t = trig[i];  // the filter's, as it computed them
      const double ce = t.cos_elevation;
      const Eigen::Vector3d u_sensor =
          mount->correction
              ? corrected_direction(r, mount->correction->mount, mount->correction->characteristic)
              : Eigen::Vector3d(ce * t.cos_azimuth, ce * t.sin_azimuth, t.sin_elevation);
      const Eigen::Vector3d p_sensor = u_sensor * double(r.range);
      const Eigen::Vector3d p_base = T_base_sensor * p_sensor;
      if (self_filter_.is_robot(p_base, self_margin)) {
        ++stats_.self_hits;
        continue;
      }
      const Eigen::Vector3d p_map = T_map_sensor * p_sensor;
      // Height error of the return against the surface it hit: the range error moves the
      // point along the beam (uz vertically, c sideways), the direction error across it (c
      // vertically, uz sideways); on a surface of slope k a sideways error of d is a height
      // error of k d. Without that term a ramp's returns fail the gate and lift it.
      const double uz = (p_map - T_map_sensor.translation()).z() / r.range;
      const double c2 = 1.0 - uz * uz;
      const double var = range_var * (uz * uz + slope2_ * c2) +
                         angle_var * r.range * r.range * (c2 + slope2_ * uz * uz);
      Beam b;
      b.origin = origin;
      b.end = p_map.cast<float>();
      b.origin_height = origin_height;
      b.end_height = static_cast<float>(p_base.z() - ground_z_base_);
      b.height_sigma = static_cast<float>(std::sqrt(var));
      out.push_back(b);
      ++stats_.returns;
    }
  }
}

}  // namespace crossbench::mapping
