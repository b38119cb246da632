#pragma once
// Counter-based random numbers: a value is a pure function of (seed, stream, index), so one
// stream's numbers never depend on how many another stream drew, or on thread scheduling.
#include <cstdint>
#include <string_view>

namespace crossbench::sim {

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::string_view name);

  std::uint64_t bits(std::uint64_t index) const;
  double uniform(std::uint64_t index) const;  // in [0, 1)
  double uniform(std::uint64_t index, double lo, double hi) const {
    return lo + (hi - lo) * uniform(index);
  }
  double gaussian(std::uint64_t index) const;  // standard normal
  // Two standard normals from one Box-Muller draw (its cosine and sine halves): half the
  // cost per number where numbers are used in pairs. A different stream from gaussian().
  void gaussian_pair(std::uint64_t pair, double out[2]) const;
  // A sub-stream, e.g. one per object or per lattice point.
  RandomStream child(std::uint64_t key) const;

 private:
  explicit RandomStream(std::uint64_t key) : key_(key) {}
  std::uint64_t key_;
};

}  // namespace crossbench::sim
