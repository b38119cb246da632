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
  // A standard normal by the ziggurat method (Marsaglia and Tsang 2000, 128 layers, with
  // the layer and the value from separate bits as Doornik 2005 advises): one hash, a table
  // lookup and a compare in 98.8 % of draws, where Box-Muller needs a log, a square root and
  // a sine. For hot loops (a laser's range noise). A different stream from gaussian().
  double gaussian_ziggurat(std::uint64_t index) const;
  // A sub-stream, e.g. one per object or per lattice point.
  RandomStream child(std::uint64_t key) const;

 private:
  explicit RandomStream(std::uint64_t key) : key_(key) {}
  std::uint64_t key_;
};

}  // namespace crossbench::sim
