// A robot model's precomputed mounts, rays and curves (sim/sim_model.hpp).
#include "sim/sim_model.hpp"

#include <cmath>

#include "sim/units.hpp"

namespace sbs::sim {

sim_model::sim_model(const robot_model& model, double half) : m(model) {
  radius_u = units::len(m.body_radius_mm());
  half_base_u = units::len(m.wheel_base_mm / 2);
  for (std::size_t k = 0; k < 8; ++k) {
    const auto& src = m.sensors[k];
    auto& mt = mounts[k];
    mt.pos.Set(static_cast<float>(units::len(src.x_mm)), static_cast<float>(units::len(src.y_mm)));
    mount_reach_u = std::max(mount_reach_u, static_cast<double>(mt.pos.Length()));
    const double a = units::rad(src.facing_deg);
    mt.axis.Set(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
    for (int j = 0; j < 3; ++j) {
      const double aj = a + (j - 1) * half;
      mt.ray[j].Set(static_cast<float>(std::cos(aj)), static_cast<float>(std::sin(aj)));
      mt.ray_cos[j] = std::cos((j - 1) * half);
    }
  }
  const auto& range = m.proximity_curve.distance_mm;
  ray_max_u = units::len((range.empty() ? 0.0 : range.back()) + proximity_ray_back_mm);
  read_reach_u = radius_u + ray_max_u;
  proximity_curve.build(m.proximity_curve.distance_mm, m.proximity_curve.reading, 0.0);
  light_curve.build(m.light_curve.distance_mm, m.light_curve.reading, m.light_dark_reading);
}

}  // namespace sbs::sim
