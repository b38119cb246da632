#include "tools/fault_report.hpp"

#include <cstdio>
#include <limits>

namespace crossbench::tools {

namespace {

std::string reaction(const navigation::HealthEvent& e) {
  using State = robot::SensorStatus::State;
  const char* what = e.state == State::kFailed     ? "stopped"
                     : e.state == State::kDegraded ? "slowed"
                                                   : "resumed";
  char text[200];
  std::snprintf(text, sizeof text, "%s at %.2f s (%s: %s)", what, robot::to_seconds(e.stamp),
                e.sensor.c_str(), e.detail.empty() ? "healthy" : e.detail.c_str());
  return text;
}

}  // namespace

std::vector<FaultRecord> fault_records(const sim::FaultInjector& faults,
                                       const std::vector<navigation::HealthEvent>& events,
                                       double end_s) {
  std::vector<FaultRecord> out;
  for (std::size_t i = 0; i < faults.faults().size(); ++i) {
    const auto& f = faults.faults()[i];
    FaultRecord r;
    r.type = sim::to_string(f.type);
    r.sensor = f.sensor;
    r.severity = f.severity;
    r.scanner = sim::is_scanner_fault(f.type);
    robot::TimeNs first_begin = -1, last_end = 0;
    for (const auto& e : faults.episodes(i)) {
      const double begin = robot::to_seconds(e.begin);
      if (begin > end_s) break;
      if (first_begin < 0) first_begin = e.begin;
      const bool open = e.end == std::numeric_limits<robot::TimeNs>::max();
      r.episodes_s.emplace_back(begin,
                                open ? std::nullopt : std::optional(robot::to_seconds(e.end)));
      last_end = open ? e.end : std::max(last_end, e.end);
    }
    // Only the scanners' faults can be noticed: the navigator does not watch its odometry.
    if (first_begin >= 0 && sim::is_scanner_fault(f.type)) {
      for (const auto& e : events) {
        if (e.stamp < first_begin) continue;
        if (!f.sensor.empty() && e.sensor != f.sensor) continue;
        if (!r.detected_s && e.state != robot::SensorStatus::State::kOk) {
          r.detected_s = robot::to_seconds(e.stamp);
          r.detection_latency_s = robot::to_seconds(e.stamp - first_begin);
        }
        if (r.detected_s) r.reactions.push_back(reaction(e));
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace crossbench::tools
