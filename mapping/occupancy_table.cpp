#include "mapping/occupancy_table.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crossbench::mapping {

OccupancyLevel OccupancyTable::level(double p) {
  const double q = std::round(std::clamp(p, 0.0, 1.0) * (kLevels - 1));
  return static_cast<OccupancyLevel>(q);
}

double OccupancyTable::fuse(double p_old, double p_measurement) {
  const double occ = p_old * p_measurement;
  const double emp = (1.0 - p_old) * (1.0 - p_measurement);
  if (occ + emp <= 0.0) return p_old;  // a certain cell contradicted by a certain measurement
  return occ / (occ + emp);
}

OccupancyTable::OccupancyTable(double p_hit, double p_pass, double p_min, double p_max) {
  if (!(p_hit > 0.5 && p_hit < 1.0)) throw std::invalid_argument("p_hit must be in (0.5, 1)");
  if (!(p_pass > 0.0 && p_pass < 0.5)) throw std::invalid_argument("p_pass must be in (0, 0.5)");
  if (!(p_min > 0.0 && p_min < 0.5 && p_max > 0.5 && p_max < 1.0)) {
    throw std::invalid_argument("occupancy clamps must satisfy 0 < p_min < 0.5 < p_max < 1");
  }
  const auto clamped = [&](double p) { return level(std::clamp(p, p_min, p_max)); };
  for (int q = 0; q < kLevels; ++q) {
    const double p = probability(static_cast<OccupancyLevel>(q));
    hit_[q] = clamped(fuse(p, p_hit));
    pass_[q] = clamped(fuse(p, p_pass));
    for (int m = 0; m < kLevels; ++m) {
      fuse_[q * kLevels + m] = clamped(fuse(p, probability(static_cast<OccupancyLevel>(m))));
      // Formula (1) in odds is odds_new = odds_old * odds_measurement, so the measurement
      // that explains a change has odds_after / odds_before.
      const double after = std::clamp(probability(static_cast<OccupancyLevel>(m)), 1e-6, 1 - 1e-6);
      const double before = std::clamp(p, 1e-6, 1 - 1e-6);
      const double odds = (after / (1 - after)) / (before / (1 - before));
      change_[q * kLevels + m] = level(odds / (1 + odds));
    }
  }
  for (int w = 0; w <= kWeights; ++w) {
    for (int q = 0; q < kLevels; ++q) {
      const double p = probability(static_cast<OccupancyLevel>(q));
      weaken_[w * kLevels + q] = level(0.5 + (p - 0.5) * w / double(kWeights));
    }
  }
}

}  // namespace crossbench::mapping
