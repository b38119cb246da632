#include "mapping/mixed_pixel_filter.hpp"

#include <algorithm>
#include <cmath>

namespace crossbench::mapping {

MixedPixelFilter::MixedPixelFilter(int stride, double range_sigma_m,
                                   const MixedPixelFilterConfig& config)
    : stride_(static_cast<std::size_t>(std::max(1, stride))),
      min_jump_m_(static_cast<float>(config.min_jump_sigmas * range_sigma_m)),
      sin_max_angle_(static_cast<float>(std::sin(config.max_angle_rad))) {}

// Whether the line from return a to its neighbour b runs within the angle of a's beam: the
// sine of the angle at a between the beam back to the sensor and the line to b is
// |a x b| / (|a| |b - a|).
MixedPixelFilter::Side MixedPixelFilter::side(const Point& a, const Point& b) const {
  if (!(b.range > 0.f)) return Side::kUnknown;
  if (std::abs(a.range - b.range) <= min_jump_m_) return Side::kSurface;
  const float across = a.p.cross(b.p).norm();
  return across < sin_max_angle_ * a.range * (b.p - a.p).norm() ? Side::kVeiled : Side::kSurface;
}

void MixedPixelFilter::mark(const robot::LaserScan& scan, std::vector<std::uint8_t>& keep) {
  const auto& returns = scan.returns;
  const std::size_t n = returns.size();
  keep.assign(n, 1);
  points_.resize(n);
  trig_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const robot::LaserReturn& r = returns[i];
    Point& q = points_[i];
    ReturnTrig& t = trig_[i];
    q.range = r.range > 0.f ? r.range : 0.f;
    // No echo, no point: side() never reads it (most pulses of a scan up into the sky).
    if (q.range == 0.f) {
      q.p.setZero();
      t = ReturnTrig{};
      continue;
    }
    t = {std::cos(r.elevation), std::cos(r.azimuth), std::sin(r.azimuth), std::sin(r.elevation)};
    q.p = q.range * Eigen::Vector3f(t.cos_elevation * t.cos_azimuth,
                                    t.cos_elevation * t.sin_azimuth, t.sin_elevation);
  }
  // A lost slice breaks the chain of neighbours.
  const bool continues = have_tail_ && scan.sequence == next_sequence_;
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = points_[i];
    if (!(a.range > 0.f)) continue;
    const Point* before = i >= stride_ ? &points_[i - stride_]
                          : continues && tail_.size() >= stride_ - i
                              ? &tail_[tail_.size() - (stride_ - i)]
                              : nullptr;
    const Point* after = i + stride_ < n ? &points_[i + stride_] : nullptr;
    const Side s0 = before ? side(a, *before) : Side::kUnknown;
    const Side s1 = after ? side(a, *after) : Side::kUnknown;
    // Veiled on every side it can be judged from.
    const bool veiled = (s0 == Side::kVeiled || s1 == Side::kVeiled) && s0 != Side::kSurface &&
                        s1 != Side::kSurface;
    if (veiled) {
      keep[i] = 0;
      ++dropped_;
    }
  }
  tail_.assign(points_.begin() + static_cast<std::ptrdiff_t>(n - std::min(n, stride_)),
               points_.end());
  have_tail_ = true;
  next_sequence_ = scan.sequence + 1;
}

}  // namespace crossbench::mapping
