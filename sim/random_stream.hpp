#pragma once
// Counter-based random numbers: a value is a pure function of (seed, stream, index), so one
// stream's numbers never depend on how many another stream drew, or on thread scheduling.
#include <cstdint>
#include <string_view>

namespace crossbench::sim {
namespace detail {

// SplitMix64's finalizer: a bijective mix with full avalanche, good enough for simulation
// noise and far cheaper than a cryptographic hash.
constexpr std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The ziggurat's 128 layers (random_stream.cpp); filled during static initialization, so
// not for use by other static initializers.
struct ZigguratLayers {
  std::uint32_t k[128];  // |value| below k[i]: inside layer i's rectangle under the curve
  double w[128];         // value to x in layer i
  double f[128];         // the density at the layer's edge
};
extern const ZigguratLayers kZigguratLayers;

}  // namespace detail

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, std::string_view name);

  std::uint64_t bits(std::uint64_t index) const { return detail::mix(key_ ^ detail::mix(index)); }
  // In [0, 1): the top 53 bits. Inline, as a laser draws it at every depth jump.
  double uniform(std::uint64_t index) const {
    return static_cast<double>(bits(index) >> 11) * 0x1.0p-53;
  }
  double uniform(std::uint64_t index, double lo, double hi) const {
    return lo + (hi - lo) * uniform(index);
  }
  double gaussian(std::uint64_t index) const;  // standard normal
  // A standard normal by the ziggurat method (Marsaglia and Tsang 2000, 128 layers, with
  // the layer and the value from separate bits as Doornik 2005 advises): one hash, a table
  // lookup and a compare in 98.8 % of draws, where Box-Muller needs a log, a square root and
  // a sine. For hot loops (a laser's range noise). A different stream from gaussian().
  // The common case inline (a laser calls this once per pulse).
  double gaussian_ziggurat(std::uint64_t index) const {
    const std::uint64_t b = bits(index);
    const auto value = static_cast<std::int32_t>(static_cast<std::uint32_t>(b));
    const auto layer = static_cast<unsigned>((b >> 32) & 127u);
    const auto magnitude = static_cast<std::uint32_t>(value < 0 ? -static_cast<std::int64_t>(value)
                                                                : static_cast<std::int64_t>(value));
    if (magnitude < detail::kZigguratLayers.k[layer])
      return value * detail::kZigguratLayers.w[layer];
    return ziggurat_edge(b);
  }
  // A sub-stream, e.g. one per object or per lattice point.
  RandomStream child(std::uint64_t key) const;

 private:
  explicit RandomStream(std::uint64_t key) : key_(key) {}
  // The 1.2 % of ziggurat draws outside the rectangles: the wedges and the tail.
  static double ziggurat_edge(std::uint64_t b);
  std::uint64_t key_;
};

}  // namespace crossbench::sim
