#include "path_simplify.hpp"

#include <cmath>
#include <utility>

namespace sbs::sim {
namespace {

// The distance of p from the segment a-b (from a when a == b).
double distance_to_segment(const plot_point& p, const plot_point& a, const plot_point& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0;
  u = u < 0 ? 0 : u > 1 ? 1 : u;
  return std::hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy);
}

}  // namespace

std::vector<std::size_t> simplify_polyline(const std::vector<plot_point>& points, double tolerance) {
  const std::size_t n = points.size();
  if (n <= 2) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  std::vector<bool> keep(n, false);
  keep[0] = keep[n - 1] = true;
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, n - 1}};
  while (!todo.empty()) {
    auto [a, b] = todo.back();
    todo.pop_back();
    double far = -1;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      double d = distance_to_segment(points[i], points[a], points[b]);
      if (d > far) far = d, at = i;
    }
    if (far <= tolerance) continue;
    keep[at] = true;
    if (at - a > 1) todo.push_back({a, at});
    if (b - at > 1) todo.push_back({at, b});
  }
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) kept.push_back(i);
  return kept;
}

}  // namespace sbs::sim
