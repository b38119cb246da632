#pragma once
// Reads triangle meshes (STL, OBJ, COLLADA and whatever else Assimp knows) from files.
#include <filesystem>

#include "robot/triangle_mesh.hpp"

namespace crossbench::robot {

// Loads all triangles of the file, node transforms applied, each vertex scaled per axis.
// COLLADA's up axis is ignored, as ROS tools do, so meshes keep the URDF's Z-up frame.
// Throws InputError naming the file when it is missing, unreadable or holds no triangles.
TriangleMesh load_mesh_file(const std::filesystem::path& file,
                            const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace crossbench::robot
