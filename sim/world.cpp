#include "sim/world.hpp"

#include <cmath>
#include <numbers>

#include "robot/input_error.hpp"
#include "robot/mesh_file.hpp"
#include "sim/terrain_builder.hpp"

namespace crossbench::sim {
namespace {

using robot::InputError;
using robot::InputProblem;
using robot::TriangleMesh;

Eigen::Matrix3d rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

int material_index(const std::vector<Material>& materials, const std::string& name,
                   const std::string& key) {
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<int>(i);
  }
  throw InputError(InputProblem{"", 0, 0, key, "unknown material '" + name + "'"});
}

TriangleMesh object_mesh(const ObjectConfig& o) {
  switch (o.kind) {
    case ObjectConfig::Kind::kBox:
      return box_mesh(o.box_size);
    case ObjectConfig::Kind::kCylinder:
      return cylinder_mesh(o.radius_m, o.length_m);
    case ObjectConfig::Kind::kMesh:
      return robot::load_mesh_file(o.mesh_file, o.mesh_scale);
  }
  return {};
}

// Lowest z of the mesh once rotated: the object rests on the ground at that point.
double lowest_z(const TriangleMesh& mesh, const Eigen::Matrix3d& R) {
  double z = 1e300;
  for (const auto& v : mesh.vertices) z = std::min(z, (R * v.cast<double>()).z());
  return z;
}

}  // namespace

TriangleMesh box_mesh(const Eigen::Vector3d& size) {
  TriangleMesh mesh;
  const Eigen::Vector3f h = (size / 2.0).cast<float>();
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(),
                               i & 4 ? h.z() : -h.z());
  }
  // Two outward-facing triangles per face; vertex bit 0 = +x, bit 1 = +y, bit 2 = +z.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh.triangles.emplace_back(f[0], f[1], f[2]);
    mesh.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return mesh;
}

TriangleMesh cylinder_mesh(double radius, double length, int segments) {
  TriangleMesh mesh;
  const float hz = static_cast<float>(length / 2.0);
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    const float x = static_cast<float>(radius * std::cos(a)),
                y = static_cast<float>(radius * std::sin(a));
    mesh.vertices.emplace_back(x, y, -hz);
    mesh.vertices.emplace_back(x, y, hz);
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.f, 0.f, -hz);
  mesh.vertices.emplace_back(0.f, 0.f, hz);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    mesh.triangles.emplace_back(2 * i, 2 * j, 2 * j + 1);
    mesh.triangles.emplace_back(2 * i, 2 * j + 1, 2 * i + 1);
    mesh.triangles.emplace_back(bottom, 2 * j, 2 * i);
    mesh.triangles.emplace_back(bottom + 1, 2 * i + 1, 2 * j + 1);
  }
  return mesh;
}

Eigen::Isometry3d MovingObject::T_world_object(robot::TimeNs t, const Heightfield& terrain) const {
  Eigen::Vector2d p = path.front();
  double heading = 0.0;
  if (path.size() >= 2) {
    std::vector<Eigen::Vector2d> legs(path);
    if (loop) legs.push_back(path.front());
    double total = 0.0;
    for (std::size_t i = 0; i + 1 < legs.size(); ++i) total += (legs[i + 1] - legs[i]).norm();
    double s = speed_mps * robot::to_seconds(t);
    if (loop && total > 0.0) s = std::fmod(s, total);
    p = legs.back();
    heading = std::atan2(legs.back().y() - legs[legs.size() - 2].y(),
                         legs.back().x() - legs[legs.size() - 2].x());
    for (std::size_t i = 0; i + 1 < legs.size(); ++i) {
      const Eigen::Vector2d d = legs[i + 1] - legs[i];
      const double len = d.norm();
      if (s <= len && len > 0.0) {
        p = legs[i] + d * (s / len);
        heading = std::atan2(d.y(), d.x());
        break;
      }
      s -= len;
    }
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation(Eigen::Vector3d(rpy.x(), rpy.y(), rpy.z() + heading));
  T.translation() = Eigen::Vector3d(p.x(), p.y(), terrain.height(p.x(), p.y()) + ground_offset_m);
  return T;
}

World World::build(const WorldConfig& config, std::uint64_t seed) {
  World world;
  world.config_ = config;
  world.materials_ = config.materials;
  world.terrain_ = build_heightfield(config.terrain, seed);
  world.static_mesh_ = world.terrain_.to_mesh();
  world.terrain_triangles_ = world.static_mesh_.triangles.size();
  const int terrain_material =
      material_index(world.materials_, config.terrain.material, "terrain.material");
  world.triangle_material_.assign(world.terrain_triangles_,
                                  static_cast<std::uint16_t>(terrain_material));
  world.triangle_object_.assign(world.terrain_triangles_, -1);

  for (std::size_t i = 0; i < config.objects.size(); ++i) {
    const ObjectConfig& o = config.objects[i];
    const std::string key = "objects[" + std::to_string(i) + "]";
    const int material = material_index(world.materials_, o.material, key + ".material");
    TriangleMesh mesh = object_mesh(o);
    if (!o.path.empty()) {
      MovingObject moving;
      moving.object = static_cast<int>(i);
      moving.material = material;
      moving.ground_offset_m = o.z ? *o.z : -lowest_z(mesh, rotation(o.rpy));
      moving.mesh = std::move(mesh);
      moving.path = o.path;
      moving.speed_mps = o.speed_mps;
      moving.loop = o.loop;
      moving.rpy = o.rpy;
      world.moving_.push_back(std::move(moving));
      continue;
    }
    Eigen::Isometry3d T_world_object = Eigen::Isometry3d::Identity();
    T_world_object.linear() = rotation(o.rpy);
    const double ground = world.terrain_.height(o.position.x(), o.position.y());
    T_world_object.translation() =
        Eigen::Vector3d(o.position.x(), o.position.y(),
                        o.z ? *o.z : ground - lowest_z(mesh, T_world_object.linear()));
    const std::size_t before = world.static_mesh_.triangles.size();
    world.static_mesh_.append(mesh, T_world_object);
    const std::size_t added = world.static_mesh_.triangles.size() - before;
    world.triangle_material_.insert(world.triangle_material_.end(), added,
                                    static_cast<std::uint16_t>(material));
    world.triangle_object_.insert(world.triangle_object_.end(), added,
                                  static_cast<std::int32_t>(i));
  }
  return world;
}

}  // namespace crossbench::sim
