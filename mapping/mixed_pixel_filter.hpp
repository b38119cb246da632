#pragma once
// Drops mixed pixels, the seed report's failure mode at depth jumps: a beam whose footprint
// straddles an edge returns a range between the two surfaces, a point in the air behind the
// nearer one. Mapped, such points are phantom obstacles: they half closed the narrow world's
// 1.4 m gap from behind its edges, and ringed the rover's start (between its own body and the
// ground). A return is taken for one when the surface that it would form with its spatial
// neighbours (the pulses `stride` before and after it in emission order) runs within
// `max_angle_rad` of its own beam. No surface that steep to the beam sends an echo back (the
// materials' critical incidence is 84 deg at most, 6 deg off the beam), so such a point and its
// neighbours are not one surface. A depth jump between two real surfaces keeps both of its
// edge points: each has one neighbour on its own surface.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "robot/messages.hpp"

namespace crossbench::mapping {

struct MixedPixelFilterConfig {
  double max_angle_rad = 0.08726646259971647;  // 5 deg; 0 drops none
  // A neighbour nearer in range than this many range sigmas may be on the same surface: at
  // close range the pulses are millimetres apart and the noise alone tilts their line.
  double min_jump_sigmas = 4.0;
};

// A return's direction in the sensor frame as its trigonometry: computed once per return by
// the filter, and read again by the projection, which computed its own before (its share of
// the flagship's loop samples: 6.4 % -> 4.9-6.3 %).
struct ReturnTrig {
  float cos_elevation = 0.f, cos_azimuth = 0.f, sin_azimuth = 0.f, sin_elevation = 0.f;
};

class MixedPixelFilter {
 public:
  MixedPixelFilter(int stride, double range_sigma_m, const MixedPixelFilterConfig& config = {});
  // Sets keep[i] (one per return of the slice) to 0 for the mixed pixels among them. Slices
  // come in order: the first returns of a slice find their earlier neighbours in the slice
  // before (when none was lost between), and its last ones are judged by those alone.
  void mark(const robot::LaserScan& scan, std::vector<std::uint8_t>& keep);
  std::uint64_t dropped() const { return dropped_; }
  // Per return of the last slice marked; zeros for returns without an echo.
  const std::vector<ReturnTrig>& trig() const { return trig_; }

 private:
  struct Point {
    Eigen::Vector3f p = Eigen::Vector3f::Zero();  // sensor frame; zero for no return
    float range = 0.f;
  };
  enum class Side { kUnknown, kSurface, kVeiled };
  Side side(const Point& a, const Point& b) const;

  std::size_t stride_;
  float min_jump_m_;
  float sin_max_angle_;
  std::vector<Point> points_;  // of the slice being marked
  std::vector<ReturnTrig> trig_;
  std::vector<Point> tail_;  // the previous slice's last `stride` returns
  std::uint64_t next_sequence_ = 0;
  bool have_tail_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace crossbench::mapping
