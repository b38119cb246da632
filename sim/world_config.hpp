#pragma once
// What the world is made of, as plain data filled in by tools/ from a scenario.
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/terrain_config.hpp"

namespace crossbench::sim {

struct Material {
  std::string name = "default";
  double friction = 0.8;             // Coulomb coefficient against a rubber wheel
  double rolling_resistance = 0.02;  // dimensionless rolling-resistance coefficient
  double reflectivity = 0.5;         // 0..1, for the laser
  double critical_incidence = 1.4;   // [rad]: beyond this incidence angle no echo returns
  // Glittering surfaces (metal, wet stone) mirror the beam away: an echo only near normal
  // incidence, within `specular_cone`.
  bool specular = false;
  double specular_cone = 0.1;  // [rad]
};

struct ObjectConfig {
  enum class Kind { kBox, kCylinder, kMesh };
  std::string name;
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Ones();  // full extents [m]
  double radius_m = 0.5;                               // cylinder, upright along z
  double length_m = 1.0;
  std::filesystem::path mesh_file;
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();

  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // Without a z the object rests on the terrain: its lowest point at the ground height.
  std::optional<double> z;
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // roll, pitch, yaw [rad]
  std::string material = "default";

  // Scripted motion: a kinematic body following these planar waypoints on the ground,
  // starting at the first one, heading along its current leg.
  std::vector<Eigen::Vector2d> path;
  double speed_mps = 1.0;
  bool loop = true;  // back to the first waypoint and around again; else stop at the last
};

struct WorldConfig {
  TerrainConfig terrain;
  std::vector<Material> materials{Material{}};
  std::vector<ObjectConfig> objects;
};

}  // namespace crossbench::sim
