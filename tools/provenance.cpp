#include "tools/provenance.hpp"

#include <fstream>

#include "tools/build_info.hpp"

namespace crossbench::tools {

Provenance provenance() {
  Provenance p;
  p.version = kBuildVersion;
  p.commit = kBuildCommit;
  p.build_type = kBuildType;
  p.compiler = kBuildCompiler;
  p.flags = kBuildFlags;
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      p.cpu = colon == std::string::npos ? line : line.substr(colon + 2);
      break;
    }
  }
  if (p.cpu.empty()) p.cpu = "unknown";
  return p;
}

}  // namespace crossbench::tools
