#pragma once
// Simulated time: integer nanoseconds, the one clock of the bench (DESIGN.md).
#include <cstdint>

namespace crossbench::robot {

using TimeNs = std::int64_t;

constexpr TimeNs kNsPerSecond = 1'000'000'000;

constexpr double to_seconds(TimeNs t) { return static_cast<double>(t) * 1e-9; }
// Rounds to the nearest nanosecond so that 0.1 s is exactly 100'000'000 ns.
constexpr TimeNs from_seconds(double s) {
  return static_cast<TimeNs>(s * 1e9 + (s >= 0 ? 0.5 : -0.5));
}

}  // namespace crossbench::robot
