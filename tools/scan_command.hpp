#pragma once
// `crossbench scan`: one full 3D scan of every scanner of a scenario from the start pose,
// written as point clouds beside the true hits: for authoring worlds and looking at sensors.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace crossbench::tools {

struct ScanOptions {
  std::filesystem::path scenario;
  std::optional<std::filesystem::path> out;  // default runs/<scenario>-scan/
  std::vector<std::string> overrides;
};

// Exit code 0, or 2 for bad input.
int scan_command(const ScanOptions& options);

}  // namespace crossbench::tools
