#pragma once
// The static model of a world (MuJoCo's "model"): terrain, objects and materials as the
// triangles that physics collides with and the laser will cast rays against.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "robot/time.hpp"
#include "robot/triangle_mesh.hpp"
#include "sim/heightfield.hpp"
#include "sim/world_config.hpp"

namespace crossbench::sim {

// An object that moves along a scripted path (kinematic: it pushes, it is not pushed).
struct MovingObject {
  int object = -1;               // index into WorldConfig::objects
  int material = 0;              // index into World::materials
  robot::TriangleMesh mesh;      // in the object frame
  double ground_offset_m = 0.0;  // object-frame z of the ground contact, negated
  std::vector<Eigen::Vector2d> path;
  double speed_mps = 1.0;
  bool loop = true;
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();

  Eigen::Isometry3d T_world_object(robot::TimeNs t, const Heightfield& terrain) const;
};

class World {
 public:
  // Throws InputError for unknown materials and unreadable meshes.
  static World build(const WorldConfig& config, std::uint64_t seed);

  const Heightfield& terrain() const { return terrain_; }
  // Terrain and static objects in the world frame; terrain triangles come first.
  const robot::TriangleMesh& static_mesh() const { return static_mesh_; }
  std::size_t terrain_triangle_count() const { return terrain_triangles_; }
  // Per static triangle: material index, and the object index (-1 for terrain).
  const std::vector<std::uint16_t>& triangle_material() const { return triangle_material_; }
  const std::vector<std::int32_t>& triangle_object() const { return triangle_object_; }
  const std::vector<MovingObject>& moving_objects() const { return moving_; }
  const std::vector<Material>& materials() const { return materials_; }
  const WorldConfig& config() const { return config_; }

 private:
  WorldConfig config_;
  Heightfield terrain_;
  robot::TriangleMesh static_mesh_;
  std::size_t terrain_triangles_ = 0;
  std::vector<std::uint16_t> triangle_material_;
  std::vector<std::int32_t> triangle_object_;
  std::vector<MovingObject> moving_;
  std::vector<Material> materials_;
};

// Triangles of the primitive shapes, centred on their origin.
robot::TriangleMesh box_mesh(const Eigen::Vector3d& size);
robot::TriangleMesh cylinder_mesh(double radius, double length, int segments = 24);

}  // namespace crossbench::sim
