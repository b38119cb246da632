#include "sim/random_stream.hpp"

#include <cmath>
#include <cstdlib>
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

// The 128 layers of equal area that cover the standard normal density (unnormalized,
// exp(-x^2/2)): layer i spans |x| < w[i] * 2^31, and k[i] bounds the part of it wholly
// under the curve. Marsaglia and Tsang's construction, in double precision.
struct Ziggurat {
  static constexpr double kR = 3.442619855899;  // where the base layer's tail begins
  static constexpr double kArea = 9.91256303526217e-3;
  std::uint32_t k[128];
  double w[128], f[128];
  Ziggurat() {
    constexpr double m = 2147483648.0;  // 2^31
    double d = kR, t = kR;
    const double q = kArea / std::exp(-0.5 * d * d);
    k[0] = static_cast<std::uint32_t>(d / q * m);
    k[1] = 0;
    w[0] = q / m;
    w[127] = d / m;
    f[0] = 1.0;
    f[127] = std::exp(-0.5 * d * d);
    for (int i = 126; i >= 1; --i) {
      d = std::sqrt(-2.0 * std::log(kArea / d + std::exp(-0.5 * d * d)));
      k[i + 1] = static_cast<std::uint32_t>(d / t * m);
      t = d;
      f[i] = std::exp(-0.5 * d * d);
      w[i] = d / m;
    }
  }
};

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

double RandomStream::gaussian_ziggurat(std::uint64_t index) const {
  static const Ziggurat table;
  // Low 32 bits: the signed value; bits 32-38: the layer.
  std::uint64_t b = bits(index);
  for (std::uint64_t attempt = 1;; ++attempt) {
    const auto value = static_cast<std::int32_t>(static_cast<std::uint32_t>(b));
    const int layer = static_cast<int>((b >> 32) & 127u);
    const double x = value * table.w[layer];
    // Inside the rectangle that lies wholly under the curve: accept at once.
    if (static_cast<std::uint32_t>(std::abs(static_cast<std::int64_t>(value))) < table.k[layer])
      return x;
    // The rare cases draw further numbers from the same index's own sub-sequence, so the
    // result stays a pure function of (seed, stream, index).
    const std::uint64_t more = mix(b ^ mix(attempt));
    if (layer == 0) {
      // The tail beyond r, by Marsaglia's exponential method: its own loop, so that the
      // tail keeps its whole probability.
      for (std::uint64_t draw = more;; draw = mix(draw ^ 0x2545F4914F6CDD1Dull)) {
        const std::uint64_t extra = mix(draw);
        const double tx =
            -std::log(1.0 - static_cast<double>(draw >> 11) * 0x1.0p-53) / Ziggurat::kR;
        const double ty = -std::log(1.0 - static_cast<double>(extra >> 11) * 0x1.0p-53);
        if (ty + ty >= tx * tx) return value > 0 ? Ziggurat::kR + tx : -Ziggurat::kR - tx;
      }
    }
    const double u1 = static_cast<double>(more >> 11) * 0x1.0p-53;
    if (table.f[layer] + u1 * (table.f[layer - 1] - table.f[layer]) < std::exp(-0.5 * x * x)) {
      return x;  // in the wedge between the rectangle and the curve
    }
    b = mix(more ^ 0x5DEECE66Dull);
  }
}

RandomStream RandomStream::child(std::uint64_t key) const {
  return RandomStream(mix(key_ + mix(key)));
}

}  // namespace crossbench::sim
