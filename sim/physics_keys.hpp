#pragma once
// What the [physics] keys are, for tools that take a key by name (`sbs sweep --vary`): the
// list, which are curves, and each key's unit. The keys themselves, their members and ranges
// are the tables of sim/physics_key_table.hpp; these read those tables.
#include <string>
#include <vector>

namespace sbs::sim {

/// Every [physics] key's name, sorted: the keys `--physics` and `sbs sweep --vary` take.
std::vector<std::string> physics_key_list();
/// True for a [physics] key whose value is a list of numbers (a sensor curve's distances or
/// readings), false for a number.
bool physics_key_is_list(const std::string& key);
/// The unit of a [physics] key as its name states it (the names end in their unit: _mm, _s,
/// _g, _n, _deg, _mm_s, _m_s2, _mm_per_pulse): "mm", "s", "g", "N", "deg", "mm/s", "m/s^2",
/// "mm/pulse"; "" for a ratio, a count, a sensor reading or an unknown key.
std::string physics_key_unit(const std::string& key);

}  // namespace sbs::sim
