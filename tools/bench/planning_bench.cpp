// Planning benchmark: the stages of one navigator plan, on a local elevation map like the
// flagship's (24 m at 5 cm; seen out to 11 m, with gaps between the scan lines, a rolling
// field with rocks), pooled to the 10 cm planning grid: the pooled and filled grid, its
// crossability swept as one rectangle beside the same cells evaluated one by one (the
// baseline), the cost map, grid A* across the window, and the whole plan.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "mapping/crossability.hpp"
#include "navigation/cost_map.hpp"
#include "navigation/grid_astar.hpp"
#include "navigation/planning_grid.hpp"
#include "tools/bench/bench_main.hpp"

namespace crossbench {
namespace {

mapping::HeightGrid local_map() {
  mapping::HeightGrid g(mapping::GridWindow(0.05, 480, Eigen::Vector2d::Zero()));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> rocks;  // x, y, radius
  for (int k = 0; k < 80; ++k)
    rocks.emplace_back(24 * u(rng) - 12, 24 * u(rng) - 12, 0.1 + 0.2 * u(rng));
  for (int j = 0; j < 480; ++j) {
    for (int i = 0; i < 480; ++i) {
      const mapping::CellIndex c = g.window.at(i, j);
      const Eigen::Vector2d p = g.window.centre_of(c);
      double z = 0.15 * std::sin(0.7 * p.x()) * std::cos(0.5 * p.y()) +
                 0.04 * std::sin(3.1 * p.x() + 1.3 * p.y());
      for (const auto& r : rocks) {
        const double d2 = (p - r.head<2>()).squaredNorm() / (r.z() * r.z());
        if (d2 < 1.0) z += 0.5 * r.z() * std::sqrt(1.0 - d2);
      }
      const std::size_t k = g.window.index(c);
      g.height[k] = static_cast<float>(z);
      const bool seen = p.norm() < 11.0 && u(rng) < 0.6;  // gaps between the lines
      g.state[k] = seen ? mapping::HeightState::kKnown : mapping::HeightState::kUnknown;
    }
  }
  return g;
}

struct Fixture {
  mapping::HeightGrid fine = local_map();
  navigation::PlanningGridConfig grid;
  mapping::CrossabilityLimits limits;
  navigation::CostMapConfig cost;
  mapping::HeightGrid planning = navigation::planning_grid(fine, grid);
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

enum Stage { kGrid, kSweep, kCellByCell, kCostMap, kAStar, kWholePlan };

void BM_PlanStage(benchmark::State& state) {
  const Fixture& f = fixture();
  const mapping::GridWindow& w = f.planning.window;
  mapping::CrossabilityMap crossability(w, f.limits);
  crossability.update_all(f.planning);
  const navigation::CostMap cost = navigation::build_cost_map(f.planning, crossability, f.cost);
  const mapping::CellIndex start = w.cell_of(-9.0, -1.0), goal = w.cell_of(9.0, 1.5);
  const mapping::CrossabilityMap::Rules rules(w.resolution(), f.limits);
  for (auto _ : state) {
    switch (state.range(0)) {
      case kGrid:
        benchmark::DoNotOptimize(navigation::planning_grid(f.fine, f.grid));
        break;
      case kSweep:
        crossability.update_all(f.planning);
        benchmark::DoNotOptimize(crossability.at(start, 0));
        break;
      case kCellByCell: {
        std::uint32_t sum = 0;
        for (int j = 0; j < w.cells(); ++j) {
          for (int i = 0; i < w.cells(); ++i) {
            sum += mapping::CrossabilityMap::evaluate(f.planning, w.at(i, j), rules);
          }
        }
        benchmark::DoNotOptimize(sum);
        break;
      }
      case kCostMap:
        benchmark::DoNotOptimize(navigation::build_cost_map(f.planning, crossability, f.cost));
        break;
      case kAStar:
        benchmark::DoNotOptimize(navigation::plan_grid_path(cost, start, goal));
        break;
      case kWholePlan: {
        const mapping::HeightGrid g = navigation::planning_grid(f.fine, f.grid);
        mapping::CrossabilityMap c(g.window, f.limits);
        c.update_all(g);
        benchmark::DoNotOptimize(
            navigation::plan_grid_path(navigation::build_cost_map(g, c, f.cost), start, goal));
        break;
      }
      default:
        break;
    }
  }
  const char* names[] = {"pooled and filled grid",
                         "crossability, swept",
                         "crossability, cell by cell (baseline)",
                         "cost map",
                         "grid A*",
                         "whole plan"};
  state.SetLabel(names[state.range(0)]);
}
BENCHMARK(BM_PlanStage)->DenseRange(kGrid, kWholePlan)->Unit(benchmark::kMillisecond)->MinTime(1.0);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) time_[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto t = [&](int stage) {
      return time_["BM_PlanStage/" + std::to_string(stage) + "/min_time:1.000"];
    };
    const mapping::GridWindow& w = fixture().planning.window;
    std::printf("\nlocal map 24 m at 5 cm, planning grid %d x %d at %.2f m\n", w.cells(), w.cells(),
                w.resolution());
    if (t(kSweep) > 0) {
      std::printf("crossability: swept %.2f ms, cell by cell %.2f ms: %.1fx\n", t(kSweep),
                  t(kCellByCell), t(kCellByCell) / t(kSweep));
    }
    std::printf("one plan: %.2f ms (grid %.2f, crossability %.2f, cost map %.2f, A* %.2f)\n",
                t(kWholePlan), t(kGrid), t(kSweep), t(kCostMap), t(kAStar));
  }

 private:
  std::map<std::string, double> time_;
};

}  // namespace
}  // namespace crossbench

int main(int argc, char** argv) {
  crossbench::RatioReporter reporter;
  return crossbench::bench::run_benchmarks(argc, argv, reporter);
}
