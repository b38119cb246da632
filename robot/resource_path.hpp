#pragma once
// Resolves the resource names that URDF files use for meshes.
#include <filesystem>
#include <optional>
#include <string>

namespace crossbench::robot {

// "package://NAME/rest" (NAME found in ROS_PACKAGE_PATH), "file:///abs", an absolute path or
// a path relative to `base_dir`. nullopt when a package cannot be found.
std::optional<std::filesystem::path> resolve_resource(const std::string& uri,
                                                      const std::filesystem::path& base_dir);

}  // namespace crossbench::robot
