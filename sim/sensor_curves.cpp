// The sensors' response curves (sim/proximity_sensor.hpp, sim/light_sensor.hpp).
#include <algorithm>
#include <cmath>

#include "sim/light_sensor.hpp"
#include "sim/proximity_sensor.hpp"

namespace sbs::sim {

double interpolate_curve(const std::vector<double>& xs, const std::vector<double>& ys, double x,
                         double past_end) {
  if (xs.empty()) return past_end;
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return x == xs.back() ? ys.back() : past_end;
  auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - xs.begin());
  const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

double proximity_response(const std::vector<double>& distance_mm, const std::vector<double>& reading,
                          double d) {
  return interpolate_curve(distance_mm, reading, d, 0.0);
}

double light_response(const std::vector<double>& distance_mm, const std::vector<double>& reading,
                      double dark, double d, double cos_angle) {
  if (cos_angle <= 1e-9) return dark;
  const double d_eq = d / std::sqrt(std::min(1.0, cos_angle));
  return std::min(dark, interpolate_curve(distance_mm, reading, d_eq, dark));
}

}  // namespace sbs::sim
