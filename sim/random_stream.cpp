#include "sim/random_stream.hpp"

#include <cmath>
#include <cstdlib>
#include <numbers>

namespace crossbench::sim {
namespace {

using detail::mix;

// FNV-1a, so stream names map to stable keys across builds and platforms.
constexpr std::uint64_t hash_name(std::string_view name) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

constexpr double kZigguratR = 3.442619855899;  // where the base layer's tail begins
constexpr double kZigguratArea = 9.91256303526217e-3;

// The 128 layers of equal area that cover the standard normal density (unnormalized,
// exp(-x^2/2)): layer i spans |x| < w[i] * 2^31, and k[i] bounds the part of it wholly
// under the curve. Marsaglia and Tsang's construction, in double precision.
detail::ZigguratLayers make_ziggurat() {
  detail::ZigguratLayers z{};
  constexpr double m = 2147483648.0;  // 2^31
  double d = kZigguratR, t = kZigguratR;
  const double q = kZigguratArea / std::exp(-0.5 * d * d);
  z.k[0] = static_cast<std::uint32_t>(d / q * m);
  z.k[1] = 0;
  z.w[0] = q / m;
  z.w[127] = d / m;
  z.f[0] = 1.0;
  z.f[127] = std::exp(-0.5 * d * d);
  for (int i = 126; i >= 1; --i) {
    d = std::sqrt(-2.0 * std::log(kZigguratArea / d + std::exp(-0.5 * d * d)));
    z.k[i + 1] = static_cast<std::uint32_t>(d / t * m);
    t = d;
    z.f[i] = std::exp(-0.5 * d * d);
    z.w[i] = d / m;
  }
  return z;
}

}  // namespace

const detail::ZigguratLayers detail::kZigguratLayers = make_ziggurat();

RandomStream::RandomStream(std::uint64_t seed, std::string_view name)
    : key_(mix(mix(seed) ^ hash_name(name))) {}

double RandomStream::gaussian(std::uint64_t index) const {
  // Box-Muller on two uniforms drawn from the even and odd counters of a doubled index.
  const double u1 = 1.0 - uniform(2 * index);  // in (0, 1]: log stays finite
  const double u2 = uniform(2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

double RandomStream::ziggurat_edge(std::uint64_t b) {
  const detail::ZigguratLayers& table = detail::kZigguratLayers;
  // Low 32 bits: the signed value; bits 32-38: the layer (as in gaussian_ziggurat).
  for (std::uint64_t attempt = 1;; ++attempt) {
    const auto value = static_cast<std::int32_t>(static_cast<std::uint32_t>(b));
    const int layer = static_cast<int>((b >> 32) & 127u);
    const double x = value * table.w[layer];
    if (attempt > 1 &&
        static_cast<std::uint32_t>(std::abs(static_cast<std::int64_t>(value))) < table.k[layer])
      return x;  // a redrawn value inside its rectangle
    // Further numbers come from the same index's own sub-sequence, so the result stays a
    // pure function of (seed, stream, index).
    const std::uint64_t more = mix(b ^ mix(attempt));
    if (layer == 0) {
      // The tail beyond r, by Marsaglia's exponential method: its own loop, so that the
      // tail keeps its whole probability.
      for (std::uint64_t draw = more;; draw = mix(draw ^ 0x2545F4914F6CDD1Dull)) {
        const std::uint64_t extra = mix(draw);
        const double tx = -std::log(1.0 - static_cast<double>(draw >> 11) * 0x1.0p-53) / kZigguratR;
        const double ty = -std::log(1.0 - static_cast<double>(extra >> 11) * 0x1.0p-53);
        if (ty + ty >= tx * tx) return value > 0 ? kZigguratR + tx : -kZigguratR - tx;
      }
    }
    // In the wedge between the rectangle and the curve?
    const double u = static_cast<double>(more >> 11) * 0x1.0p-53;
    if (table.f[layer] + u * (table.f[layer - 1] - table.f[layer]) < std::exp(-0.5 * x * x))
      return x;
    b = mix(more ^ 0x5DEECE66Dull);
  }
}

RandomStream RandomStream::child(std::uint64_t key) const {
  return RandomStream(mix(key_ + mix(key)));
}

}  // namespace crossbench::sim
