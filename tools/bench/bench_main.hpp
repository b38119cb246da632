#pragma once
// The main() of every benchmark program: Google Benchmark with a reporter that adds the
// same-run ratios against the baseline after the table.
#include <benchmark/benchmark.h>

namespace crossbench::bench {

inline int run_benchmarks(int argc, char** argv, benchmark::BenchmarkReporter& reporter) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace crossbench::bench
