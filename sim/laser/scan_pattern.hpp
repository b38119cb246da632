#pragma once
// Where a scanner points and when: every pulse has an emission time, an azimuth and an
// elevation in the sensor frame (x forward, z up), and a beam index. Pulses are numbered
// from t = 0, so a pulse's number is also the key of its noise.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include "robot/time.hpp"

namespace crossbench::sim::laser {

struct Pulse {
  std::uint64_t index = 0;  // global pulse number since t = 0
  robot::TimeNs time = 0;
  float azimuth = 0.f;    // [rad], counter-clockwise from x about z
  float elevation = 0.f;  // [rad], up from the x-y plane
  std::uint32_t beam = 0;
  float direction[3] = {1.f, 0.f, 0.f};  // the same as a unit vector in the sensor frame
};

// Consecutive pulses as stored: pulse j is first[j] emitted `time_offset` later and
// numbered `index_offset` higher (a repeating pattern stores one period and reuses it).
struct PulseRun {
  const Pulse* first = nullptr;
  std::size_t count = 0;
  std::uint64_t index_offset = 0;
  robot::TimeNs time_offset = 0;
  // The row of `first` in the pattern's one-period table, so that a pulse's row is
  // first_row + j, and the table's length; -1 and 0 for pulses computed one by one.
  std::int64_t first_row = -1;
  std::size_t table_rows = 0;
};

class ScanPattern {
 public:
  virtual ~ScanPattern() = default;
  // The pulses emitted in [t0, t1), in emission order, appended to `runs`. A pattern that
  // repeats hands out runs of its table, with no copy (the laser's hot path); others
  // append the pulses to `scratch` and hand out one run of them, which stays valid while
  // `scratch` is not changed.
  virtual void pulse_runs(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& scratch,
                          std::vector<PulseRun>& runs) const;
  // Appends the same pulses, each with its own number and time.
  void pulses(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& out) const;
  // What the device sends as one packet, and how long one full 3D scan takes.
  virtual robot::TimeNs slice_period() const = 0;
  virtual robot::TimeNs scan_period() const = 0;

 protected:
  // Appends the pulses emitted in [t0, t1), in emission order, computed one by one.
  virtual void append_pulses(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& out) const = 0;
};

// The seed report's spiral scanner (Table 1): a head spinning at `rpm` while it nods
// between the horizontal and `nod_depth` below it and back, once per `revolutions_per_nod`.
struct SpiralConfig {
  double pulse_rate_hz = 25000.0;
  double rpm = 750.0;  // 200..900; at 750, 25 kHz gives 0.18 deg and 2000 pulses per revolution
  double nod_depth = 0.785398163397448;  // [rad], 45 deg
  int revolutions_per_nod = 10;
  int slices_per_revolution = 10;
  // Intervals [s] in which a motor stands (the motor_stall fault): the head's rotation (the
  // nod goes on: the scanner sweeps one vertical plane) or the nod (a cone of one elevation).
  std::vector<std::pair<double, double>> rotation_stalls_s, nod_stalls_s;
};

// The mapping paper's Hokuyo UTM-30LX-EW on a continuously turning mount: a 270 deg fan of
// `beams` in the plane of the mount axis and the head's forward direction.
struct RotatingFanConfig {
  double lines_per_second = 40.0;
  int beams = 1081;
  double field_of_view = 4.71238898038469;  // [rad], 270 deg
  double mount_rev_per_s = 0.5;             // a 3D scan closes every half rotation
  double mount_axis_x = 0.0, mount_axis_y = 0.0, mount_axis_z = 1.0;  // in the sensor frame
  // Intervals [begin, end) of simulated seconds in which the mount's motor stands still
  // (a motor_stall fault): the fan keeps sweeping one plane.
  std::vector<std::pair<double, double>> mount_stalls_s;
};

// A multi-beam spinning scanner: `channels` fired together, spread evenly in elevation.
struct MultiBeamConfig {
  int channels = 16;
  double min_elevation = -0.261799387799230;  // -15 deg
  double max_elevation = 0.261799387799230;   // +15 deg
  double rev_per_s = 10.0;
  double azimuth_step = 0.00349065850398866;  // 0.2 deg
  int slices_per_revolution = 10;
};

std::unique_ptr<ScanPattern> make_spiral(const SpiralConfig& config);
std::unique_ptr<ScanPattern> make_rotating_fan(const RotatingFanConfig& config);
std::unique_ptr<ScanPattern> make_multi_beam(const MultiBeamConfig& config);
// Rows "time_s, azimuth_deg, elevation_deg" (a header line allowed), repeated every
// `period_s` (0: the last time plus the last spacing). Throws InputError with file and line.
std::unique_ptr<ScanPattern> make_csv_pattern(const std::filesystem::path& file,
                                              double period_s = 0.0, int slices_per_period = 10);

}  // namespace crossbench::sim::laser
