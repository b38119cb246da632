#include "sim/random_stream.hpp"

#include <cmath>
#include <numbers>

namespace crossbench::sim {
namespace {

// SplitMix64's finalizer: a bijective mix with full avalanche, good enough for simulation
// noise and far cheaper than a cryptographic hash.
constexpr std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// FNV-1a, so stream names map to stable keys across builds and platforms.
constexpr std::uint64_t hash_name(std::string_view name) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

}  // namespace

RandomStream::RandomStream(std::uint64_t seed, std::string_view name)
    : key_(mix(mix(seed) ^ hash_name(name))) {}

std::uint64_t RandomStream::bits(std::uint64_t index) const { return mix(key_ ^ mix(index)); }

double RandomStream::uniform(std::uint64_t index) const {
  return static_cast<double>(bits(index) >> 11) * 0x1.0p-53;
}

double RandomStream::gaussian(std::uint64_t index) const {
  // Box-Muller on two uniforms drawn from the even and odd counters of a doubled index.
  const double u1 = 1.0 - uniform(2 * index);  // in (0, 1]: log stays finite
  const double u2 = uniform(2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void RandomStream::gaussian_pair(std::uint64_t pair, double out[2]) const {
  const double u1 = 1.0 - uniform(2 * pair);
  const double u2 = uniform(2 * pair + 1);
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  out[0] = r * std::cos(a);
  out[1] = r * std::sin(a);
}

RandomStream RandomStream::child(std::uint64_t key) const {
  return RandomStream(mix(key_ + mix(key)));
}

}  // namespace crossbench::sim
