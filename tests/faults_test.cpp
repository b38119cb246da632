// Each laser fault leaves its signature in the slices the autonomy gets.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sim/faults.hpp"
#include "sim/laser/scan_pattern.hpp"

namespace crossbench::sim {
namespace {

constexpr robot::TimeNs kMs = 1'000'000;

// A slice of the rotating UTM-30: one line of 1081 returns every 25 ms, ranges 1..30 m.
robot::LaserScan line(std::uint64_t sequence) {
  robot::LaserScan s;
  s.sensor = "utm";
  s.sequence = sequence;
  s.stamp = static_cast<robot::TimeNs>(sequence) * 25 * kMs;
  for (int i = 0; i < 1081; ++i) {
    robot::LaserReturn r;
    r.stamp = s.stamp + i * 20'000;
    r.range = 1.0f + 29.0f * static_cast<float>(i) / 1080.0f;
    r.beam = static_cast<std::uint32_t>(i);
    s.returns.push_back(r);
  }
  return s;
}

// Runs `seconds` of slices through the injector; returns what came out.
std::vector<robot::LaserScan> run(FaultInjector& faults, double seconds) {
  std::vector<robot::LaserScan> out;
  const auto slices = static_cast<std::uint64_t>(seconds * 40);
  for (std::uint64_t k = 0; k < slices; ++k) {
    const robot::LaserScan s = line(k);
    faults.on_slice(s, s.stamp + 25 * kMs, out);
  }
  faults.release(static_cast<robot::TimeNs>(seconds * 1e9) + 10 * 1'000'000'000LL, out);
  return out;
}

FaultInjector injector(FaultConfig f) {
  return FaultInjector({f}, 1, 1000 * 1'000'000'000LL, {{"utm", 30.0}});
}

TEST(Faults, ABreakdownLeavesNoSliceAfterItsTime) {
  FaultConfig f;
  f.at_s = 3.0;
  auto faults = injector(f);
  const auto out = run(faults, 10.0);
  ASSERT_EQ(out.size(), 120u);  // 3 s of 40 lines per second
  EXPECT_LT(out.back().stamp, 3'000 * kMs);
}

TEST(Faults, LinkLossDropsTheSeverityFractionOnlyWhileActive) {
  FaultConfig f;
  f.type = FaultType::kLinkLoss;
  f.at_s = 10.0;
  f.until_s = 60.0;
  f.severity = 0.4;
  auto faults = injector(f);
  const auto out = run(faults, 70.0);
  std::size_t inside = 0;
  for (const auto& s : out) inside += s.stamp >= 10'000 * kMs && s.stamp < 60'000 * kMs;
  EXPECT_EQ(out.size() - inside, 800u);  // the 20 s outside the interval: all there
  EXPECT_NEAR(static_cast<double>(inside) / 2000.0, 0.6, 0.03);  // 2000 lines in 50 s
}

TEST(Faults, RandomEpisodesComeAtTheirRateAndLastTheirDuration) {
  FaultConfig f;
  f.type = FaultType::kLinkLoss;
  f.rate_hz = 0.1;
  f.duration_s = 0.5;
  FaultInjector faults({f}, 7, 2000 * 1'000'000'000LL, {});
  const auto& episodes = faults.episodes(0);
  EXPECT_NEAR(static_cast<double>(episodes.size()), 200.0, 3 * std::sqrt(200.0));
  for (const auto& e : episodes) EXPECT_LE(e.end - e.begin, 1'000 * kMs);  // merged pairs at most
}

TEST(Faults, RangeDegradationShortensTheRangeAndLosesEchoes) {
  FaultConfig f;
  f.type = FaultType::kRangeDegradation;
  f.severity = 0.5;  // reach 0.6 x 30 m = 18 m, and a quarter of the echoes lost anyway
  auto faults = injector(f);
  const auto out = run(faults, 5.0);
  std::size_t kept = 0, total = 0, beyond = 0;
  for (const auto& s : out)
    for (const auto& r : s.returns) {
      ++total;
      kept += r.range > 0.f;
      beyond += r.range > 18.2f;
    }
  EXPECT_EQ(beyond, 0u);
  // Within 18 m (beams 0..633 of 1081, ranges 1 + 29 i / 1080), 75 % kept.
  EXPECT_NEAR(static_cast<double>(kept) / total, 634.0 / 1081.0 * 0.75, 0.01);
}

TEST(Faults, DustAddsShortReturnsAtItsRate) {
  FaultConfig f;
  f.type = FaultType::kSpuriousReturns;
  f.severity = 0.5;  // a tenth of the pulses
  auto faults = injector(f);
  const auto out = run(faults, 5.0);
  std::size_t dust = 0, total = 0, out_of_band = 0;
  for (const auto& s : out) {
    const robot::LaserScan clean = line(s.sequence);
    for (std::size_t i = 0; i < s.returns.size(); ++i) {
      ++total;
      if (s.returns[i].range == clean.returns[i].range) continue;
      ++dust;
      out_of_band += s.returns[i].range < 0.3f || s.returns[i].range > 2.0f;
    }
  }
  EXPECT_NEAR(static_cast<double>(dust) / total, 0.1, 0.005);
  EXPECT_EQ(out_of_band, 0u);
}

TEST(Faults, LatencyDelaysSlicesInOrderAndShiftsTheirClock) {
  FaultConfig f;
  f.type = FaultType::kLatency;
  f.delay_s = 0.3;
  f.jitter_s = 0.1;
  f.clock_offset_s = 0.05;
  auto faults = injector(f);
  std::vector<robot::LaserScan> out;
  std::vector<robot::TimeNs> arrival;
  for (std::uint64_t k = 0; k < 400; ++k) {
    const robot::LaserScan s = line(k);
    const robot::TimeNs now = s.stamp + 25 * kMs;
    const std::size_t before = out.size();
    faults.on_slice(s, now, out);
    for (std::size_t i = before; i < out.size(); ++i) arrival.push_back(now);
  }
  ASSERT_GT(out.size(), 380u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].sequence, i);  // in order, none lost
    EXPECT_EQ(out[i].stamp, line(i).stamp + 50 * kMs);
    const double delay = robot::to_seconds(arrival[i] - (line(i).stamp + 25 * kMs));
    EXPECT_GE(delay, 0.3 - 1e-9);
    EXPECT_LE(delay, 0.4 + 0.025 + 1e-9);
  }
}

TEST(Faults, AStalledMountSweepsOnePlaneAndTurnsOnAfterwards) {
  laser::RotatingFanConfig c;
  c.mount_stalls_s = {{1.0, 2.0}};
  const auto pattern = laser::make_rotating_fan(c);
  const auto plane_spread = [&](double t0, double t1) {
    std::vector<laser::Pulse> pulses;
    pattern->pulses(robot::from_seconds(t0), robot::from_seconds(t1), pulses);
    // The fan plane's normal from two beams far apart in the first line.
    const Eigen::Vector3d a(pulses[100].direction[0], pulses[100].direction[1],
                            pulses[100].direction[2]);
    const Eigen::Vector3d b(pulses[900].direction[0], pulses[900].direction[1],
                            pulses[900].direction[2]);
    const Eigen::Vector3d n = a.cross(b).normalized();
    double worst = 0.0;
    for (const auto& p : pulses)
      worst = std::max(
          worst, std::abs(n.dot(Eigen::Vector3d(p.direction[0], p.direction[1], p.direction[2]))));
    return worst;
  };
  EXPECT_LT(plane_spread(1.1, 1.9), 1e-6);  // stalled: every pulse in one plane
  EXPECT_GT(plane_spread(2.1, 2.9), 0.5);   // turning again: 0.4 of a turn
  // Afterwards the mount is one second behind where it would have been.
  laser::RotatingFanConfig free;
  const auto unstalled = laser::make_rotating_fan(free);
  std::vector<laser::Pulse> late, early;
  pattern->pulses(robot::from_seconds(3.0), robot::from_seconds(3.025), late);
  unstalled->pulses(robot::from_seconds(2.0), robot::from_seconds(2.025), early);
  ASSERT_EQ(late.size(), early.size());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(late[500].direction[i], early[500].direction[i], 1e-5);
}

// How far a spiral's pulses from 0.25 to 0.55 s spread: the largest azimuth off the first
// pulse's, the azimuth range and the elevation range [rad].
struct PulseSpread {
  double azimuth_off_first = 0.0, azimuth_range = 0.0, elevation_range = 0.0;
};
PulseSpread spread_of(const laser::SpiralConfig& config) {
  std::vector<laser::Pulse> pulses;
  laser::make_spiral(config)->pulses(robot::from_seconds(0.25), robot::from_seconds(0.55), pulses);
  double az_lo = 10, az_hi = -10, el_lo = 10, el_hi = -10;
  PulseSpread s;
  for (const auto& p : pulses) {
    s.azimuth_off_first = std::max(
        s.azimuth_off_first, std::abs(std::remainder(p.azimuth - pulses[0].azimuth, 2 * M_PI)));
    az_lo = std::min(az_lo, static_cast<double>(p.azimuth));
    az_hi = std::max(az_hi, static_cast<double>(p.azimuth));
    el_lo = std::min(el_lo, static_cast<double>(p.elevation));
    el_hi = std::max(el_hi, static_cast<double>(p.elevation));
  }
  s.azimuth_range = az_hi - az_lo;
  s.elevation_range = el_hi - el_lo;
  return s;
}

TEST(Faults, TheSpiralsStalledRotationSweepsOnePlaneAndItsStalledNodOneCone) {
  laser::SpiralConfig c;
  c.rotation_stalls_s = {{0.2, 0.6}};
  const PulseSpread rotation_stalled = spread_of(c);
  // One vertical plane: every direction's azimuth the same (or opposite, over the top: no).
  EXPECT_LT(rotation_stalled.azimuth_off_first, 1e-6);
  // The nod goes on: down from 0.25 s to its deepest at 0.4 s and up again, 45 deg x 0.15 /
  // 0.4 = 0.29 rad of the plane.
  EXPECT_GT(rotation_stalled.elevation_range, 0.25) << "the nod goes on: a line down the plane";

  laser::SpiralConfig n;
  n.nod_stalls_s = {{0.2, 0.6}};
  const PulseSpread nod_stalled = spread_of(n);
  EXPECT_LT(nod_stalled.elevation_range, 1e-6) << "one elevation: a cone";
  EXPECT_GT(nod_stalled.azimuth_range, 6.0) << "the head still turns";
  // Unstalled, the same interval nods through the same 0.29 rad.
  EXPECT_GT(spread_of(laser::SpiralConfig{}).elevation_range, 0.25);
}

TEST(Faults, ImpossibleParametersAreRefused) {
  FaultConfig f;
  f.severity = 1.5;
  EXPECT_THROW(injector(f), std::invalid_argument);
  f.severity = 1.0;
  f.at_s = 5.0;
  f.until_s = 4.0;
  EXPECT_THROW(injector(f), std::invalid_argument);
}

}  // namespace
}  // namespace crossbench::sim
