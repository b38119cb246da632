#pragma once
// A string as one single-quoted POSIX shell word, for the commands that run crossbench runs
// as child processes.
#include <string>

namespace crossbench::tools {

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace crossbench::tools
