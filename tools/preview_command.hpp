#pragma once
// `crossbench preview`: a top-down picture of a scenario's world before it is run: terrain
// hill-shaded and coloured by height, objects in their materials' colours (moving ones at
// their start, with their paths), where one scan of each scanner lands from the start pose,
// the start with its heading, the waypoints and the goal. North is up, one pixel is
// 1 / px_per_m metres, the image covers the terrain exactly.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace crossbench::tools {

struct PreviewOptions {
  std::filesystem::path scenario;
  std::filesystem::path out;  // PNG
  std::vector<std::string> overrides;
  std::optional<double> px_per_m;  // default: the longer side about 1000 pixels
};

// Colours a test or a reader can look for.
struct PreviewColours {
  static constexpr unsigned char kGoal[3] = {255, 0, 255};
  static constexpr unsigned char kWaypoint[3] = {255, 150, 0};
  static constexpr unsigned char kStart[3] = {255, 255, 255};
};

// Exit code 0, 2 for bad input.
int preview_command(const PreviewOptions& options);

}  // namespace crossbench::tools
