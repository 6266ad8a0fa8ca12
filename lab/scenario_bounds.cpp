#include "scenario_bounds.hpp"

#include <algorithm>

#include <fmt/core.h>

namespace sbs::sim {

std::optional<std::string> cannot_succeed_note(const scenario& s) {
  const auto& p = s.physics;
  const auto model_of = [&](const robot_spec& r) -> const robot_model& {
    auto it = r.model.empty() ? s.models.end() : s.models.find(r.model);
    return it == s.models.end() ? p.robot : it->second;
  };
  // Grams to newtons of weight.
  const auto weight_n = [&](double g) { return g / 1000 * p.gravity_m_s2; };
  int robots = 0;
  double push_n = 0;
  const auto add = [&](const robot_spec& r) { ++robots, push_n += p.tyre_friction * weight_n(model_of(r).body_mass_g); };
  for (const auto& r : s.robots) add(r);
  bool heavy = false;
  double needs_n = 0;
  const auto box = [&](const box_spec& b) {
    const double n = p.box_table_friction * weight_n(b.kind == box_kind::heavy ? p.heavy_box_mass_g : p.light_box_mass_g);
    if (n > needs_n) needs_n = n, heavy = b.kind == box_kind::heavy;
  };
  for (const auto& b : s.boxes) box(b);
  for (const auto& e : s.events) {
    if (e.action == event_action::add_robot) add(e.robot);
    if (e.action == event_action::add_box) box(e.box);
  }
  if (needs_n == 0 || push_n >= needs_n) return std::nullopt;
  const std::string who = fmt::format("{} robot{}", robots, robots == 1 ? "" : "s");
  const std::string what = heavy ? "heavy box" : "light box";
  return fmt::format("cannot succeed by design ({}, {}): {} push{} at most {:.2f} N, the {} needs {:.2f} N to slide",
                     who, what, who, robots == 1 ? "es" : "", push_n, what, needs_n);
}

}  // namespace sbs::sim
