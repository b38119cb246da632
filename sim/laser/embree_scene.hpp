#pragma once
// The laser's view of the world (Embree, kept behind this interface): a two-level scene of
// the static triangles (terrain and objects, the very set physics collides with) instanced
// once, plus one instance per moving body (scripted objects, the robot's own chassis and
// wheels) whose transforms are updated each step instead of rebuilding anything.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "robot/robot_model.hpp"
#include "robot/time.hpp"
#include "sim/world.hpp"

namespace crossbench::sim::laser {

struct Ray {
  Eigen::Vector3f origin;
  Eigen::Vector3f direction;  // unit
  float t_near = 0.f;
  float t_far = 1e30f;
};

struct Hit {
  float range = 0.f;                                  // 0: nothing hit
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // unit, world frame, facing the ray
  int material = -1;  // World::materials() index; robot_material() for the robot itself
  int object = -1;    // WorldConfig::objects index; -1 for terrain and robot
  bool robot = false;
};

class EmbreeScene {
 public:
  EmbreeScene(const World& world, const robot::RobotModel& robot);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Moves the instances to time `t` and the robot to its pose; then re-commits the small
  // top-level scene (microseconds), never the static one.
  void update(robot::TimeNs t, const Eigen::Isometry3d& T_world_base,
              const std::vector<double>& wheel_angles);
  // Traces rays given in emission order; hits[i] answers rays[i]. Thread-safe.
  void trace(const std::vector<Ray>& rays, std::vector<Hit>& hits, std::size_t begin,
             std::size_t end) const;
  int robot_material() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crossbench::sim::laser
