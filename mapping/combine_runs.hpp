#pragma once
// Combining runs of a grid by doubling: the crossability sweep's and the planning grid's
// window maxima and unknown flags.
#include <cstddef>
#include <vector>

namespace crossbench::mapping {

// In place, v[i] becomes the combination (max, or) of v[i + t * stride], t = 0..length-1, by
// doubling runs: log2(length) passes over contiguous memory, which the compiler vectorizes,
// instead of `length` scattered reads per cell. The last entries, whose run would leave the
// array, are left partial; callers read only cells whose runs stay inside. `op` must allow
// overlapping runs (max and or do).
template <class T, class Op>
void combine_runs(std::vector<T>& v, std::ptrdiff_t stride, int length, Op op) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v.size());
  T* x = v.data();
  int have = 1;
  const auto pass = [&](std::ptrdiff_t offset) {
    for (std::ptrdiff_t i = 0; i + offset < n; ++i) x[i] = op(x[i], x[i + offset]);
  };
  while (2 * have <= length) {
    pass(have * stride);
    have *= 2;
  }
  if (have < length) pass((length - have) * stride);
}

}  // namespace crossbench::mapping
