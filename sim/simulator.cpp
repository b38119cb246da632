#include "sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

namespace crossbench::sim {
namespace {

robot::TimeNs period_ns(double rate_hz) { return robot::from_seconds(1.0 / rate_hz); }

}  // namespace

struct Simulator::Impl {
  Impl(const World& w, const robot::RobotModel& r, const SimulatorConfig& c)
      : world(w),
        robot(r),
        config(c),
        physics(w, r, c.start_xy_yaw, c.physics),
        imu(c.imu,
            r.T_base_link(c.imu.frame == "base" ? r.base().name : c.imu.frame)
                .value_or(Eigen::Isometry3d::Identity()),
            c.seed, c.physics.gravity_mps2),
        verdicts(c.mission, c.verdicts),
        state(physics.vehicle_state()),
        odometry(r, c.odometry, c.start_xy_yaw, state.T_world_base.translation().z()) {
    previous_imu_velocity = imu_point_velocity();
    if (!c.lasers.empty()) scene = std::make_unique<laser::EmbreeScene>(w, r);
    for (const auto& lc : c.lasers) {
      const auto mount = r.T_base_link(lc.mount_link);
      if (!mount) throw std::invalid_argument("laser " + lc.name + ": no link " + lc.mount_link);
      Sensor sensor{laser::LaserModel(lc, w.materials(), c.robot_material, c.seed),
                    *mount * lc.T_mount_sensor,
                    {},
                    {},
                    -1};
      sensor.T_world_sensor = state.T_world_base * sensor.T_base_sensor;
      sensors.push_back(std::move(sensor));
    }
    if (!c.faults.empty()) {
      std::map<std::string, double> ranges;
      for (const auto& lc : c.lasers) ranges[lc.name] = lc.max_range_m;
      injector.emplace(c.faults, c.seed,
                       static_cast<robot::TimeNs>(c.mission.time_limit_s * robot::kNsPerSecond),
                       std::move(ranges));
    }
  }

  struct Sensor {
    laser::LaserModel model;
    Eigen::Isometry3d T_base_sensor;
    Eigen::Isometry3d T_world_sensor;  // at the end of the last step
    robot::LaserScan slice;            // being filled
    std::int64_t slice_index;
  };

  // Casts this step's pulses of every scanner and hands out each slice once it is complete.
  void scan_lasers(robot::TimeNs t0, robot::TimeNs t1, robot::Autonomy& autonomy,
                   SimulatorObserver* observer) {
    if (sensors.empty()) return;
    scene->update(t1, state.T_world_base, state.wheel_angles);
    for (Sensor& s : sensors) {
      const Eigen::Isometry3d T1 = state.T_world_base * s.T_base_sensor;
      returns.clear();
      s.model.scan(t0, t1, s.T_world_sensor, T1, *scene, config.threads, returns);
      s.T_world_sensor = T1;
      const robot::TimeNs period = s.model.config().pattern->slice_period();
      for (const auto& r : returns) {
        const std::int64_t index = r.stamp / period;
        if (index != s.slice_index && !s.slice.returns.empty()) publish(s, autonomy, observer);
        if (s.slice.returns.empty()) {
          s.slice.stamp = r.stamp;
          s.slice_index = index;
        }
        s.slice.returns.push_back(r);
        ++metrics.laser_pulses;
        metrics.laser_returns += r.range > 0.f;
      }
    }
  }

  void publish(Sensor& s, robot::Autonomy& autonomy, SimulatorObserver* observer) {
    s.slice.sensor = s.model.config().name;
    s.slice.frame = s.model.config().name;
    if (injector) {
      delivered.clear();
      injector->on_slice(s.slice, now, delivered);
      for (const auto& slice : delivered) deliver(slice, autonomy, observer);
    } else {
      deliver(s.slice, autonomy, observer);
    }
    ++s.slice.sequence;
    s.slice.returns.clear();
  }

  void deliver(const robot::LaserScan& slice, robot::Autonomy& autonomy,
               SimulatorObserver* observer) {
    timed(compute.autonomy_s, [&] { autonomy.on_laser_scan(slice); });
    if (observer != nullptr) observer->on_laser_scan(slice);
  }

  // Slices that a slow link held back and that arrive by now.
  void release_delayed(robot::Autonomy& autonomy, SimulatorObserver* observer) {
    if (!injector) return;
    delivered.clear();
    injector->release(now, delivered);
    for (const auto& slice : delivered) deliver(slice, autonomy, observer);
  }

  // Adds the wall time of f() to `total` (figures only).
  template <typename F>
  static void timed(double& total, F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  Eigen::Vector3d imu_point_velocity() const {
    const Eigen::Vector3d r_world = state.T_world_base.linear() * imu.T_base_imu().translation();
    return state.linear_velocity_world + state.angular_velocity_world.cross(r_world);
  }

  const World& world;
  const robot::RobotModel& robot;
  std::unique_ptr<laser::EmbreeScene> scene;
  std::vector<Sensor> sensors;
  std::vector<robot::LaserReturn> returns;
  std::optional<FaultInjector> injector;
  std::vector<robot::LaserScan> delivered;
  SimulatorObserver* observer = nullptr;
  SimulatorConfig config;
  PhysicsWorld physics;
  ImuModel imu;
  VerdictMonitor verdicts;
  VehicleState state;
  WheelOdometry odometry;
  robot::Odometry last_odometry;
  robot::DriveCommand command;
  robot::TimeNs now = 0;
  robot::TimeNs next_autonomy = 0, next_imu = 0, next_odometry = 0, next_sample = 0;
  robot::TimeNs arrived_since = -1;  // the autonomy has said it arrived since then
  Eigen::Vector3d previous_imu_velocity = Eigen::Vector3d::Zero();  // at the last IMU sample
  robot::TimeNs previous_imu_stamp = 0;
  bool started = false;
  EndReason reason = EndReason::kNone;
  std::string gave_up;  // the autonomy's reason, when it gave up
  ComputeTimes compute;
  RunMetrics metrics;
  Eigen::Vector2d last_position = Eigen::Vector2d::Zero();
};

Simulator::Simulator(const World& world, const robot::RobotModel& robot,
                     const SimulatorConfig& config)
    : impl_(std::make_unique<Impl>(world, robot, config)) {
  impl_->last_position = impl_->state.T_world_base.translation().head<2>();
  impl_->last_odometry = impl_->odometry.update(0, impl_->state.wheel_angles);
}

Simulator::~Simulator() = default;

const FaultInjector* Simulator::faults() const {
  return impl_->injector ? &*impl_->injector : nullptr;
}

robot::TimeNs Simulator::now() const { return impl_->now; }
const VehicleState& Simulator::state() const { return impl_->state; }
const robot::Odometry& Simulator::odometry() const { return impl_->last_odometry; }

std::vector<double> Simulator::wheel_rates_for(const robot::DriveCommand& command) const {
  const robot::RobotModel& robot = impl_->robot;
  const double ratio = robot.wheelbase() / robot.track_width();
  const double half_track =
      0.5 * robot.track_width() * impl_->config.drive_track_scale.value_or(1.0 + ratio * ratio);
  std::vector<double> rates(robot.wheels.size());
  double scale = 1.0;
  for (std::size_t i = 0; i < rates.size(); ++i) {
    const robot::Wheel& w = robot.wheels[i];
    const double speed = command.linear + (w.left ? -1.0 : 1.0) * command.angular * half_track;
    rates[i] = speed / (w.radius * w.forward_sign);
    if (std::abs(rates[i]) > w.velocity_limit)
      scale = std::min(scale, w.velocity_limit / std::abs(rates[i]));
  }
  // One scale for all wheels keeps the commanded curvature when a motor saturates.
  for (double& r : rates) r *= scale;
  return rates;
}

EndReason Simulator::step(robot::Autonomy& autonomy) {
  Impl& s = *impl_;
  if (s.reason != EndReason::kNone) return s.reason;
  if (!s.started) {
    autonomy.start(robot::MissionGoal{s.config.mission.waypoints, s.config.mission.tolerance_m,
                                      s.config.mission.area});
    Impl::timed(s.compute.autonomy_s, [&] { autonomy.on_odometry(s.last_odometry); });
    s.next_odometry = period_ns(s.config.odometry.rate_hz);
    s.started = true;
  }
  if (s.now >= s.next_autonomy) {
    Impl::timed(s.compute.autonomy_s, [&] { s.command = autonomy.command(s.now); });
    s.command.stamp = s.now;
    if (autonomy.gave_up()) {
      s.reason = EndReason::kUnreachable;
      s.gave_up = *autonomy.gave_up();
      return s.reason;
    }
    if (autonomy.stopped_safely()) {
      s.reason = EndReason::kStoppedSafely;
      s.gave_up = *autonomy.stopped_safely();
      return s.reason;
    }
    if (!autonomy.arrived()) {
      s.arrived_since = -1;
    } else if (s.arrived_since < 0) {
      s.arrived_since = s.now;
    }
    // The base holds still while the odometry levels the IMU (OdometryConfig::levelling_s).
    const bool levelling = robot::to_seconds(s.now) < s.config.odometry.levelling_s;
    s.physics.set_wheel_rates(levelling ? std::vector<double>(s.robot.wheels.size(), 0.0)
                                        : wheel_rates_for(s.command));
    s.next_autonomy += period_ns(s.config.autonomy_rate_hz);
  }
  const robot::TimeNs dt = s.physics.step_ns();
  Impl::timed(s.compute.physics_s, [&] { s.physics.step(s.now + dt); });
  s.now += dt;
  s.state = s.physics.vehicle_state();
  {
    const double autonomy_before = s.compute.autonomy_s;
    double laser = 0.0;
    Impl::timed(laser, [&] {
      s.scan_lasers(s.now - dt, s.now, autonomy, s.observer);
      s.release_delayed(autonomy, s.observer);
    });
    s.compute.laser_s += laser - (s.compute.autonomy_s - autonomy_before);
  }

  if (s.now >= s.next_imu) {
    // The mean acceleration over the sample period, as a MEMS accelerometer's anti-aliasing
    // filter gives it, rather than the last physics step's: the same at the default rates
    // (both 160 Hz), but an IMU sampling slower than the physics no longer aliases the
    // chassis' contact jitter, and the levelling's mean of samples telescopes exactly.
    const Eigen::Vector3d imu_velocity = s.imu_point_velocity();
    const Eigen::Vector3d imu_acceleration =
        (imu_velocity - s.previous_imu_velocity) / robot::to_seconds(s.now - s.previous_imu_stamp);
    s.previous_imu_velocity = imu_velocity;
    s.previous_imu_stamp = s.now;
    robot::Imu sample =
        s.imu.sample(s.now, s.state.T_world_base, s.state.angular_velocity_world, imu_acceleration);
    if (s.injector) s.injector->apply_to_imu(sample);
    Impl::timed(s.compute.localization_s,
                [&] { s.odometry.add_imu(sample, s.imu.T_base_imu().linear()); });
    Impl::timed(s.compute.autonomy_s, [&] { autonomy.on_imu(sample); });
    s.next_imu += period_ns(s.config.imu.rate_hz);
  }
  if (s.now >= s.next_odometry) {
    Impl::timed(s.compute.localization_s, [&] {
      s.last_odometry = s.odometry.update(
          s.now, s.injector ? s.injector->encoder_angles(s.now, s.state.wheel_angles)
                            : s.state.wheel_angles);
    });
    if (s.config.oracle_pose) s.last_odometry.T_odom_base = s.state.T_world_base;
    s.metrics.max_odometry_error_m =
        std::max(s.metrics.max_odometry_error_m,
                 (s.last_odometry.T_odom_base.translation() - s.state.T_world_base.translation())
                     .head<2>()
                     .norm());
    Impl::timed(s.compute.autonomy_s, [&] { autonomy.on_odometry(s.last_odometry); });
    s.next_odometry += period_ns(s.config.odometry.rate_hz);
  }

  const Eigen::Vector2d p = s.state.T_world_base.translation().head<2>();
  s.metrics.distance_m += (p - s.last_position).norm();
  s.last_position = p;
  s.metrics.max_tilt_rad =
      std::max(s.metrics.max_tilt_rad,
               std::acos(std::clamp(s.state.T_world_base.linear()(2, 2), -1.0, 1.0)));
  s.reason = s.verdicts.update(s.now, s.state.T_world_base, s.command, s.physics.object_contacts());
  // Arrived and settled (the brakes hold within a physics step or two) without the verdict
  // counting the goal: the stack's pose is off, and waiting out the time limit tells nothing.
  constexpr robot::TimeNs kSettle = 2'000'000'000;
  if (s.reason == EndReason::kNone && s.arrived_since >= 0 && s.now - s.arrived_since >= kSettle)
    s.reason = EndReason::kArrivedOffGoal;
  return s.reason;
}

RunOutcome Simulator::outcome() const {
  const Impl& s = *impl_;
  RunOutcome out;
  out.reason = s.reason;
  out.gave_up = s.gave_up;
  out.compute = s.compute;
  out.sim_time = s.now;
  out.waypoints_reached = s.verdicts.waypoints_reached();
  out.collided_object = s.verdicts.collided_object();
  out.metrics = s.metrics;
  const Eigen::Vector2d gt = s.state.T_world_base.translation().head<2>();
  out.metrics.odometry_error_m = (s.last_odometry.T_odom_base.translation().head<2>() - gt).norm();
  out.metrics.odometry_drift =
      s.metrics.distance_m > 0.0 ? out.metrics.odometry_error_m / s.metrics.distance_m : 0.0;
  out.metrics.mean_speed_mps = s.now > 0 ? s.metrics.distance_m / robot::to_seconds(s.now) : 0.0;
  if (!s.config.mission.waypoints.empty()) {
    out.metrics.final_goal_distance_m = (s.config.mission.waypoints.back() - gt).norm();
  }
  return out;
}

RunOutcome Simulator::run(robot::Autonomy& autonomy, SimulatorObserver* observer,
                          const std::atomic<bool>* stop) {
  Impl& s = *impl_;
  s.observer = observer;
  std::optional<robot::TimeNs> last_recorded;
  const auto record = [&] {
    // One sample per stamp: a run that ends on a sample's own step (a give-up, Ctrl-C) must
    // not repeat it, or the trajectory files would have a stamp twice.
    if (observer == nullptr || last_recorded == s.now) return;
    last_recorded = s.now;
    TrajectorySample sample;
    sample.stamp = s.now;
    sample.T_world_base = s.state.T_world_base;
    sample.T_odom_base = s.last_odometry.T_odom_base;
    sample.velocity_world = s.state.linear_velocity_world;
    sample.command = s.command;
    observer->on_sample(sample);
  };
  record();
  s.next_sample = period_ns(s.config.trajectory_rate_hz);
  while (step(autonomy) == EndReason::kNone) {
    if (s.now >= s.next_sample) {
      record();
      s.next_sample += period_ns(s.config.trajectory_rate_hz);
    }
    if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
      s.reason = EndReason::kInterrupted;
      break;
    }
  }
  record();  // the final state, whatever ended the run
  return outcome();
}

}  // namespace crossbench::sim
