// The scanner health monitor on slice streams whose faults are known.
#include <gtest/gtest.h>

#include <functional>

#include "navigation/sensor_health.hpp"

namespace crossbench::navigation {
namespace {

using State = robot::SensorStatus::State;
constexpr robot::TimeNs kMs = 1'000'000;

robot::LaserScan slice(std::uint64_t sequence, double echo_share) {
  robot::LaserScan s;
  s.sensor = "utm";
  s.sequence = sequence;
  s.stamp = static_cast<robot::TimeNs>(sequence) * 25 * kMs;
  s.returns.resize(100);
  // A turning pattern: each slice's encoder angles differ from the last one's.
  for (auto& r : s.returns) r.azimuth = 0.01f * static_cast<float>(sequence % 600);
  for (int i = 0; i < 100; ++i)
    s.returns[static_cast<std::size_t>(i)].range = i < 100 * echo_share ? 5.f : 0.f;
  return s;
}

// 40 slices per second, the autonomy asking every 50 ms; `keep(k)` says whether slice k
// arrives, `echo(k)` its share of echoes. Returns the state at each tick.
std::vector<State> drive(SensorHealthMonitor& m, double seconds,
                         const std::function<bool(std::uint64_t)>& keep,
                         const std::function<double(std::uint64_t)>& echo) {
  std::vector<State> states;
  std::uint64_t k = 0;
  for (robot::TimeNs now = 50 * kMs; now <= static_cast<robot::TimeNs>(seconds * 1e9);
       now += 50 * kMs) {
    for (; static_cast<robot::TimeNs>(k + 1) * 25 * kMs <= now; ++k)
      if (keep(k)) m.on_scan(slice(k, echo(k)));
    states.push_back(m.update(now).state);
  }
  return states;
}

TEST(SensorHealth, SilenceIsAFailureWithinSixPeriods) {
  SensorHealthMonitor m;
  const auto states = drive(
      m, 10.0, [](std::uint64_t k) { return k < 240; },  // 6 s
      [](std::uint64_t) { return 0.5; });
  EXPECT_EQ(states[100], State::kOk);  // 5 s
  // Slices end at 6 s: failed at the first tick 150 ms or more later, 6.15 or 6.2 s.
  EXPECT_EQ(states[121], State::kOk);
  EXPECT_EQ(states[123], State::kFailed);
  ASSERT_EQ(m.events().size(), 1u);
  EXPECT_LE(m.events()[0].stamp, 6200 * kMs);
}

TEST(SensorHealth, APatternThatStopsMovingIsFrozen) {
  SensorHealthMonitor m;
  std::vector<State> states;
  for (std::uint64_t k = 0; k < 200; ++k) {
    robot::LaserScan s = slice(k < 100 ? k : 100, 0.5);  // from 2.5 s on the same angles
    s.sequence = k;
    m.on_scan(s);
    if (k % 2 == 1) states.push_back(m.update(static_cast<robot::TimeNs>(k + 1) * 25 * kMs).state);
  }
  EXPECT_EQ(states[45], State::kOk);        // 2.3 s
  EXPECT_EQ(states[60], State::kDegraded);  // 3.05 s: 20 slices with the same angles
  EXPECT_NE(m.events().back().detail.find("frozen"), std::string::npos);
}

TEST(SensorHealth, AFallingRateOrEchoShareIsDegradedAndRecoveryWaitsASecond) {
  SensorHealthMonitor m;
  // Every other slice lost from 5 s to 10 s; the echo share halves from 15 s to 20 s.
  const auto states = drive(
      m, 25.0, [](std::uint64_t k) { return k < 200 || k >= 400 || k % 2 == 0; },
      [](std::uint64_t k) { return k >= 600 && k < 800 ? 0.3 : 0.6; });
  EXPECT_EQ(states[90], State::kOk);         // 4.5 s
  EXPECT_EQ(states[150], State::kDegraded);  // 7.5 s: 20 of 40 slices per second
  EXPECT_EQ(states[330], State::kDegraded);  // 16.5 s: half the echoes
  EXPECT_EQ(states[480], State::kOk);        // 24 s
  // Back to ok no sooner than 1 s after the data is healthy again (10 s + the window).
  for (const auto& e : m.events())
    if (e.state == State::kOk) {
      EXPECT_GE(e.stamp, 11'000 * kMs);
    }
}

}  // namespace
}  // namespace crossbench::navigation
