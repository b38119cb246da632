// The flagship mission's real-time factor with the full stack (scanner, maps, navigator), side
// by side in the same run with two baselines on the same world: the straight-at-the-goal
// driver with the maps built beside it (no planning), and with no scanner (physics alone).
// Each iteration is one whole `crossbench run`; its summary.json gives the compute per
// simulated second of every component, printed after the table against the budgets (the
// median of the runs, with their range).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "tools/bench/bench_main.hpp"
#include "tools/run_command.hpp"

namespace {

namespace fs = std::filesystem;

const char* const kVariants[] = {"navigator", "go_to_goal+maps", "go_to_goal, no scanner"};

std::vector<std::string> overrides(int variant) {
  if (variant == 1) return {"autonomy=go_to_goal"};
  if (variant == 2) return {"autonomy=go_to_goal", "sensors=[]"};
  return {};
}

std::map<int, std::vector<nlohmann::json>> g_summaries;  // every run's summary, per variant

void BM_Mission(benchmark::State& state) {
  const int variant = static_cast<int>(state.range(0));
  const fs::path out =
      fs::temp_directory_path() / ("crossbench_mission_bench_" + std::to_string(variant));
  double sim_s = 0.0, loop_s = 0.0;
  for (auto _ : state) {
    crossbench::tools::RunOptions options;
    options.scenario = fs::path(CROSSBENCH_SOURCE_DIR) / "worlds" / "default.yaml";
    options.out = out;
    options.quiet = true;
    options.overrides = overrides(variant);
    benchmark::DoNotOptimize(crossbench::tools::run_command(options));
    std::ifstream in(out / "summary.json");
    const nlohmann::json& summary = g_summaries[variant].emplace_back(nlohmann::json::parse(in));
    sim_s += summary["sim_time_s"].get<double>();
    loop_s += summary["wall_time_s"].get<double>();
  }
  // Whole runs (world building, pictures, metrics and all), and the simulation loop alone.
  state.counters["sim_s_per_s"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["loop_rtf"] = loop_s > 0 ? sim_s / loop_s : 0.0;
  state.SetLabel(kVariants[variant]);
}

// Five runs each: this VM's speed drifts by tens of percent from second to second, so the
// budget table gives the median run's figure and the range.
constexpr int kRuns = 5;
BENCHMARK(BM_Mission)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(kRuns);

class BudgetReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      const auto it = r.counters.find("sim_s_per_s"), loop = r.counters.find("loop_rtf");
      if (it != r.counters.end()) rtf_[r.benchmark_name()] = it->second.value;
      if (loop != r.counters.end()) loop_[r.benchmark_name()] = loop->second.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\nworlds/default.yaml, one thread; real-time factor of the simulation loop (of the "
        "whole run with world building, pictures and metrics):\n");
    for (int v = 0; v < 3; ++v) {
      const std::string name =
          "BM_Mission/" + std::to_string(v) + "/iterations:" + std::to_string(kRuns);
      std::printf("  %-24s %6.1fx (%5.1fx)\n", kVariants[v], loop_[name], rtf_[name]);
    }
    if (!g_summaries.count(0)) return;
    // The budget: 50 ms per simulated second in all (20x real time).
    const std::pair<const char*, double> budget[] = {{"physics", 15}, {"laser", 3},
                                                     {"maps", 10},    {"localization", 15},
                                                     {"planning", 5}, {"control", 5}};
    std::printf(
        "full stack, ms of compute per simulated second, median of %zu runs [min, max] "
        "(budget):\n",
        g_summaries[0].size());
    for (const auto& [key, limit] : budget) {
      std::vector<double> ms;
      for (const auto& summary : g_summaries[0]) {
        const auto& c = summary["compute_ms_per_sim_s"];
        ms.push_back(c.contains(key) ? c[key].get<double>() : 0.0);
      }
      std::sort(ms.begin(), ms.end());
      const double median = ms[ms.size() / 2];
      std::printf("  %-13s %6.2f [%5.2f, %5.2f] (%4.1f)%s\n", key, median, ms.front(), ms.back(),
                  limit, median > limit ? "  over" : "");
    }
  }

 private:
  std::map<std::string, double> rtf_, loop_;
};

}  // namespace

int main(int argc, char** argv) {
  BudgetReporter reporter;
  return crossbench::bench::run_benchmarks(argc, argv, reporter);
}
