#pragma once
// What each scheduled fault did to a run: when it was active, when the navigator noticed
// (from the data: the first change of a scanner's health after the fault began), and what
// the robot did about it.
#include <optional>
#include <string>
#include <vector>

#include "navigation/sensor_health.hpp"
#include "sim/faults.hpp"

namespace crossbench::tools {

struct FaultRecord {
  std::string type;
  std::string sensor;  // empty: every scanner
  double severity = 0.0;
  bool scanner = true;  // a scanner's fault (the navigator's health monitor can see those)
  std::vector<std::pair<double, std::optional<double>>> episodes_s;  // end unset: to the end
  std::optional<double> detected_s;  // simulated time of the first health change
  std::optional<double> detection_latency_s;
  std::vector<std::string> reactions;  // "slowed at 4.20 s (...)", "stopped at ...", ...
};

// `end_s`: when the run ended (episodes after it are left out).
std::vector<FaultRecord> fault_records(const sim::FaultInjector& faults,
                                       const std::vector<navigation::HealthEvent>& events,
                                       double end_s);

}  // namespace crossbench::tools
