#pragma once
// `crossbench suite`: runs scenarios, each in its own `crossbench run` process (several at a
// time), prints a table, writes each run under DIR and a JUnit XML report, and fails if any
// scenario misses its `expect:` block; DIR/index.html links every run's report.html. A run is its
// own process so that runs in parallel share nothing and each is exactly what `crossbench run`
// would give.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace crossbench::tools {

struct SuiteOptions {
  std::filesystem::path binary;  // this crossbench executable
  std::vector<std::filesystem::path> scenarios;
  int jobs = 1;
  std::filesystem::path out = "runs/suite";
  std::optional<std::filesystem::path> junit;
  // PATH=VALUE overrides passed to every run (`crossbench run --set`), e.g.
  // localization.method=slam to run the whole suite with the SLAM.
  std::vector<std::string> overrides;
};

// Exit code: 0 when every scenario met its expectations, 1 otherwise, 2 for bad arguments.
int suite_command(const SuiteOptions& options);

}  // namespace crossbench::tools
