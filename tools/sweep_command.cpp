#include "tools/sweep_command.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "sim/png_image.hpp"
#include "tools/shell_quote.hpp"

namespace crossbench::tools {

namespace {

namespace fs = std::filesystem;

double parse_number(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw std::invalid_argument(what + " '" + text + "' is not a number");
  return v;
}

struct Run {
  double value = 0.0;
  int seed = 1;
  std::string dir;
  std::string result = "error", reason = "no summary.json";
  double sim_s = 0.0;
};

// The success rate over values as a plot: x the parameter, y the rate from 0 to 1, grid
// lines at every value and every tenth of the rate, the rate as a line with a dot per value.
void write_plot(const fs::path& file, const std::vector<double>& values,
                const std::vector<double>& rates) {
  const int w = 640, h = 400, left = 40, right = 20, top = 20, bottom = 40;
  sim::RgbImage image(w, h, 255);
  const double lo = values.front(), hi = values.back() > lo ? values.back() : lo + 1.0;
  const auto px = [&](double v) {
    return left + static_cast<int>(std::lround((v - lo) / (hi - lo) * (w - left - right)));
  };
  const auto py = [&](double r) {
    return top + static_cast<int>(std::lround((1.0 - r) * (h - top - bottom)));
  };
  for (int k = 0; k <= 10; ++k)
    for (int x = left; x <= w - right; ++x) {
      const std::uint8_t c = k % 5 == 0 ? 160 : 220;
      image.set(x, py(k / 10.0), c, c, c);
    }
  for (double v : values)
    for (int y = top; y <= h - bottom; ++y) image.set(px(v), y, 220, 220, 220);
  for (int y = top; y <= h - bottom; ++y) image.set(left, y, 0, 0, 0);
  for (int x = left; x <= w - right; ++x) image.set(x, h - bottom, 0, 0, 0);
  for (std::size_t i = 0; i + 1 < values.size(); ++i) {
    const int x0 = px(values[i]), x1 = px(values[i + 1]);
    const int y0 = py(rates[i]), y1 = py(rates[i + 1]);
    const int n = std::max({std::abs(x1 - x0), std::abs(y1 - y0), 1});
    for (int s = 0; s <= n; ++s)
      for (int t = -1; t <= 1; ++t)
        image.set(x0 + (x1 - x0) * s / n, y0 + (y1 - y0) * s / n + t, 30, 90, 200);
  }
  for (std::size_t i = 0; i < values.size(); ++i)
    for (int dy = -4; dy <= 4; ++dy)
      for (int dx = -4; dx <= 4; ++dx)
        if (dx * dx + dy * dy <= 16) image.set(px(values[i]) + dx, py(rates[i]) + dy, 200, 40, 30);
  sim::write_rgb_png(file, image);
}

}  // namespace

std::vector<double> sweep_values(const std::string& range) {
  const auto a = range.find(':'), b = range.find(':', a == std::string::npos ? a : a + 1);
  if (a == std::string::npos || b == std::string::npos)
    throw std::invalid_argument("the range needs START:STOP:STEP, not '" + range + "'");
  const double start = parse_number(range.substr(0, a), "START");
  const double stop = parse_number(range.substr(a + 1, b - a - 1), "STOP");
  const double step = parse_number(range.substr(b + 1), "STEP");
  if (!(step > 0.0) || stop < start)
    throw std::invalid_argument("the range needs STEP > 0 and STOP >= START");
  const double count = std::floor((stop - start) / step + 1e-9);
  if (count > 1000) throw std::invalid_argument("more than 1000 values");
  std::vector<double> values;
  for (int k = 0; k <= static_cast<int>(count); ++k) values.push_back(start + k * step);
  return values;
}

int sweep_command(const SweepOptions& options) {
  const auto eq = options.param.find('=');
  if (eq == std::string::npos || eq == 0) {
    std::fprintf(stderr, "crossbench sweep: --param needs PATH=START:STOP:STEP\n");
    return 2;
  }
  const std::string path = options.param.substr(0, eq);
  std::vector<double> values;
  try {
    values = sweep_values(options.param.substr(eq + 1));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "crossbench sweep: --param %s: %s\n", options.param.c_str(), e.what());
    return 2;
  }
  std::error_code ec;
  fs::create_directories(options.out, ec);
  if (ec) {
    std::fprintf(stderr, "crossbench sweep: cannot create %s: %s\n", options.out.c_str(),
                 ec.message().c_str());
    return 2;
  }
  std::vector<Run> runs;
  for (std::size_t i = 0; i < values.size(); ++i)
    for (int seed = 1; seed <= options.seeds; ++seed) {
      Run r;
      r.value = values[i];
      r.seed = seed;
      char dir[48];  // snprintf: GCC 12's -Wrestrict misfires on short string concatenations
      std::snprintf(dir, sizeof dir, "v%zu_s%d", i, seed);
      r.dir = dir;
      runs.push_back(r);
    }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> invalid{false};
  std::mutex print;
  const auto worker = [&] {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      Run& r = runs[i];
      const fs::path dir = options.out / r.dir;
      fs::remove_all(dir, ec);
      char value[64];
      std::snprintf(value, sizeof value, "%.10g", r.value);
      std::string sets;
      for (const auto& o : options.overrides) sets += " --set " + shell_quote(o);
      const std::string command = shell_quote(options.binary.string()) + " run " +
                                  shell_quote(options.scenario.string()) + " --out " +
                                  shell_quote(dir.string()) + sets + " --set " +
                                  shell_quote(path + "=" + value) + " --set " +
                                  shell_quote("seed=" + std::to_string(r.seed)) + " --quiet > " +
                                  shell_quote((options.out / (r.dir + ".log")).string()) + " 2>&1";
      const int status = std::system(command.c_str());
      if (WIFEXITED(status) && WEXITSTATUS(status) == 2) invalid = true;
      std::ifstream in(dir / "summary.json");
      if (in) {
        try {
          const auto s = nlohmann::json::parse(in);
          r.result = s.value("result", "error");
          r.reason = s.value("reason", "");
          r.sim_s = s.value("sim_time_s", 0.0);
        } catch (const std::exception&) {
          r.reason = "unreadable summary.json";
        }
      }
      const std::lock_guard<std::mutex> lock(print);
      std::printf("%s=%-8s seed %-3d %s (%s)\n", path.c_str(), value, r.seed, r.result.c_str(),
                  r.reason.c_str());
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < std::max(1, options.jobs); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  std::ofstream csv(options.out / "sweep.csv");
  csv << "param,value,seed,result,reason,sim_time_s,run\n";
  for (const auto& r : runs)
    csv << path << ',' << r.value << ',' << r.seed << ',' << r.result << ',' << r.reason << ','
        << r.sim_s << ',' << r.dir << '\n';
  std::ofstream rates_csv(options.out / "success_rate.csv");
  rates_csv << "param,value,runs,successes,success_rate\n";
  std::vector<double> rates;
  std::printf("\n%-12s %6s %10s\n", "value", "runs", "success");
  for (double v : values) {
    int n = 0, ok = 0;
    for (const auto& r : runs)
      if (r.value == v) {
        ++n;
        ok += r.result == "success";
      }
    rates.push_back(n ? static_cast<double>(ok) / n : 0.0);
    rates_csv << path << ',' << v << ',' << n << ',' << ok << ',' << rates.back() << '\n';
    std::printf("%-12g %6d %9.0f%%\n", v, n, 100.0 * rates.back());
  }
  write_plot(options.out / "success_rate.png", values, rates);
  std::printf("\nwrote %s, %s and %s\n", (options.out / "sweep.csv").c_str(),
              (options.out / "success_rate.csv").c_str(),
              (options.out / "success_rate.png").c_str());
  if (invalid) {
    std::fprintf(stderr, "crossbench sweep: some runs had invalid input (see their .log)\n");
    return 2;
  }
  return 0;
}

}  // namespace crossbench::tools
