#pragma once
// A run's outcome against its scenario's `expect:` block.
#include <optional>
#include <string>
#include <vector>

#include "sim/simulator.hpp"
#include "tools/fault_report.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::tools {

struct ExpectationCheck {
  std::string name;
  std::string expected;
  std::string actual;
  bool passed = false;
};

// `result`: success, failure or error; `optimal_path_m`: the true map's optimal path, if
// known; `faults`: what the scenario's faults did; `ate_m`: the localization's ATE (RMSE),
// if it was evaluated; `smoothed_ate_m`: the SLAM's smoothed path's, if there is one. Without
// an expect block: the run must succeed.
std::vector<ExpectationCheck> check_expectations(
    const Expectations& expect, const std::string& result, const sim::RunOutcome& outcome,
    std::optional<double> optimal_path_m = {}, const std::vector<FaultRecord>& faults = {},
    std::optional<double> ate_m = {}, std::optional<double> smoothed_ate_m = {});

bool all_passed(const std::vector<ExpectationCheck>& checks);

}  // namespace crossbench::tools
