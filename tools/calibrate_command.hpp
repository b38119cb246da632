#pragma once
// `crossbench calibrate`: estimates a rotating scanner's mount-angle characteristic from what
// the scanner delivers while the rover stands still at the scenario's start (the simulator
// applies any angle_characteristic fault; the estimate never sees it), and writes it as YAML
// that a scenario's sensor names with `calibration: FILE`, so that the autonomy corrects the
// encoder angles.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace crossbench::tools {

struct CalibrateOptions {
  std::filesystem::path scenario;
  std::filesystem::path out;          // the calibration YAML
  std::optional<std::string> sensor;  // default: the first rotating scanner
  double turns = 2.0;                 // mount turns of data
  std::vector<std::string> overrides;
};

// Exit code 0, 1 when the scene gives too little to estimate from, 2 for bad input.
int calibrate_command(const CalibrateOptions& options);

}  // namespace crossbench::tools
