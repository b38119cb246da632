#pragma once
// `crossbench new`: writes a commented starting scenario from a template (flat, planetary,
// lab, rubble) for the user to edit; the templates live in tools/templates/ and are carried by
// the binary.
#include <filesystem>
#include <optional>
#include <string>

namespace crossbench::tools {

struct NewOptions {
  std::string template_name;
  std::optional<std::filesystem::path> out;  // default ./<template>.yaml
  bool force = false;                        // overwrite an existing file
  bool list = false;                         // print the templates instead
};

// Exit code 0, 2 for an unknown template or a file that exists.
int new_command(const NewOptions& options);

}  // namespace crossbench::tools
