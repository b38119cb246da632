#pragma once
// Crossability of a whole rectangle of cells at once: the same answer as evaluating each cell
// on its own (CrossabilityMap::evaluate), computed once per cell instead of once per profile
// that reads it. Neighbouring cells share most of their profiles: along an axis, a cell's
// 3-medians, its rises and drops over the step window and its unknown counts are those of the
// cells beside it, shifted, and a track's profile is the centre profile of the cell a half
// track away.
#include <cstdint>
#include <vector>

#include "mapping/crossability.hpp"

namespace crossbench::mapping {

// Crossability bits of the cells [lo.x, lo.x + width) x [lo.y, lo.y + height), row by row
// from lo, into `out` (resized to width * height). Cells outside the grid's window count as
// unknown, as in evaluate().
void evaluate_rectangle(const HeightGrid& heights, const CrossabilityMap::Rules& rules,
                        CellIndex lo, int width, int height, std::vector<std::uint16_t>& out);

}  // namespace crossbench::mapping
