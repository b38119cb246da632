#pragma once
// A run's outcome against its scenario's `expect:` block.
#include <string>
#include <vector>

#include "sim/simulator.hpp"
#include "tools/scenario/scenario.hpp"

namespace crossbench::tools {

struct ExpectationCheck {
  std::string name;
  std::string expected;
  std::string actual;
  bool passed = false;
};

// `result`: success, failure or error. Without an expect block: the run must succeed.
std::vector<ExpectationCheck> check_expectations(const Expectations& expect,
                                                 const std::string& result,
                                                 const sim::RunOutcome& outcome);

bool all_passed(const std::vector<ExpectationCheck>& checks);

}  // namespace crossbench::tools
