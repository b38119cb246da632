#pragma once
// The rotating scanner's mount-angle characteristic, estimated from the scans of a static
// scene alone (the report's fix for its fuzzy, doubled contours). A scanner whose fan turns
// about an axis sees every direction twice per turn: with the fan's front half and, half a
// turn later, with its back half. An encoder error delta(phi) (the reported angles are the
// true ones turned by delta about the mount axis) moves the two passes apart by its odd
// harmonics, delta(phi) - delta(phi + pi) = 2 (a1 sin phi + b1 cos phi). The estimate
// brings each return onto the surface that the other pass's returns make near it: point to
// plane residuals, the plane from the other pass, both sides corrected by the candidate,
// solved with Ceres and re-matched until the matches settle. The even harmonics move both
// passes alike: self-consistency cannot see them, and they are reported as 0.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "robot/messages.hpp"

namespace crossbench::mapping {

struct MountGeometry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // the mount axis in the sensor frame
  double rev_per_s = 0.5;                           // mount angle phi = 2 pi rev_per_s t
};

// a1, b1, a2, b2 [rad]: delta(phi) = a1 sin phi + b1 cos phi + a2 sin 2phi + b2 cos 2phi.
using MountCharacteristic = std::array<double, 4>;

struct MountCalibration {
  MountCharacteristic characteristic{0.0, 0.0, 0.0, 0.0};
  int iterations = 0;         // re-matching rounds
  std::size_t matches = 0;    // returns matched to a plane of the other pass, at the end
  double rms_before_m = 0.0;  // their distance to those planes, uncorrected
  double rms_after_m = 0.0;   // and corrected
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // of a1, b1 [rad^2]
};

// `returns`: a stationary scanner's returns over at least one mount turn, in the sensor
// frame. Throws std::invalid_argument when they span less than a turn or too few returns
// match across the passes (a scene with no surfaces both passes see).
MountCalibration calibrate_mount(const std::vector<robot::LaserReturn>& returns,
                                 const MountGeometry& mount);

// The return's direction with the characteristic taken out: what the autonomy uses once it
// knows the characteristic.
Eigen::Vector3d corrected_direction(const robot::LaserReturn& r, const MountGeometry& mount,
                                    const MountCharacteristic& c);

}  // namespace crossbench::mapping
