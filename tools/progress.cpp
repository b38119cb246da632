#include "tools/progress.hpp"

#include <unistd.h>

#include <algorithm>

namespace crossbench::tools {

Progress::Progress(double total_s, std::FILE* out)
    : total_s_(total_s),
      out_(out),
      terminal_(isatty(fileno(out)) != 0),
      last_draw_(std::chrono::steady_clock::now()) {}

void Progress::update(robot::TimeNs now) {
  const double sim_s = robot::to_seconds(now);
  const double fraction = std::clamp(sim_s / total_s_, 0.0, 1.0);
  if (terminal_) {
    const auto t = std::chrono::steady_clock::now();
    if (t - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = t;
    draw(fraction, sim_s);
  } else {
    const int decile = static_cast<int>(fraction * 10.0);
    if (decile == last_decile_) return;
    last_decile_ = decile;
    std::fprintf(out_, "progress: %3d%% (sim %.1f of %.1f s)\n", decile * 10, sim_s, total_s_);
  }
}

void Progress::draw(double fraction, double sim_s) {
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(fraction * kWidth);
  std::fprintf(out_, "\r[");
  for (int i = 0; i < kWidth; ++i) std::fputc(i < filled ? '#' : ' ', out_);
  std::fprintf(out_, "] %3d%%  sim %.1f / %.1f s", static_cast<int>(fraction * 100.0), sim_s,
               total_s_);
  std::fflush(out_);
}

void Progress::finish(robot::TimeNs now) {
  if (terminal_) {
    draw(std::clamp(robot::to_seconds(now) / total_s_, 0.0, 1.0), robot::to_seconds(now));
    std::fputc('\n', out_);
  }
}

}  // namespace crossbench::tools
