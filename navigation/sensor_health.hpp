#pragma once
// Health of the laser scanners from their data alone, as a robot must judge it: a device
// that stops talking says nothing about it. Per scanner: silent (no slice for a while),
// a data rate fallen below what it was, an abnormal share of pulses without echo, a pattern
// that stopped moving.
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "robot/messages.hpp"

namespace crossbench::navigation {

struct SensorHealthConfig {
  // Failed when no slice came for this many of its usual periods (once the rate is known),
  // and never sooner than min_silence_s; before the rate is known, after silent_after_s.
  double silent_after_periods = 6.0;
  double min_silence_s = 0.1;
  double silent_after_s = 0.5;
  double window_s = 2.0;       // rates and fractions over this much time
  double rate_fraction = 0.6;  // slices per second under this x the best window: degraded
  double echo_fraction = 0.7;  // share of pulses with echo under this x the best: degraded
  double healthy_for_s = 1.0;  // a sensor counts as ok again after this long healthy
  // Degraded when this many slices in a row came with the same encoder angles: a scanning
  // motor that stopped (no pattern of ours repeats from one slice to the next).
  int frozen_after_slices = 8;
};

// A change of one scanner's state, as the navigator saw it.
struct HealthEvent {
  robot::TimeNs stamp = 0;
  std::string sensor;
  robot::SensorStatus::State state = robot::SensorStatus::State::kOk;
  std::string detail;
};

class SensorHealthMonitor {
 public:
  explicit SensorHealthMonitor(const SensorHealthConfig& config = {}) : config_(config) {}

  // Every slice as it arrives; its arrival is counted at the next update().
  void on_scan(const robot::LaserScan& scan);
  // The worst state over the scanners at `now`, with the reason; records the changes.
  robot::SensorStatus update(robot::TimeNs now);
  const std::vector<HealthEvent>& events() const { return events_; }

 private:
  struct Arrival {
    robot::TimeNs time;
    std::size_t pulses, no_echo;
  };
  struct Track {
    std::deque<Arrival> window;
    std::size_t pending_pulses = 0, pending_no_echo = 0, pending_slices = 0;
    std::uint64_t last_signature = 0;
    int same_signature = 0;  // slices in a row with last_signature
    robot::TimeNs first = -1, last = -1;
    double best_rate = 0.0;     // slices per second, best full window so far
    double best_no_echo = 1.0;  // lowest no-echo share of a full window so far
    robot::SensorStatus::State state = robot::SensorStatus::State::kOk;
    robot::TimeNs healthy_since = -1;
  };
  SensorHealthConfig config_;
  std::map<std::string, Track> tracks_;
  std::vector<HealthEvent> events_;
};

}  // namespace crossbench::navigation
