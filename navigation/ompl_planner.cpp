#include "navigation/ompl_planner.hpp"

#include <ompl/base/Goal.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/base/samplers/informed/PathLengthDirectInfSampler.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <mutex>
#include <stdexcept>

#include "mapping/beam_cells.hpp"

namespace crossbench::navigation {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// Where a state is, and which way the robot drives there, for either motion model.
struct Pose {
  double x, y, yaw;
};

Pose pose_of(const ob::State* s, OmplMotion motion) {
  if (motion == OmplMotion::kDubins) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return {se2->getX(), se2->getY(), se2->getYaw()};
  }
  const auto* r2 = s->as<ob::RealVectorStateSpace::StateType>();
  return {r2->values[0], r2->values[1], 0.0};
}

bool free_cell(const CostMap& map, double x, double y) {
  const mapping::CellIndex c = map.window().cell_of(x, y);
  return map.window().contains(c) && !std::isinf(map.cost(c));
}

bool drivable(const CostMap& map, double x, double y, double yaw) {
  const mapping::CellIndex c = map.window().cell_of(x, y);
  return map.window().contains(c) && !std::isinf(map.cost(c)) && map.allows(c, heading_bin(yaw));
}

// How far a segment's direction may lie off its heading bin's before the next bin's steps
// are its own too (of 22.5 deg). From 0 deg, the ramp world's climbs, whose profiles carry
// the map's noise, passed a little less often (OMPL's three planners, seeds 1-6: 11 of 18
// against 12 at 10 deg); the step world's was the same.
constexpr double kSideBinFrom = 10.0 * std::numbers::pi / 180.0;

// Whether the segment from p to q may be driven, along its own direction, through every cell
// it crosses; if not, `valid_until` gets the fraction of it before the first cell that forbids.
bool drivable_segment(const CostMap& map, const Pose& p, const Pose& q,
                      double* valid_until = nullptr) {
  const double direction = std::atan2(q.y - p.y, q.x - p.x);
  const int heading = heading_bin(direction);
  // A segment well off its bin's heading turns towards the next bin's: a step met there is
  // met by the segment too (at 112 deg, in the 90 deg bin along a step, the RRT*s drove
  // straight over the step world's edge). Its slopes and roll are the bin's own.
  const double off =
      std::remainder(direction - heading * (std::numbers::pi / 4.0), 2.0 * std::numbers::pi);
  const int side = std::abs(off) <= kSideBinFrom ? -1 : (heading + (off > 0.0 ? 1 : 7)) % 8;
  const mapping::GridWindow& w = map.window();
  double t_begin = 0.0, t_end = 1.0;
  if (!mapping::clip_to_window(w, p.x, p.y, q.x, q.y, t_begin, t_end) || t_begin != 0.0 ||
      t_end != 1.0) {
    if (valid_until) *valid_until = 0.0;
    return false;
  }
  bool valid = true;
  mapping::for_each_beam_cell(w, p.x, p.y, q.x, q.y, 0.0, 1.0,
                              [&](mapping::CellIndex c, double t_in, double) {
                                if (w.contains(c) && !std::isinf(map.cost(c)) &&
                                    map.allows(c, heading) && (side < 0 || map.step_free(c, side)))
                                  return true;
                                valid = false;
                                if (valid_until) *valid_until = t_in;
                                return false;
                              });
  return valid;
}

// Skid steer: a motion is a straight segment, driven along its own direction through every
// cell it crosses. (Checked every half cell instead, a segment could clip the corner of a
// cell between two checks: BIT* crossed a one-way band against its way so.)
class SegmentValidator : public ob::MotionValidator {
 public:
  SegmentValidator(const ob::SpaceInformationPtr& si, const CostMap& map)
      : ob::MotionValidator(si), map_(map) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    std::pair<ob::State*, double> unused{nullptr, 0.0};
    return check(a, b, unused);
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last_valid) const override {
    return check(a, b, last_valid);
  }

 private:
  bool check(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const {
    const Pose p = pose_of(a, OmplMotion::kSkidSteer), q = pose_of(b, OmplMotion::kSkidSteer);
    double valid_until = 0.0;
    if (drivable_segment(map_, p, q, &valid_until)) {
      ++valid_;
      return true;
    }
    if (last.first != nullptr) si_->getStateSpace()->interpolate(a, b, valid_until, last.first);
    last.second = valid_until;
    ++invalid_;
    return false;
  }
  const CostMap& map_;
};

// The drivability cost integrated along the path, as the grid A* counts it: (1 + cost) per
// metre. Never below the distance, so the straight line is an admissible heuristic. Along a
// Dubins arc it is taken from the two ends only: interpolating the arc, which recomputes the
// Dubins path at every step, made each RRT* iteration cost 25 ms.
class DriveCost : public ob::StateCostIntegralObjective {
 public:
  DriveCost(const ob::SpaceInformationPtr& si, const CostMap& map, OmplMotion motion)
      : ob::StateCostIntegralObjective(si, motion == OmplMotion::kSkidSteer),
        map_(map),
        motion_(motion) {
    setCostToGoHeuristic(&ob::goalRegionCostToGo);
  }
  ob::Cost stateCost(const ob::State* s) const override {
    const Pose p = pose_of(s, motion_);
    const mapping::CellIndex c = map_.window().cell_of(p.x, p.y);
    const float cost = map_.cost(c);
    return ob::Cost(1.0 + (std::isinf(cost) ? 0.0 : cost));
  }
  ob::Cost motionCostHeuristic(const ob::State* a, const ob::State* b) const override {
    const Pose p = pose_of(a, motion_), q = pose_of(b, motion_);
    return ob::Cost(std::hypot(q.x - p.x, q.y - p.y));
  }
  // The states that could improve a path of cost c have start-to-state-to-goal distance
  // under c: the ellipse that OMPL samples directly. Rejection sampling, the default for an
  // objective OMPL does not know, never ends once a path is near the straight line.
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& problem,
                                                   unsigned max_calls) const override {
    return std::make_shared<ob::PathLengthDirectInfSampler>(problem, max_calls);
  }

 private:
  const CostMap& map_;
  OmplMotion motion_;
};

// Anywhere within the tolerance of the goal's position, at any heading; sampled at the goal
// in each of the eight crossability headings.
class PlanarGoal : public ob::GoalSampleableRegion {
 public:
  PlanarGoal(const ob::SpaceInformationPtr& si, const Eigen::Vector2d& goal, double tolerance,
             OmplMotion motion)
      : ob::GoalSampleableRegion(si), goal_(goal), motion_(motion) {
    setThreshold(tolerance);
  }
  double distanceGoal(const ob::State* s) const override {
    const Pose p = pose_of(s, motion_);
    return std::hypot(p.x - goal_.x(), p.y - goal_.y());
  }
  void sampleGoal(ob::State* s) const override {
    if (motion_ == OmplMotion::kDubins) {
      auto* se2 = s->as<ob::SE2StateSpace::StateType>();
      se2->setXY(goal_.x(), goal_.y());
      se2->setYaw(std::remainder((next_++ % 8) * std::numbers::pi / 4.0, 2.0 * std::numbers::pi));
    } else {
      auto* r2 = s->as<ob::RealVectorStateSpace::StateType>();
      r2->values[0] = goal_.x();
      r2->values[1] = goal_.y();
    }
  }
  unsigned maxSampleCount() const override { return motion_ == OmplMotion::kDubins ? 8 : 1; }

 private:
  Eigen::Vector2d goal_;
  OmplMotion motion_;
  mutable unsigned next_ = 0;
};

// OMPL's generators all draw their seeds from one process-wide sequence, which can be seeded
// once, before the first generator exists; after that every plan's draws follow from the
// plans before it, which is deterministic in a single-threaded closed loop.
void seed_once(std::uint32_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    // Errors only: RRT* warns on every Dubins plan that the distance is not symmetric.
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    ompl::RNG::setSeed(seed == 0 ? 1 : seed);
  });
}

}  // namespace

std::optional<OmplPath> plan_ompl_path(const CostMap& map, const Eigen::Vector3d& start,
                                       const Eigen::Vector2d& goal,
                                       const OmplPlannerConfig& config) {
  if (config.motion == OmplMotion::kDubins && config.type != OmplPlannerType::kRrtStar) {
    throw std::invalid_argument(
        "dubins motion needs rrt_star: Informed RRT* and BIT* need a symmetric distance");
  }
  seed_once(config.seed);
  const mapping::GridWindow& w = map.window();
  const Eigen::Vector2d lo =
      w.centre_of(w.origin()) - Eigen::Vector2d::Constant(0.5 * w.resolution());
  const double side = w.cells() * w.resolution();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, lo.x()), bounds.setHigh(0, lo.x() + side);
  bounds.setLow(1, lo.y()), bounds.setHigh(1, lo.y() + side);

  ob::StateSpacePtr space;
  if (config.motion == OmplMotion::kDubins) {
    auto dubins = std::make_shared<ob::DubinsStateSpace>(config.turning_radius_m);
    dubins->setBounds(bounds);
    space = dubins;
  } else {
    auto plane = std::make_shared<ob::RealVectorStateSpace>(2);
    plane->setBounds(bounds);
    space = plane;
  }
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const OmplMotion motion = config.motion;
  if (motion == OmplMotion::kDubins) {
    // A Dubins state's yaw is the way it drives (forward only): check it at every state.
    si->setStateValidityChecker([&map](const ob::State* s) {
      const Pose p = pose_of(s, OmplMotion::kDubins);
      return drivable(map, p.x, p.y, p.yaw);
    });
    si->setStateValidityCheckingResolution(0.5 * w.resolution() / space->getMaximumExtent());
  } else {
    si->setStateValidityChecker([&map](const ob::State* s) {
      const Pose p = pose_of(s, OmplMotion::kSkidSteer);
      return free_cell(map, p.x, p.y);
    });
    si->setMotionValidator(std::make_shared<SegmentValidator>(si, map));
  }
  si->setup();

  ob::ScopedState<> from(space);
  if (motion == OmplMotion::kDubins) {
    from->as<ob::SE2StateSpace::StateType>()->setXY(start.x(), start.y());
    from->as<ob::SE2StateSpace::StateType>()->setYaw(start.z());
  } else {
    from[0] = start.x();
    from[1] = start.y();
  }
  if (!si->satisfiesBounds(from.get())) return std::nullopt;
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  problem->addStartState(from);
  problem->setGoal(std::make_shared<PlanarGoal>(si, goal, config.goal_tolerance_m, motion));
  problem->setOptimizationObjective(std::make_shared<DriveCost>(si, map, motion));

  ob::PlannerPtr planner;
  switch (config.type) {
    case OmplPlannerType::kRrtStar: {
      auto p = std::make_shared<og::RRTstar>(si);
      p->setRange(config.range_m);
      planner = p;
      break;
    }
    case OmplPlannerType::kInformedRrtStar: {
      auto p = std::make_shared<og::InformedRRTstar>(si);
      p->setRange(config.range_m);
      planner = p;
      break;
    }
    case OmplPlannerType::kBitStar: {
      auto p = std::make_shared<og::BITstar>(si);
      p->setUseKNearest(false);  // the r-disc graph of the BIT* paper
      planner = p;
      break;
    }
  }
  planner->setProblemDefinition(problem);
  planner->setup();
  ob::IterationTerminationCondition budget(config.iterations);
  planner->solve(budget);
  if (!problem->hasExactSolution()) return std::nullopt;

  auto* path = problem->getSolutionPath()->as<og::PathGeometric>();
  OmplPath out;
  out.cost = path->cost(problem->getOptimizationObjective()).value();
  out.length_m = path->length();
  out.iterations = budget.getTimesCalled();
  path->interpolate(
      std::max<unsigned>(2, static_cast<unsigned>(std::ceil(out.length_m / w.resolution())) + 1));
  const auto& states = path->getStates();
  for (std::size_t i = 0; i < states.size(); ++i) {
    Pose p = pose_of(states[i], motion);
    if (motion == OmplMotion::kSkidSteer) {
      const Pose q = pose_of(states[std::min(i + 1, states.size() - 1)], motion);
      const Pose r = i > 0 ? pose_of(states[i - 1], motion) : p;
      p.yaw = i + 1 < states.size() ? std::atan2(q.y - p.y, q.x - p.x)
                                    : std::atan2(p.y - r.y, p.x - r.x);
    }
    out.poses.emplace_back(p.x, p.y, p.yaw);
  }
  return out;
}

std::optional<double> ompl_path_cost(const CostMap& map,
                                     const std::vector<Eigen::Vector3d>& poses) {
  double cost = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d& p = poses[i];
    if (!drivable(map, p.x(), p.y(), p.z())) return std::nullopt;
    if (i == 0) continue;
    const Eigen::Vector3d& q = poses[i - 1];
    // Every cell between two poses too, as the planner's validator has it.
    if ((p - q).head<2>().norm() > 1e-9 &&
        !drivable_segment(map, {q.x(), q.y(), q.z()}, {p.x(), p.y(), p.z()}))
      return std::nullopt;
    const float a = map.cost(map.window().cell_of(q.x(), q.y()));
    const float b = map.cost(map.window().cell_of(p.x(), p.y()));
    cost += (p.head<2>() - q.head<2>()).norm() * (1.0 + 0.5 * (a + b));
  }
  return cost;
}

}  // namespace crossbench::navigation
