#include "sim/faults.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace crossbench::sim {

namespace {

constexpr robot::TimeNs kForever = std::numeric_limits<robot::TimeNs>::max();

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

robot::TimeNs to_ns(double seconds) {
  return static_cast<robot::TimeNs>(std::llround(seconds * robot::kNsPerSecond));
}

}  // namespace

std::string to_string(FaultType type) {
  switch (type) {
    case FaultType::kBreakdown:
      return "breakdown";
    case FaultType::kLinkLoss:
      return "link_loss";
    case FaultType::kRangeDegradation:
      return "range_degradation";
    case FaultType::kSpuriousReturns:
      return "spurious_returns";
    case FaultType::kLatency:
      return "latency";
    case FaultType::kMotorStall:
      return "motor_stall";
    case FaultType::kAngleCharacteristic:
      return "angle_characteristic";
    case FaultType::kWheelSlip:
      return "wheel_slip";
    case FaultType::kEncoderStall:
      return "encoder_stall";
    case FaultType::kGyroBias:
      return "gyro_bias";
  }
  return "unknown";
}

double characteristic_angle(const std::array<double, 4>& c, double phi) {
  return c[0] * std::sin(phi) + c[1] * std::cos(phi) + c[2] * std::sin(2 * phi) +
         c[3] * std::cos(2 * phi);
}

bool is_scanner_fault(FaultType type) {
  return type != FaultType::kWheelSlip && type != FaultType::kEncoderStall &&
         type != FaultType::kGyroBias;
}

std::optional<FaultType> fault_type(const std::string& name) {
  for (auto t : {FaultType::kBreakdown, FaultType::kLinkLoss, FaultType::kRangeDegradation,
                 FaultType::kSpuriousReturns, FaultType::kLatency, FaultType::kMotorStall,
                 FaultType::kAngleCharacteristic, FaultType::kWheelSlip, FaultType::kEncoderStall,
                 FaultType::kGyroBias})
    if (to_string(t) == name) return t;
  return std::nullopt;
}

FaultInjector::FaultInjector(std::vector<FaultConfig> faults, std::uint64_t seed,
                             robot::TimeNs horizon, std::map<std::string, double> max_range_m)
    : faults_(std::move(faults)), max_range_m_(std::move(max_range_m)) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultConfig& f = faults_[i];
    const std::string what = "fault " + std::to_string(i) + " (" + to_string(f.type) + "): ";
    if (!(f.severity >= 0.0 && f.severity <= 1.0))
      throw std::invalid_argument(what + "severity must be within 0..1");
    if (!(f.at_s >= 0.0)) throw std::invalid_argument(what + "at_s must be >= 0");
    if (f.until_s && !(*f.until_s > f.at_s))
      throw std::invalid_argument(what + "until_s must come after at_s");
    if (f.rate_hz < 0.0 || (f.rate_hz > 0.0 && !(f.duration_s > 0.0)))
      throw std::invalid_argument(what + "rate_hz needs a positive duration_s");
    if (f.delay_s < 0.0 || f.jitter_s < 0.0)
      throw std::invalid_argument(what + "delay_s and jitter_s must be >= 0");
    random_.emplace_back(seed, "fault_" + std::to_string(i));
    std::vector<FaultEpisode> episodes;
    const robot::TimeNs begin = to_ns(f.at_s);
    const robot::TimeNs end = f.until_s ? to_ns(*f.until_s) : kForever;
    if (f.rate_hz <= 0.0) {
      episodes.push_back({begin, end});
    } else {
      // Poisson arrivals; each episode lasts duration_s (overlaps merge).
      const RandomStream arrivals = random_.back().child(1);
      double t = f.at_s;
      for (std::uint64_t k = 0;; ++k) {
        t += -std::log(1.0 - arrivals.uniform(k)) / f.rate_hz;
        const robot::TimeNs b = to_ns(t);
        if (b >= std::min(end, horizon)) break;
        const robot::TimeNs e = std::min(end, to_ns(t + f.duration_s));
        if (!episodes.empty() && b <= episodes.back().end)
          episodes.back().end = std::max(episodes.back().end, e);
        else
          episodes.push_back({b, e});
      }
    }
    episodes_.push_back(std::move(episodes));
  }
}

bool FaultInjector::active(std::size_t fault, robot::TimeNs t) const {
  for (const auto& e : episodes_[fault])
    if (t >= e.begin && t < e.end) return true;
  return false;
}

void FaultInjector::on_slice(const robot::LaserScan& input, robot::TimeNs now,
                             std::vector<robot::LaserScan>& deliver) {
  robot::LaserScan slice = input;
  robot::TimeNs due = now;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultConfig& f = faults_[i];
    if ((!f.sensor.empty() && f.sensor != slice.sensor) || !active(i, slice.stamp)) continue;
    const RandomStream r = random_[i].child(fnv1a(slice.sensor)).child(slice.sequence);
    switch (f.type) {
      case FaultType::kBreakdown:
        return;
      case FaultType::kLinkLoss:
        if (r.uniform(0) < f.severity) {
          return;
        }
        break;
      case FaultType::kRangeDegradation: {
        // Fog and dirt: the declared range shrinks to (1 - 0.8 s) of itself, a fraction s / 2
        // of the echoes is lost anyway, and what comes back is noisier by 5 cm x s.
        const auto declared = max_range_m_.find(slice.sensor);
        const double reach =
            (1.0 - 0.8 * f.severity) * (declared != max_range_m_.end() ? declared->second : 1e9);
        for (std::size_t k = 0; k < slice.returns.size(); ++k) {
          auto& p = slice.returns[k];
          if (p.range <= 0.f) continue;
          if (p.range > reach || r.uniform(2 * k) < 0.5 * f.severity) {
            p.range = 0.f;
            p.intensity = 0.f;
          } else {
            p.range = std::max(
                0.f, p.range + static_cast<float>(0.05 * f.severity * r.gaussian(2 * k + 1)));
          }
        }
        break;
      }
      case FaultType::kSpuriousReturns:
        // Dust: a fraction 0.2 s of the pulses echoes off a particle 0.3-2 m out.
        for (std::size_t k = 0; k < slice.returns.size(); ++k) {
          auto& p = slice.returns[k];
          if (r.uniform(2 * k) < 0.2 * f.severity) {
            p.range = static_cast<float>(r.uniform(2 * k + 1, 0.3, 2.0));
            p.intensity = 0.05f;
          }
        }
        break;
      case FaultType::kAngleCharacteristic: {
        const Eigen::Vector3d axis =
            Eigen::Vector3d(f.mount_axis[0], f.mount_axis[1], f.mount_axis[2]).normalized();
        for (auto& p : slice.returns) {
          const double phi = 2.0 * M_PI * f.mount_rev_per_s * robot::to_seconds(p.stamp);
          const double delta = f.severity * characteristic_angle(f.characteristic, phi);
          const double ce = std::cos(p.elevation);
          const Eigen::Vector3d d(ce * std::cos(p.azimuth), ce * std::sin(p.azimuth),
                                  std::sin(p.elevation));
          const Eigen::Vector3d reported = Eigen::AngleAxisd(delta, axis) * d;
          p.azimuth = static_cast<float>(std::atan2(reported.y(), reported.x()));
          p.elevation = static_cast<float>(std::asin(std::clamp(reported.z(), -1.0, 1.0)));
        }
        break;
      }
      case FaultType::kMotorStall:  // the pattern itself stalls
      case FaultType::kWheelSlip:   // not the scanner's
      case FaultType::kEncoderStall:
      case FaultType::kGyroBias:
        break;
      case FaultType::kLatency: {
        due += to_ns(f.severity * f.delay_s + r.uniform(0) * f.jitter_s);
        const robot::TimeNs offset = to_ns(f.clock_offset_s);
        slice.stamp += offset;
        for (auto& p : slice.returns) p.stamp += offset;
        break;
      }
    }
  }
  if (due <= now && held_.empty()) {
    deliver.push_back(std::move(slice));
    return;
  }
  // A link delivers in order: a slice never overtakes the one before it.
  if (!held_.empty()) due = std::max(due, held_.back().due);
  held_.push_back({due, std::move(slice)});
  release(now, deliver);
}

std::vector<double> FaultInjector::encoder_angles(robot::TimeNs t,
                                                  const std::vector<double>& truth) {
  if (last_truth_.size() != truth.size()) {
    last_truth_ = truth;
    encoder_offset_.assign(truth.size(), 0.0);
  }
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultConfig& f = faults_[i];
    if ((f.type != FaultType::kWheelSlip && f.type != FaultType::kEncoderStall) || !active(i, t))
      continue;
    for (std::size_t w = 0; w < truth.size(); ++w) {
      const double turned = truth[w] - last_truth_[w];
      if (f.type == FaultType::kWheelSlip) encoder_offset_[w] += f.severity * turned;
      if (f.type == FaultType::kEncoderStall && (f.wheel < 0 || f.wheel == static_cast<int>(w)))
        encoder_offset_[w] -= turned;  // counts nothing
    }
  }
  last_truth_ = truth;
  std::vector<double> measured = truth;
  for (std::size_t w = 0; w < truth.size(); ++w) measured[w] += encoder_offset_[w];
  return measured;
}

void FaultInjector::apply_to_imu(robot::Imu& sample) const {
  for (std::size_t i = 0; i < faults_.size(); ++i)
    if (faults_[i].type == FaultType::kGyroBias && active(i, sample.stamp))
      sample.angular_velocity.z() += faults_[i].severity * faults_[i].bias_radps;
}

void FaultInjector::release(robot::TimeNs now, std::vector<robot::LaserScan>& deliver) {
  while (!held_.empty() && held_.front().due <= now) {
    deliver.push_back(std::move(held_.front().slice));
    held_.pop_front();
  }
}

}  // namespace crossbench::sim
