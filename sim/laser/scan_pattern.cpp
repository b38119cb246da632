#include "sim/laser/scan_pattern.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "robot/input_error.hpp"

namespace crossbench::sim::laser {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Pulse k of a fixed-rate emitter leaves at round(k * 1e9 / rate) ns: exact integers, and
// the same pulse has the same time however the time windows are cut.
robot::TimeNs emission_time(std::uint64_t k, double rate_hz) {
  // A whole number of ns per pulse (25 kHz: 40,000) is integer arithmetic, and exact.
  const double period = 1e9 / rate_hz;
  if (period == std::floor(period))
    return static_cast<robot::TimeNs>(k) * static_cast<robot::TimeNs>(period);
  return static_cast<robot::TimeNs>(std::llround(static_cast<double>(k) * period));
}

// First k with emission_time(k) >= t.
std::uint64_t first_at_or_after(robot::TimeNs t, double rate_hz) {
  if (t <= 0) return 0;
  auto k = static_cast<std::uint64_t>(std::floor(static_cast<double>(t) * rate_hz / 1e9));
  while (k > 0 && emission_time(k - 1, rate_hz) >= t) --k;
  while (emission_time(k, rate_hz) < t) ++k;
  return k;
}

double wrap_angle(double a) { return std::remainder(a, kTwoPi); }

Pulse make_pulse(std::uint64_t index, robot::TimeNs t, double azimuth, double elevation,
                 std::uint32_t beam) {
  Pulse p{index, t, static_cast<float>(azimuth), static_cast<float>(elevation), beam, {}};
  const double ce = std::cos(elevation);
  p.direction[0] = static_cast<float>(ce * std::cos(azimuth));
  p.direction[1] = static_cast<float>(ce * std::sin(azimuth));
  p.direction[2] = static_cast<float>(std::sin(elevation));
  return p;
}

// Pulses first..end-1 (global numbers) of a pattern whose pulse k is table[k % size],
// emitted `table_period` later each time round: one run per pass through the table.
void append_table_runs(const std::vector<Pulse>& table, robot::TimeNs table_period,
                       std::uint64_t first, std::uint64_t end, std::vector<PulseRun>& runs) {
  const std::uint64_t size = table.size();
  std::uint64_t round = first / size, row = first % size;
  for (std::uint64_t k = first; k < end; row = 0, ++round) {
    const std::uint64_t count = std::min(end - k, size - row);
    runs.push_back({table.data() + row, static_cast<std::size_t>(count), round * size,
                    static_cast<robot::TimeNs>(round) * table_period,
                    static_cast<std::int64_t>(row), table.size()});
    k += count;
  }
}

class Spiral : public ScanPattern {
 public:
  explicit Spiral(const SpiralConfig& c) : c_(c) {
    // When a nod cycle holds a whole number of pulses (25 kHz at 750 rpm: 20,000) of a
    // whole number of ns each, the pattern repeats exactly and its directions are tabulated
    // once: no trigonometry per pulse in the hot loop.
    const double per_nod = c.pulse_rate_hz * 60.0 / c.rpm * c.revolutions_per_nod;
    const double ns_per_pulse = 1e9 / c.pulse_rate_hz;
    // A stalling motor breaks the repetition.
    if (std::abs(per_nod - std::round(per_nod)) < 1e-9 && per_nod <= 1e7 &&
        ns_per_pulse == std::floor(ns_per_pulse) && c.rotation_stalls_s.empty() &&
        c.nod_stalls_s.empty()) {
      table_.reserve(static_cast<std::size_t>(std::llround(per_nod)));
      for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(std::llround(per_nod)); ++k)
        table_.push_back(compute(k));
    }
  }
  void pulse_runs(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& scratch,
                  std::vector<PulseRun>& runs) const override {
    if (table_.empty()) return ScanPattern::pulse_runs(t0, t1, scratch, runs);
    // The tabulated case is the hot one: whole ns per pulse, one division per call.
    const robot::TimeNs period = static_cast<robot::TimeNs>(1e9 / c_.pulse_rate_hz);
    const std::uint64_t first = first_at_or_after(t0, c_.pulse_rate_hz);
    // Pulses first..end-1 leave before t1: end = ceil(t1 / period).
    const auto end =
        t1 <= 0 ? std::uint64_t{0} : static_cast<std::uint64_t>((t1 + period - 1) / period);
    append_table_runs(table_, period * static_cast<robot::TimeNs>(table_.size()), first, end, runs);
  }
  robot::TimeNs slice_period() const override {
    return robot::from_seconds(60.0 / c_.rpm / c_.slices_per_revolution);
  }
  robot::TimeNs scan_period() const override {
    return robot::from_seconds(c_.revolutions_per_nod * 60.0 / c_.rpm);
  }

 protected:
  void append_pulses(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& out) const override {
    for (std::uint64_t k = first_at_or_after(t0, c_.pulse_rate_hz);
         emission_time(k, c_.pulse_rate_hz) < t1; ++k)
      out.push_back(compute(k));
  }

 private:
  Pulse compute(std::uint64_t k) const {
    const double rev_per_s = c_.rpm / 60.0;
    const double nod_s = c_.revolutions_per_nod / rev_per_s;
    const double s = static_cast<double>(k) / c_.pulse_rate_hz;
    // The azimuth from the pulse count (exact spacing), the nod as a triangle wave; each on
    // its motor's clock, which stands while the motor stalls.
    const double azimuth = kTwoPi * rev_per_s * motor_seconds(s, c_.rotation_stalls_s);
    const double phase = std::fmod(motor_seconds(s, c_.nod_stalls_s), nod_s) / nod_s;
    const double elevation = -c_.nod_depth * (phase < 0.5 ? 2.0 * phase : 2.0 * (1.0 - phase));
    return make_pulse(k, emission_time(k, c_.pulse_rate_hz), wrap_angle(azimuth), elevation, 0);
  }

  static double motor_seconds(double s, const std::vector<std::pair<double, double>>& stalls) {
    const double now = s;
    for (const auto& [b, e] : stalls)
      if (now > b) s -= std::min(now, e) - b;
    return s;
  }

  SpiralConfig c_;
  std::vector<Pulse> table_;
};

class RotatingFan : public ScanPattern {
 public:
  explicit RotatingFan(const RotatingFanConfig& c) : c_(c) {
    axis_ = Eigen3{c.mount_axis_x, c.mount_axis_y, c.mount_axis_z};
    const double n = std::sqrt(axis_[0] * axis_[0] + axis_[1] * axis_[1] + axis_[2] * axis_[2]);
    for (double& v : axis_) v /= n;
    // The head's forward direction at mount angle 0: the sensor x axis made orthogonal to
    // the mount axis (the sensor y axis if x is the mount axis).
    Eigen3 f{1.0, 0.0, 0.0};
    if (std::abs(axis_[0]) > 0.9) f = {0.0, 1.0, 0.0};
    const double d = f[0] * axis_[0] + f[1] * axis_[1] + f[2] * axis_[2];
    for (int i = 0; i < 3; ++i) forward_[i] = f[i] - d * axis_[i];
    const double m = std::sqrt(forward_[0] * forward_[0] + forward_[1] * forward_[1] +
                               forward_[2] * forward_[2]);
    for (double& v : forward_) v /= m;
    side_ = cross(axis_, forward_);
    const double line_s = 1.0 / c.lines_per_second;
    for (int b = 0; b < c.beams; ++b) {
      const double fan = -0.5 * c.field_of_view + b * c.field_of_view / (c.beams - 1);
      fan_cos_.push_back(std::cos(fan));
      fan_sin_.push_back(std::sin(fan));
      // The mirror starts a line pointing backwards: beam b leaves (pi + fan) / 2 pi into it.
      const robot::TimeNs offset = robot::from_seconds(line_s * (std::numbers::pi + fan) / kTwoPi);
      beam_offset_.push_back(offset);
      const double advance = kTwoPi * c.mount_rev_per_s * robot::to_seconds(offset);
      advance_cos_.push_back(std::cos(advance));
      advance_sin_.push_back(std::sin(advance));
    }
    // When a mount turn holds a whole number of lines of a whole number of ns each (40
    // lines/s at 0.5 rev/s: 80 lines of 25 ms), the pattern repeats every turn: its pulses
    // are tabulated once (86,480 by default), with no atan2 or asin per pulse in the hot
    // loop. A stalling mount breaks the repetition.
    const double lines_per_turn = c.lines_per_second / c.mount_rev_per_s;
    const double ns_per_line = 1e9 / c.lines_per_second;
    if (std::abs(lines_per_turn - std::round(lines_per_turn)) < 1e-9 &&
        lines_per_turn * c.beams <= 4e6 && ns_per_line == std::floor(ns_per_line) &&
        c.mount_stalls_s.empty()) {
      lines_per_turn_ = static_cast<std::uint64_t>(std::llround(lines_per_turn));
      ns_per_line_ = static_cast<robot::TimeNs>(ns_per_line);
      table_.reserve(lines_per_turn_ * static_cast<std::size_t>(c.beams));
      for (std::uint64_t line = 0; line < lines_per_turn_; ++line) {
        const robot::TimeNs start = emission_time(line, c.lines_per_second);
        const double mount0 = kTwoPi * c.mount_rev_per_s * robot::to_seconds(start);
        const double c0 = std::cos(mount0), s0 = std::sin(mount0);
        for (int b = 0; b < c.beams; ++b) {
          Pulse& p = table_.emplace_back(beam_pulse(b, c0 * advance_cos_[b] - s0 * advance_sin_[b],
                                                    s0 * advance_cos_[b] + c0 * advance_sin_[b]));
          p.index = line * static_cast<std::uint64_t>(c.beams) + static_cast<std::uint64_t>(b);
          p.time = start + beam_offset_[b];
        }
      }
    }
  }

  void pulse_runs(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& scratch,
                  std::vector<PulseRun>& runs) const override {
    if (table_.empty()) return ScanPattern::pulse_runs(t0, t1, scratch, runs);
    // The hot case: a turn's lines are consecutive rows of the table.
    append_table_runs(table_, ns_per_line_ * static_cast<robot::TimeNs>(lines_per_turn_),
                      first_tabulated_at_or_after(t0), first_tabulated_at_or_after(t1), runs);
  }
  robot::TimeNs slice_period() const override {
    return robot::from_seconds(1.0 / c_.lines_per_second);
  }
  robot::TimeNs scan_period() const override {
    return robot::from_seconds(0.5 / c_.mount_rev_per_s);
  }

 protected:
  void append_pulses(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& out) const override {
    // The mirror turns once per line; the fan is the `field_of_view` of that turn centred
    // on the head's forward direction, so a line's beams take that fraction of the line.
    std::uint64_t line =
        t0 <= 0 ? 0 : static_cast<std::uint64_t>(robot::to_seconds(t0) * c_.lines_per_second);
    if (line > 0) --line;
    for (;; ++line) {
      const robot::TimeNs start = emission_time(line, c_.lines_per_second);
      if (start >= t1) break;
      // The first beam at or after t0 (offsets grow along the line).
      int b =
          static_cast<int>(std::lower_bound(beam_offset_.begin(), beam_offset_.end(), t0 - start) -
                           beam_offset_.begin());
      const std::uint64_t first_index = line * static_cast<std::uint64_t>(c_.beams);
      // The mount angle at the line's start; each beam adds its own tabulated advance.
      // (While the mount motor stalls, each beam's angle is the motor's own clock's.)
      const double mount0 = kTwoPi * c_.mount_rev_per_s * motor_seconds(start);
      const double c0 = std::cos(mount0), s0 = std::sin(mount0);
      const bool stalls = stalled_near(start);
      for (; b < c_.beams; ++b) {
        const robot::TimeNs t = start + beam_offset_[b];
        if (t >= t1) break;
        double cm = c0 * advance_cos_[b] - s0 * advance_sin_[b];
        double sm = s0 * advance_cos_[b] + c0 * advance_sin_[b];
        if (stalls) {
          const double mount = kTwoPi * c_.mount_rev_per_s * motor_seconds(t);
          cm = std::cos(mount);
          sm = std::sin(mount);
        }
        out.push_back(beam_pulse(b, cm, sm));
        out.back().index = first_index + b;
        out.back().time = t;
      }
    }
  }

 private:
  // The number of the first pulse at or after t, for a tabulated pattern (whole ns per
  // line): beam offsets are below a line's length, so earlier lines are all before t.
  std::uint64_t first_tabulated_at_or_after(robot::TimeNs t) const {
    if (t <= 0) return 0;
    const auto line = static_cast<std::uint64_t>(t / ns_per_line_);
    const robot::TimeNs start = static_cast<robot::TimeNs>(line) * ns_per_line_;
    const auto b = static_cast<std::uint64_t>(
        std::lower_bound(beam_offset_.begin(), beam_offset_.end(), t - start) -
        beam_offset_.begin());
    return line * static_cast<std::uint64_t>(c_.beams) + b;
  }
  // The time the mount's motor has turned for by t: t less the stalls before it.
  double motor_seconds(robot::TimeNs t) const {
    double s = robot::to_seconds(t);
    const double now = s;
    for (const auto& [b, e] : c_.mount_stalls_s)
      if (now > b) s -= std::min(now, e) - b;
    return s;
  }
  // Beam b with the head's forward direction at mount angle (cos cm, sin sm): the fan lies
  // in the plane of that direction and the mount axis.
  Pulse beam_pulse(int b, double cm, double sm) const {
    double d[3];
    for (int i = 0; i < 3; ++i)
      d[i] = fan_cos_[b] * (cm * forward_[i] + sm * side_[i]) + fan_sin_[b] * axis_[i];
    Pulse p{0, 0, 0.f, 0.f, static_cast<std::uint32_t>(b), {}};
    for (int i = 0; i < 3; ++i) p.direction[i] = static_cast<float>(d[i]);
    p.azimuth = static_cast<float>(std::atan2(d[1], d[0]));
    p.elevation = static_cast<float>(std::asin(std::clamp(d[2], -1.0, 1.0)));
    return p;
  }
  // Whether a stall begins or ends within a line of t (then each beam's angle is computed).
  bool stalled_near(robot::TimeNs start) const {
    const double a = robot::to_seconds(start), z = a + 1.0 / c_.lines_per_second;
    for (const auto& [b, e] : c_.mount_stalls_s)
      if (b < z && e > a) return true;
    return false;
  }
  using Eigen3 = std::array<double, 3>;
  static Eigen3 cross(const Eigen3& a, const Eigen3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  RotatingFanConfig c_;
  Eigen3 axis_{}, forward_{}, side_{};
  std::vector<double> fan_cos_, fan_sin_, advance_cos_, advance_sin_;
  std::vector<robot::TimeNs> beam_offset_;
  // One mount turn of pulses when it repeats exactly, else empty (see the constructor).
  std::vector<Pulse> table_;
  std::uint64_t lines_per_turn_ = 0;
  robot::TimeNs ns_per_line_ = 0;
};

class MultiBeam : public ScanPattern {
 public:
  explicit MultiBeam(const MultiBeamConfig& c)
      : c_(c), firing_rate_(c.rev_per_s * kTwoPi / c.azimuth_step) {}
  robot::TimeNs slice_period() const override {
    return robot::from_seconds(1.0 / c_.rev_per_s / c_.slices_per_revolution);
  }
  robot::TimeNs scan_period() const override { return robot::from_seconds(1.0 / c_.rev_per_s); }

 protected:
  void append_pulses(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& out) const override {
    for (std::uint64_t f = first_at_or_after(t0, firing_rate_);; ++f) {
      const robot::TimeNs t = emission_time(f, firing_rate_);
      if (t >= t1) break;
      const double azimuth = wrap_angle(static_cast<double>(f) * c_.azimuth_step);
      for (int ch = 0; ch < c_.channels; ++ch) {
        const double elevation =
            c_.channels == 1
                ? c_.min_elevation
                : c_.min_elevation + ch * (c_.max_elevation - c_.min_elevation) / (c_.channels - 1);
        out.push_back(make_pulse(f * static_cast<std::uint64_t>(c_.channels) + ch, t, azimuth,
                                 elevation, static_cast<std::uint32_t>(ch)));
      }
    }
  }

 private:
  MultiBeamConfig c_;
  double firing_rate_;
};

class CsvPattern : public ScanPattern {
 public:
  struct Row {
    robot::TimeNs time;
    float azimuth, elevation;
  };
  // The rows repeat every period: they are tabulated once, directions and all.
  CsvPattern(const std::vector<Row>& rows, robot::TimeNs period, int slices)
      : period_(period), slices_(slices) {
    for (std::size_t r = 0; r < rows.size(); ++r)
      table_.push_back(make_pulse(r, rows[r].time, rows[r].azimuth, rows[r].elevation,
                                  static_cast<std::uint32_t>(r)));
  }
  void pulse_runs(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>&,
                  std::vector<PulseRun>& runs) const override {
    append_table_runs(table_, period_, first_pulse_at_or_after(t0), first_pulse_at_or_after(t1),
                      runs);
  }
  robot::TimeNs slice_period() const override { return period_ / slices_; }
  robot::TimeNs scan_period() const override { return period_; }

 protected:
  // Never called by pulses(), as pulse_runs() is the table's.
  void append_pulses(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& out) const override {
    pulses(t0, t1, out);
  }

 private:
  // The number of the first pulse at or after t (rows' times lie within [0, period)).
  std::uint64_t first_pulse_at_or_after(robot::TimeNs t) const {
    if (t <= 0) return 0;
    const auto cycle = static_cast<std::uint64_t>(t / period_);
    const robot::TimeNs within = t - static_cast<robot::TimeNs>(cycle) * period_;
    const auto row = std::lower_bound(table_.begin(), table_.end(), within,
                                      [](const Pulse& p, robot::TimeNs v) { return p.time < v; });
    return cycle * table_.size() + static_cast<std::uint64_t>(row - table_.begin());
  }

  std::vector<Pulse> table_;  // one period's pulses
  robot::TimeNs period_;
  int slices_;
};

}  // namespace

void ScanPattern::pulse_runs(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& scratch,
                             std::vector<PulseRun>& runs) const {
  const std::size_t at = scratch.size();
  append_pulses(t0, t1, scratch);
  if (scratch.size() > at) runs.push_back({scratch.data() + at, scratch.size() - at, 0, 0});
}

void ScanPattern::pulses(robot::TimeNs t0, robot::TimeNs t1, std::vector<Pulse>& out) const {
  std::vector<Pulse> scratch;
  std::vector<PulseRun> runs;
  pulse_runs(t0, t1, scratch, runs);
  for (const PulseRun& run : runs) {
    for (std::size_t j = 0; j < run.count; ++j) {
      Pulse& p = out.emplace_back(run.first[j]);
      p.index += run.index_offset;
      p.time += run.time_offset;
    }
  }
}

std::unique_ptr<ScanPattern> make_spiral(const SpiralConfig& config) {
  return std::make_unique<Spiral>(config);
}
std::unique_ptr<ScanPattern> make_rotating_fan(const RotatingFanConfig& config) {
  return std::make_unique<RotatingFan>(config);
}
std::unique_ptr<ScanPattern> make_multi_beam(const MultiBeamConfig& config) {
  return std::make_unique<MultiBeam>(config);
}

std::unique_ptr<ScanPattern> make_csv_pattern(const std::filesystem::path& file, double period_s,
                                              int slices_per_period) {
  std::ifstream in(file);
  if (!in)
    throw robot::InputError(
        robot::InputProblem{file.string(), 0, 0, "", "cannot read scan pattern"});
  std::vector<CsvPattern::Row> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double t, az, el;
    if (!(fields >> t >> az >> el)) {
      if (rows.empty() && number == 1) continue;  // a header line
      throw robot::InputError(robot::InputProblem{file.string(), number, 0, "",
                                                  "expected: time_s, azimuth_deg, elevation_deg"});
    }
    const robot::TimeNs time = robot::from_seconds(t);
    if (!std::isfinite(t + az + el) || t < 0 || (!rows.empty() && time <= rows.back().time)) {
      throw robot::InputError(robot::InputProblem{file.string(), number, 0, "",
                                                  "times must be finite and increasing from 0"});
    }
    rows.push_back({time, static_cast<float>(az * std::numbers::pi / 180.0),
                    static_cast<float>(el * std::numbers::pi / 180.0)});
  }
  if (rows.size() < 2)
    throw robot::InputError(
        robot::InputProblem{file.string(), 0, 0, "", "a pattern needs at least 2 pulses"});
  robot::TimeNs period = robot::from_seconds(period_s);
  if (period_s <= 0.0) period = rows.back().time + (rows.back().time - rows[rows.size() - 2].time);
  if (period <= rows.back().time) {
    throw robot::InputError(robot::InputProblem{file.string(), 0, 0, "",
                                                "period must be longer than the last pulse time"});
  }
  return std::make_unique<CsvPattern>(rows, period, std::max(1, slices_per_period));
}

}  // namespace crossbench::sim::laser
