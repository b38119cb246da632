#pragma once
// The laser's view of the world (Embree, kept behind this interface): the static triangles
// (terrain and objects, the very set physics collides with) as one scene traced directly;
// the robot's chassis, with the wheels that are round about their axle, as one scene in the
// base frame that rays are brought into; and one instance per other moving body (scripted
// objects, any other wheel) in a top-level scene whose transforms are updated each step.
// Nothing is rebuilt, and without such bodies nothing is committed after the build.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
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

// One ray and, once traced, its hit, in the memory layout of Embree's RTCRayHit (the .cpp
// checks every offset), so that a model writes its rays once and Embree traces them in
// place: no copies in and out per ray.
struct alignas(16) TracedRay {
  float org_x = 0.f, org_y = 0.f, org_z = 0.f, t_near = 0.f;
  float dir_x = 1.f, dir_y = 0.f, dir_z = 0.f, time = 0.f;
  float t_far = 1e30f;          // the range of the hit once traced
  unsigned mask = 0xFFFFFFFFu;  // Debian's Embree checks masks: 0 would hit nothing
  unsigned id = 0, flags = 0;
  float ng_x = 0.f, ng_y = 0.f, ng_z = 0.f, u = 0.f, v = 0.f;
  static constexpr unsigned kInvalid = 0xFFFFFFFFu;  // Embree's RTC_INVALID_GEOMETRY_ID
  unsigned prim_id = 0;
  unsigned geom_id = kInvalid;  // stays so when nothing is hit
  unsigned inst_id = kInvalid;  // so for a hit on the static triangles

  void set(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, float near, float far) {
    org_x = origin.x(), org_y = origin.y(), org_z = origin.z(), t_near = near;
    dir_x = direction.x(), dir_y = direction.y(), dir_z = direction.z();
    t_far = far;
    geom_id = inst_id = kInvalid;
  }
  bool hit() const { return geom_id != kInvalid; }
  Ray ray() const { return {{org_x, org_y, org_z}, {dir_x, dir_y, dir_z}, t_near, t_far}; }
};

// What a laser model needs of a traced ray's hit: the cosine of the angle between the ray
// and the surface normal as |n . d| / |n| of Embree's normal n, which is not unit (the
// model decides what it can on the squares, before any square root or division), and the
// surface's material.
struct Incidence {
  float abs_dot = 0.f;         // |n . d|
  float normal_norm_sq = 1.f;  // |n|^2
  int material = -1;
};

// The scene's tables that turn a traced ray's ids into its material and world normal, for a
// model's hot loop to read inline, without a call per ray (EmbreeScene::lookup(); valid
// while the scene lives; the rotations follow update()).
struct HitLookup {
  std::size_t terrain_triangles = 0;  // the static scene's first triangles: one material
  int terrain_material = 0;
  const std::uint16_t* triangle_material = nullptr;    // the static scene's, per triangle
  const Eigen::Matrix3f* instance_rotation = nullptr;  // per inst_id: object to world
  const int* instance_material = nullptr;

  // A ray that hit (ray.hit()); Embree's normal faces either way.
  Incidence incidence(const TracedRay& ray) const {
    Eigen::Vector3f n(ray.ng_x, ray.ng_y, ray.ng_z);
    int material = terrain_material;
    if (ray.inst_id != TracedRay::kInvalid) {
      n = instance_rotation[ray.inst_id] * n;
      material = instance_material[ray.inst_id];
    } else if (ray.prim_id >= terrain_triangles) {
      material = triangle_material[ray.prim_id];
    }
    const float dot = n.x() * ray.dir_x + n.y() * ray.dir_y + n.z() * ray.dir_z;
    return {std::abs(dot), n.squaredNorm(), material};
  }
};

// The Embree device every scene is traced on: one thread, and kernels no wider than AVX2.
// Embree picks its kernels by the CPU, and its AVX-512 ones round a hit's distance otherwise
// in the last bits: a range near a quantization step then reads 1 mm apart (on the flagship
// with SLAM, one return in the fourth 3D scan), and the SLAM's runs parted from there. Capped,
// the same build gives the same runs on AVX2 and AVX-512 machines (checked against valgrind,
// which hides AVX-512). It costs: laser 5.65-5.71 against 4.53-5.21 ms per simulated second
// on the flagship here (mission_bench, alternating runs).
inline constexpr const char* kEmbreeDeviceConfig = "threads=1,max_isa=avx2";

class EmbreeScene {
 public:
  EmbreeScene(const World& world, const robot::RobotModel& robot);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Moves the instances to time `t` and the robot to its pose; then re-commits the small
  // top-level scene if it holds any instance (microseconds), never the static one.
  void update(robot::TimeNs t, const Eigen::Isometry3d& T_world_base,
              const std::vector<double>& wheel_angles);
  // Traces rays [begin, end) in place, given in emission order. Thread-safe.
  void trace(std::vector<TracedRay>& rays, std::size_t begin, std::size_t end) const;
  // For a caller that knows the robot's base hits of its rays already: the same without the
  // base (its chassis and round wheels). Thread-safe.
  void trace_except_base(std::vector<TracedRay>& rays, std::size_t begin, std::size_t end) const;
  // Rays given in the base frame, traced against the base alone; normals in that frame.
  void trace_base(std::vector<TracedRay>& rays) const;
  // Makes `ray` a hit on the base at `range`, with its normal in the world frame.
  void set_base_hit(TracedRay& ray, float range, const Eigen::Vector3f& normal,
                    unsigned primitive) const;
  // The robot's pose as of the last update().
  Eigen::Isometry3d T_world_base() const;
  // Unique to this scene among all built in the process (an address may be reused).
  std::uint64_t serial() const;
  HitLookup lookup() const;
  // The whole hit record of a traced ray, for ground truth.
  Hit hit(const TracedRay& ray) const;
  int robot_material() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crossbench::sim::laser
