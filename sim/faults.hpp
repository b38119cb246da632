#pragma once
// The seed report's ways for a laser to fail, and dead reckoning's, as faults a scenario
// schedules: each acts on the slices between the laser model and the autonomy, or on the
// wheel encoders and the gyro, as a failing device or link would. Nothing here writes into
// a SensorStatus: the autonomy must find the fault in the data.
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robot/messages.hpp"
#include "sim/random_stream.hpp"

namespace crossbench::sim {

enum class FaultType {
  kBreakdown,         // no data from at_s on (the report's laser died before its final test)
  kLinkLoss,          // slices lost (the report's unreliable Ethernet link)
  kRangeDegradation,  // dirty window, fog: shorter range, more noise, more no-returns
  kSpuriousReturns,   // dust: short returns where nothing is
  kLatency,           // delivery delay and jitter; stamps off by a clock offset
  // The scanner's mount stops turning and the fan sweeps one plane. It acts in the scan
  // pattern (RotatingFanConfig::mount_stalls_s), not on the slices.
  kMotorStall,
  // The mount's angle encoder: the angles that come with each return are the true beam's
  // turned about the mount axis by severity x (a1 sin phi + b1 cos phi + a2 sin 2phi +
  // b2 cos 2phi), phi the mount angle. The odd terms differ between the two half turns
  // that see each direction, so contours come out doubled (the report's fuzzy contours).
  kAngleCharacteristic,
  // Dead reckoning: the wheel encoders count (1 + severity) times the wheels' turning (a
  // slip burst), or one wheel's encoder (`wheel`, or all) stops counting; the gyro's yaw
  // rate gains a bias of severity x bias_radps.
  kWheelSlip,
  kEncoderStall,
  kGyroBias,
};

// The characteristic's angle at mount angle phi [rad] (severity 1).
double characteristic_angle(const std::array<double, 4>& c, double phi);

// Whether a fault acts on the scanners (the navigator's health monitor can see it).
bool is_scanner_fault(FaultType type);

std::string to_string(FaultType type);
std::optional<FaultType> fault_type(const std::string& name);

struct FaultConfig {
  FaultType type = FaultType::kBreakdown;
  std::string sensor;  // the scanner's name; empty: every scanner
  // When: from at_s to until_s (unset: to the end), or, with rate_hz > 0, episodes of
  // duration_s starting at random (Poisson, rate_hz) from at_s to until_s.
  double at_s = 0.0;
  std::optional<double> until_s;
  double rate_hz = 0.0;
  double duration_s = 1.0;
  double severity = 1.0;  // 0..1
  // latency: delay at full severity, its jitter, and the device clock's offset.
  double delay_s = 0.2;
  double jitter_s = 0.05;
  double clock_offset_s = 0.0;
  int wheel = -1;            // encoder_stall: the wheel's index in the URDF's order; -1 all
  double bias_radps = 0.02;  // gyro_bias at full severity
  // angle_characteristic: a1, b1, a2, b2 [rad]; and the mount it acts on (filled in from
  // the scanner's configuration by the scenario reader).
  std::array<double, 4> characteristic{0.0087, 0.0, 0.0, 0.0};
  double mount_rev_per_s = 0.5;
  std::array<double, 3> mount_axis{0.0, 0.0, 1.0};
  // motor_stall: which motor stands, "rotation" (the spiral's head, the rotating fan's
  // mount) or "nod" (the spiral's).
  std::string motor = "rotation";
};

// One fault's episodes, as simulated time intervals (for the record and the tests).
struct FaultEpisode {
  robot::TimeNs begin = 0;
  robot::TimeNs end = 0;  // INT64_MAX: to the end of the run
};

class FaultInjector {
 public:
  // Throws std::invalid_argument for impossible parameters (severity outside 0..1, an
  // interval that ends before it starts, a rate without a duration).
  // `max_range_m`: each scanner's declared range, by name (what range_degradation shrinks).
  FaultInjector(std::vector<FaultConfig> faults, std::uint64_t seed, robot::TimeNs horizon,
                std::map<std::string, double> max_range_m);

  // A finished slice from the scanner: appended to `deliver` (possibly changed) now, later
  // (latency) or never (breakdown, link loss). Returns that are changed keep their pulse.
  void on_slice(const robot::LaserScan& slice, robot::TimeNs now,
                std::vector<robot::LaserScan>& deliver);
  // Slices held back by latency whose delivery time has come.
  void release(robot::TimeNs now, std::vector<robot::LaserScan>& deliver);
  // The wheel joint angles as the encoders report them at t (slip and stalls applied).
  std::vector<double> encoder_angles(robot::TimeNs t, const std::vector<double>& truth);
  // The gyro as it reports (bias applied).
  void apply_to_imu(robot::Imu& sample) const;

  const std::vector<FaultConfig>& faults() const { return faults_; }
  const std::vector<FaultEpisode>& episodes(std::size_t fault) const { return episodes_[fault]; }
  bool active(std::size_t fault, robot::TimeNs t) const;

 private:
  std::vector<FaultConfig> faults_;
  std::map<std::string, double> max_range_m_;
  std::vector<std::vector<FaultEpisode>> episodes_;
  std::vector<RandomStream> random_;
  struct Held {
    robot::TimeNs due;
    robot::LaserScan slice;
  };
  std::deque<Held> held_;
  std::vector<double> last_truth_, encoder_offset_;
};

}  // namespace crossbench::sim
