// The [physics] keys by name (sim/physics_keys.hpp, sim/physics_key_table.hpp): their list,
// units, ranges and the physics as JSON.
#include "sim/physics_keys.hpp"

#include <fmt/format.h>

#include <map>

#include "sim/physics_key_table.hpp"

namespace sbs::sim {

std::string retired_key_reason(std::string_view key) {
  return fmt::format("no longer a key: the Box2D step is {}, in seconds (a whole fraction of the control cycle)", key);
}


const std::set<std::string>& physics_key_names() {
  static const std::set<std::string> names = [] {
    std::set<std::string> n;
    for (auto& k : physics_keys) n.insert(std::string(k.name));
    for (auto& k : robot_keys) n.insert(std::string(k.name));
    for (auto& k : physics_int_keys) n.insert(std::string(k.name));
    for (auto& k : physics_switch_keys) n.insert(std::string(k.name));
    for (auto& k : physics_curve_keys) n.insert(std::string(k.x)), n.insert(std::string(k.y));
    return n;
  }();
  return names;
}


std::vector<std::string> physics_key_list() {
  const auto& names = physics_key_names();
  return {names.begin(), names.end()};
}

bool physics_key_is_list(const std::string& key) {
  for (auto& k : physics_curve_keys)
    if (key == k.x || key == k.y) return true;
  return false;
}

std::string physics_key_unit(const std::string& key) {
  if (!physics_key_names().count(key)) return "";
  // Longest suffix first: "_mm_s" before "_s", "_mm_per_pulse" before anything.
  static const std::pair<std::string_view, const char*> by_suffix[] = {
      {"_mm_per_pulse", "mm/pulse"}, {"_mm_s", "mm/s"}, {"_m_s2", "m/s^2"}, {"_mm", "mm"},
      {"_deg", "deg"},               {"_s", "s"},       {"_g", "g"},         {"_n", "N"}};
  for (auto& [suffix, unit] : by_suffix)
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0) return unit;
  return "";
}

std::optional<std::pair<double, double>> physics_key_range(std::string_view key) {
  for (auto& k : physics_keys)
    if (k.name == key) return std::pair{k.lo, k.hi};
  for (auto& k : robot_keys)
    if (k.name == key) return std::pair{k.lo, k.hi};
  return std::nullopt;
}

std::string physics_json(const physics_params& p) {
  std::map<std::string, std::string> v;  // sorted by key: the same text for the same physics
  auto num = [](double d) { return fmt::format("{}", d); };
  for (auto& k : physics_keys) v[std::string(k.name)] = num(p.*(k.m));
  for (auto& k : robot_keys) v[std::string(k.name)] = num(p.robot.*(k.m));
  for (auto& k : physics_int_keys) v[std::string(k.name)] = fmt::format("{}", p.*(k.m));
  for (auto& k : physics_switch_keys) v[std::string(k.name)] = p.*(k.m) ? "1" : "0";
  auto list = [&](const std::vector<double>& xs) {
    std::string out = "[";
    for (std::size_t i = 0; i < xs.size(); ++i) out += (i ? ", " : "") + num(xs[i]);
    return out + "]";
  };
  for (auto& k : physics_curve_keys)
    v[std::string(k.x)] = list((p.robot.*(k.curve)).distance_mm), v[std::string(k.y)] = list((p.robot.*(k.curve)).reading);
  std::string out = "{";
  for (auto& [k, x] : v) out += fmt::format("{}\"{}\": {}", out.size() > 1 ? ", " : "", k, x);
  return out + "}";
}

}  // namespace sbs::sim
