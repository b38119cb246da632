#include "mapping/scan_deskew.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::mapping {
namespace {

// Returns this close in time share one pose: at 40 kHz a chunk spans under a millisecond, a
// millimetre at 1 m/s.
constexpr std::size_t kChunk = 32;

}  // namespace

std::optional<DeskewedScan> deskew_scan(const std::vector<robot::LaserReturn>& returns,
                                        const PoseBuffer& poses,
                                        const Eigen::Isometry3d& T_base_sensor,
                                        robot::TimeNs reference, double range_sigma_m) {
  const auto T_map_base_ref = poses.T_map_base(reference);
  if (!T_map_base_ref) return std::nullopt;
  DeskewedScan out;
  out.reference = reference;
  out.T_map_sensor = *T_map_base_ref * T_base_sensor;
  const Eigen::Isometry3d T_ref_map = out.T_map_sensor.inverse();
  out.beams.reserve(returns.size());
  for (std::size_t first = 0; first < returns.size(); first += kChunk) {
    const std::size_t last = std::min(first + kChunk, returns.size());
    const robot::TimeNs mid =
        returns[first].stamp + (returns[last - 1].stamp - returns[first].stamp) / 2;
    // The sensor at the chunk's time, in the reference sensor frame.
    const Eigen::Isometry3d T_ref_sensor = T_ref_map * *poses.T_map_base(mid) * T_base_sensor;
    const Eigen::Vector3d origin = T_ref_sensor.translation();
    for (std::size_t i = first; i < last; ++i) {
      const robot::LaserReturn& r = returns[i];
      if (!(r.range > 0.f)) continue;
      const double ce = std::cos(r.elevation);
      const Eigen::Vector3d u(ce * std::cos(r.azimuth), ce * std::sin(r.azimuth),
                              std::sin(r.elevation));
      out.beams.push_back({origin, T_ref_sensor * (double(r.range) * u), range_sigma_m});
    }
  }
  return out;
}

}  // namespace crossbench::mapping
