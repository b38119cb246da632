#include "tools/expectations.hpp"

#include <cstdio>

namespace crossbench::tools {

std::vector<ExpectationCheck> check_expectations(
    const Expectations& expect, const std::string& result, const sim::RunOutcome& outcome,
    std::optional<double> optimal_path_m, const std::vector<FaultRecord>& faults,
    std::optional<double> ate_m, std::optional<double> smoothed_ate_m) {
  std::vector<ExpectationCheck> checks;
  const std::string reason = sim::to_string(outcome.reason);
  const auto add = [&](std::string name, std::string expected, std::string actual, bool passed) {
    checks.push_back({std::move(name), std::move(expected), std::move(actual), passed});
  };
  const std::string want_result = expect.result.value_or(expect.given ? "" : "success");
  if (!want_result.empty()) add("result", want_result, result, result == want_result);
  if (expect.reason) add("reason", *expect.reason, reason, reason == *expect.reason);
  if (expect.max_time_s) {
    const double t = robot::to_seconds(outcome.sim_time);
    char want[32], got[32];
    std::snprintf(want, sizeof want, "<= %.1f s", *expect.max_time_s);
    std::snprintf(got, sizeof got, "%.1f s", t);
    add("max_time_s", want, got, t <= *expect.max_time_s);
  }
  if (expect.max_path_ratio) {
    char want[32], got[64];
    std::snprintf(want, sizeof want, "<= %.2f", *expect.max_path_ratio);
    if (optimal_path_m && *optimal_path_m > 0.0) {
      const double ratio = outcome.metrics.distance_m / *optimal_path_m;
      std::snprintf(got, sizeof got, "%.2f (%.1f m / %.1f m)", ratio, outcome.metrics.distance_m,
                    *optimal_path_m);
      add("max_path_ratio", want, got, ratio <= *expect.max_path_ratio);
    } else {
      add("max_path_ratio", want, "no optimal path on the true map", false);
    }
  }
  if (expect.max_detection_latency_s) {
    char want[32];
    std::snprintf(want, sizeof want, "<= %.2f s", *expect.max_detection_latency_s);
    for (std::size_t i = 0; i < faults.size(); ++i) {
      const auto& f = faults[i];
      // Not due before the run ended, or a dead-reckoning fault, which nothing watches yet.
      if (f.episodes_s.empty() || !f.scanner) continue;
      char got[48] = "not detected";
      if (f.detection_latency_s) std::snprintf(got, sizeof got, "%.2f s", *f.detection_latency_s);
      add("max_detection_latency_s[" + std::to_string(i) + "] (" + f.type + ")", want, got,
          f.detection_latency_s && *f.detection_latency_s <= *expect.max_detection_latency_s);
    }
  }
  const auto ate_check = [&](const char* name, double bound, std::optional<double> ate,
                             const char* missing) {
    char want[32], got[32] = "";
    std::snprintf(want, sizeof want, "<= %.3g m", bound);
    if (ate) std::snprintf(got, sizeof got, "%.3g m", *ate);
    add(name, want, ate ? got : missing, ate && *ate <= bound);
  };
  if (expect.max_ate_m) ate_check("max_ate_m", *expect.max_ate_m, ate_m, "no trajectory evaluated");
  if (expect.max_smoothed_ate_m)
    ate_check("max_smoothed_ate_m", *expect.max_smoothed_ate_m, smoothed_ate_m,
              "no smoothed path (not localized by SLAM)");
  if (expect.no_collision) {
    const bool collided =
        outcome.reason == sim::EndReason::kCollision || outcome.collided_object >= 0;
    add("no_collision", "none",
        collided ? "object " + std::to_string(outcome.collided_object) : "none", !collided);
  }
  if (expect.no_tip_over) {
    const bool tipped = outcome.reason == sim::EndReason::kTipOver;
    add("no_tip_over", "none", tipped ? "tipped over" : "none", !tipped);
  }
  return checks;
}

bool all_passed(const std::vector<ExpectationCheck>& checks) {
  for (const auto& c : checks) {
    if (!c.passed) return false;
  }
  return true;
}

}  // namespace crossbench::tools
