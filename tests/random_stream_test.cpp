// The counter-based random streams: a value is a pure function of (seed, stream, index), and
// the ziggurat's normals have the normal distribution, tails included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "sim/random_stream.hpp"

namespace crossbench::test {
namespace {

TEST(RandomStream, ZigguratNormalsHaveTheStandardNormalsMomentsAndTails) {
  const sim::RandomStream random(3, "test.ziggurat");
  constexpr int kDraws = 2'000'000;
  double sum = 0, sum2 = 0, sum4 = 0;
  // Beyond 1, 2, 3 and 3.6 (the last in the base layer's tail, past r = 3.44).
  const double limits[4] = {1.0, 2.0, 3.0, 3.6};
  const double expected[4] = {0.317310507863, 0.045500263896, 0.002699796063, 0.000318217180};
  int beyond[4] = {0, 0, 0, 0};
  for (int i = 0; i < kDraws; ++i) {
    const double x = random.gaussian_ziggurat(static_cast<std::uint64_t>(i));
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    for (int k = 0; k < 4; ++k) beyond[k] += std::abs(x) > limits[k];
  }
  const double n = kDraws;
  // Five standard errors of each estimate at n = 2e6.
  EXPECT_NEAR(sum / n, 0.0, 5 * std::sqrt(1.0 / n));
  EXPECT_NEAR(sum2 / n, 1.0, 5 * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5 * std::sqrt(96.0 / n));
  for (int k = 0; k < 4; ++k) {
    const double p = expected[k];
    EXPECT_NEAR(beyond[k] / n, p, 5 * std::sqrt(p * (1 - p) / n)) << "beyond " << limits[k];
  }
}

TEST(RandomStream, AValueDependsOnlyOnSeedStreamAndIndex) {
  const sim::RandomStream a(5, "test.stream"), b(5, "test.stream"), other(5, "test.other");
  // Drawn in a different order, the same indices give the same numbers.
  for (std::uint64_t i = 0; i < 1000; ++i) {
    EXPECT_EQ(a.gaussian_ziggurat(999 - i), b.gaussian_ziggurat(999 - i));
    EXPECT_EQ(a.bits(i), b.bits(i));
  }
  int same = 0;
  for (std::uint64_t i = 0; i < 1000; ++i)
    same += a.gaussian_ziggurat(i) == other.gaussian_ziggurat(i);
  EXPECT_EQ(same, 0);
}

}  // namespace
}  // namespace crossbench::test
