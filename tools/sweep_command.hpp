#pragma once
// `crossbench sweep`: one scenario over a grid of one parameter's values and several seeds,
// each a `crossbench run` process, N at a time; the robustness envelope as a CSV and a PNG
// plot of the success rate against the parameter.
#include <filesystem>
#include <string>
#include <vector>

namespace crossbench::tools {

struct SweepOptions {
  std::filesystem::path binary;  // this crossbench
  std::filesystem::path scenario;
  std::string param;                   // "PATH=START:STOP:STEP", PATH as for --set
  std::vector<std::string> overrides;  // --set PATH=VALUE for every run, before --param
  int seeds = 1;                       // seeds 1..seeds
  int jobs = 1;
  std::filesystem::path out = "runs/sweep";
};

// Values START, START + STEP, ... up to STOP (inclusive, to rounding). Throws
// std::invalid_argument for a malformed range.
std::vector<double> sweep_values(const std::string& range);

// Exit 0 when every run ran (whatever its result), 2 for bad input.
int sweep_command(const SweepOptions& options);

}  // namespace crossbench::tools
