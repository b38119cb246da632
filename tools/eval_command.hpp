#pragma once
// `crossbench eval ate|rpe`: trajectory accuracy of an estimate against ground truth, both
// in TUM format, with the TUM tools' and evo's conventions.
#include <string>
#include <vector>

namespace crossbench::tools {

// args: everything after "eval". Exit code 0, or 2 for bad input or a bad command line.
int eval_command(const std::vector<std::string>& args);

}  // namespace crossbench::tools
