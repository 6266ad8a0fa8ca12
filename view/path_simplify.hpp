#pragma once
// Fewer points for the same picture: a polyline's points thinned so that the drawn line moves
// by no more than a tolerance (Douglas-Peucker). An 1800 s run has 18000 points a robot; most
// lie within a pixel of a straight piece.
#include <array>
#include <cstddef>
#include <vector>

namespace sbs::sim {

/// A point of a drawing, in its units (px).
using plot_point = std::array<double, 2>;

/// The indices of `points` to keep, in order, so that every dropped point lies within
/// `tolerance` (the points' units, e.g. px) of the kept polyline; the first and last are always
/// kept. Empty for no points. Iterative: no recursion depth, O(n log n) on typical paths.
std::vector<std::size_t> simplify_polyline(const std::vector<plot_point>& points, double tolerance);

}  // namespace sbs::sim
