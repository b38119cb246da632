#pragma once
// Run progress for people: a bar redrawn in place on a terminal, plain lines otherwise
// (CI logs). Wall time decides only how often it prints, never what the run does.
#include <chrono>
#include <cstdio>

#include "robot/time.hpp"

namespace crossbench::tools {

class Progress {
 public:
  Progress(double total_s, std::FILE* out);
  void update(robot::TimeNs now);
  void finish(robot::TimeNs now);

 private:
  void draw(double fraction, double sim_s);
  double total_s_;
  std::FILE* out_;
  bool terminal_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace crossbench::tools
