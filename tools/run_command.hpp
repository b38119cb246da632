#pragma once
// `crossbench run`: one closed-loop mission from a scenario file to a run directory.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace crossbench::tools {

struct RunOptions {
  std::filesystem::path scenario;
  std::optional<std::filesystem::path> out;  // default runs/<scenario>-<time>/
  std::optional<std::uint64_t> seed;
  int threads = 1;
  std::vector<std::string> overrides;  // PATH=VALUE
  bool quiet = false;                  // no progress output
};

// Exit code: 0 success, 1 failure (the mission's verdict), 2 error (bad input, interrupted).
int run_command(const RunOptions& options);

}  // namespace crossbench::tools
