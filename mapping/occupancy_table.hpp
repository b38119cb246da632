#pragma once
// The seed report's Bayesian fusion, formula (1), tabulated as the report did:
//   P_occ_new = P_occ_old * P_occ / (P_occ_old * P_occ + P_emp_old * P_emp),
// with P_emp = 1 - P_occ. A cell holds its probability as one of kLevels quantized levels
// (level 127 is exactly 0.5, "unknown"), so an update is one byte looked up in a table per
// sensor probability: the hot loop neither multiplies nor divides.
#include <array>
#include <cstdint>

namespace crossbench::mapping {

using OccupancyLevel = std::uint8_t;

class OccupancyTable {
 public:
  static constexpr int kLevels = 255;  // odd, so that 0.5 is a level
  static constexpr OccupancyLevel kUnknown = 127;

  static double probability(OccupancyLevel q) { return q / double(kLevels - 1); }
  static OccupancyLevel level(double p);  // nearest level, clamped to [0, 1]
  // Formula (1) itself, for building tables and for tests.
  static double fuse(double p_old, double p_measurement);

  // `p_hit`: the sensor model's P_occ at a beam's endpoint; `p_pass`: its P_occ for the cells
  // the beam passes (the report's free update). Results are clamped to [p_min, p_max] so that
  // a cell never becomes certain and a moved obstacle can still be cleared.
  OccupancyTable(double p_hit, double p_pass, double p_min, double p_max);

  OccupancyLevel hit(OccupancyLevel q) const { return hit_[q]; }
  OccupancyLevel pass(OccupancyLevel q) const { return pass_[q]; }
  // Formula (1) with any measurement level, for projecting into the composite map.
  OccupancyLevel fuse(OccupancyLevel q_old, OccupancyLevel q_measurement) const {
    return fuse_[q_old * kLevels + q_measurement];
  }
  // The measurement level that turns q_before into q_after by formula (1): what a local cell
  // learnt since it was last projected.
  OccupancyLevel change(OccupancyLevel q_before, OccupancyLevel q_after) const {
    return change_[q_before * kLevels + q_after];
  }
  // A measurement weakened towards 0.5 by weight w / kWeights (spreading over pose error).
  static constexpr int kWeights = 16;
  OccupancyLevel weaken(int w, OccupancyLevel q) const { return weaken_[w * kLevels + q]; }

 private:
  std::array<OccupancyLevel, kLevels> hit_{};
  std::array<OccupancyLevel, kLevels> pass_{};
  std::array<OccupancyLevel, kLevels * kLevels> fuse_{};
  std::array<OccupancyLevel, kLevels * kLevels> change_{};
  std::array<OccupancyLevel, (kWeights + 1) * kLevels> weaken_{};
};

}  // namespace crossbench::mapping
