#pragma once
// Where a result came from: the build and the machine. Determinism holds for one build
// (compiler flags change floating-point results), so every summary says which build.
#include <string>

namespace crossbench::tools {

struct Provenance {
  std::string version;  // project version
  std::string commit;   // git describe at configure time
  std::string build_type;
  std::string compiler;
  std::string flags;
  std::string cpu;  // model name from /proc/cpuinfo
};

Provenance provenance();

}  // namespace crossbench::tools
