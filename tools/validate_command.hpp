#pragma once
// `crossbench validate`: checks scenario files without running them. Every problem of every
// file is printed (file:line:column: key: what was expected); a file whose keys are all
// valid also has its world built, so that a broken heightmap or mesh is found as well.
#include <filesystem>
#include <string>
#include <vector>

namespace crossbench::tools {

struct ValidateOptions {
  std::vector<std::filesystem::path> files;
  std::vector<std::string> overrides;  // applied to every file
};

// Exit code: 0 when every file is valid, 1 when any is not.
int validate_command(const ValidateOptions& options);

}  // namespace crossbench::tools
