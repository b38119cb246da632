#include "navigation/sensor_health.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace crossbench::navigation {

using State = robot::SensorStatus::State;

namespace {

// The encoder angles of a slice, hashed: equal for two slices only if the pattern stood still.
std::uint64_t angle_signature(const robot::LaserScan& scan) {
  std::uint64_t h = 1469598103934665603ull ^ scan.returns.size();
  const std::size_t n = scan.returns.size();
  for (std::size_t k : {n / 5, n / 2, 4 * n / 5}) {
    if (k >= n) continue;
    for (float a : {scan.returns[k].azimuth, scan.returns[k].elevation}) {
      const auto q = static_cast<std::int64_t>(std::lround(a * 1e4f));
      h = (h ^ static_cast<std::uint64_t>(q)) * 1099511628211ull;
    }
  }
  return h;
}

}  // namespace

void SensorHealthMonitor::on_scan(const robot::LaserScan& scan) {
  Track& t = tracks_[scan.sensor];
  const std::uint64_t signature = angle_signature(scan);
  t.same_signature = signature == t.last_signature ? t.same_signature + 1 : 1;
  t.last_signature = signature;
  ++t.pending_slices;
  t.pending_pulses += scan.returns.size();
  for (const auto& r : scan.returns) t.pending_no_echo += r.range <= 0.f;
}

robot::SensorStatus SensorHealthMonitor::update(robot::TimeNs now) {
  const auto window = static_cast<robot::TimeNs>(config_.window_s * robot::kNsPerSecond);
  robot::SensorStatus worst;
  worst.stamp = now;
  for (auto& [name, t] : tracks_) {
    if (t.pending_slices > 0) {
      for (std::size_t k = 0; k < t.pending_slices; ++k)
        t.window.push_back({now, k == 0 ? t.pending_pulses : 0, k == 0 ? t.pending_no_echo : 0});
      if (t.first < 0) t.first = now;
      t.last = now;
      t.pending_slices = t.pending_pulses = t.pending_no_echo = 0;
    }
    while (!t.window.empty() && t.window.front().time <= now - window) t.window.pop_front();
    std::size_t pulses = 0, no_echo = 0;
    for (const auto& a : t.window) {
      pulses += a.pulses;
      no_echo += a.no_echo;
    }
    const double rate = static_cast<double>(t.window.size()) / config_.window_s;
    const double share = pulses > 0 ? static_cast<double>(no_echo) / pulses : 1.0;
    const bool full_window = t.first >= 0 && now - t.first >= window;

    State state = State::kOk;
    char detail[160] = "";
    const double silent = robot::to_seconds(now - t.last);
    const double silence_limit =
        t.best_rate > 0.0
            ? std::max(config_.min_silence_s, config_.silent_after_periods / t.best_rate)
            : config_.silent_after_s;
    if (silent >= silence_limit) {
      state = State::kFailed;
      std::snprintf(detail, sizeof detail, "no data for %.1f s", silent);
    } else if (t.same_signature >= config_.frozen_after_slices) {
      state = State::kDegraded;
      std::snprintf(detail, sizeof detail, "pattern frozen: %d slices with the same angles",
                    t.same_signature);
    } else if (full_window && rate < config_.rate_fraction * t.best_rate) {
      state = State::kDegraded;
      std::snprintf(detail, sizeof detail, "%.0f slices/s of %.0f", rate, t.best_rate);
    } else if (full_window && 1.0 - share < config_.echo_fraction * (1.0 - t.best_no_echo)) {
      state = State::kDegraded;
      std::snprintf(detail, sizeof detail, "%.0f %% of pulses with echo (was %.0f %%)",
                    100 * (1.0 - share), 100 * (1.0 - t.best_no_echo));
    }
    if (full_window && state == State::kOk) {
      t.best_rate = std::max(t.best_rate, rate);
      t.best_no_echo = std::min(t.best_no_echo, share);
    }
    // Worse at once; better only after healthy_for_s of it, so a flickering link does not
    // make the robot lurch.
    if (state == State::kOk && t.state != State::kOk) {
      if (t.healthy_since < 0) t.healthy_since = now;
      if (robot::to_seconds(now - t.healthy_since) < config_.healthy_for_s) {
        state = t.state;
        std::snprintf(detail, sizeof detail, "recovering");
      }
    } else {
      t.healthy_since = -1;
    }
    if (state != t.state) {
      t.state = state;
      if (state == State::kOk) t.healthy_since = -1;
      events_.push_back({now, name, state, detail});
    }
    if (static_cast<int>(state) > static_cast<int>(worst.state)) {
      worst.state = state;
      worst.sensor = name;
      worst.detail = detail;
    }
  }
  return worst;
}

}  // namespace crossbench::navigation
