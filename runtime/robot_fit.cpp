#include "robot_fit.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <variant>

#include <fmt/core.h>

#include "lang/parser.hpp"
#include "runtime/proximity_levels.hpp"

namespace sbs {

diagnostics threshold_diagnostics(const model& m, const robot_model& robot, bool notes,
                                  severity beyond) {
  diagnostics out;
  for (auto& level : proximity_levels(m.params, robot)) {
    if (level.beyond) {
      out.push_back({m.file, level.pos, beyond, "proximity-range", beyond_message(level, robot),
                     std::string(level.parameter), {}});
    } else if (notes) {
      out.push_back({m.file, level.pos, severity::note, "proximity-level",
                     fmt::format("`{} = {:g} mm` is a raw reading of {:g} on the {} (its proximity "
                                 "curve at {:g} mm)",
                                 level.parameter, level.mm, level.raw, robot.name, level.mm),
                     std::string(level.parameter), {}});
    }
  }
  return out;
}

namespace {
/// The states of these kinds, for a message: "`forward-object`, `left-object`", or "".
std::string states_of(const model& m, std::initializer_list<percept_kind> kinds) {
  std::string out;
  for (const auto& st : m.states)
    if (std::find(kinds.begin(), kinds.end(), st.kind) != kinds.end())
      out += fmt::format("{}`{}`", out.empty() ? "" : ", ", st.name);
  return out;
}
}  // namespace

diagnostics reading_diagnostics(const model& m, const robot_model& robot, std::string_view source) {
  diagnostics out;
  const auto& p = m.params;
  // Where each value is written: the checked model keeps no place for a raw value.
  std::map<std::string, source_pos, std::less<>> written;
  for (const auto& sec : parse(source, m.file).file.sections)
    if (const auto* r = std::get_if<ast::recognizer_section>(&sec))
      for (const auto& q : r->params)
        if (!q.word) written.emplace(q.name.text, q.value.pos);
  const double top = robot.ir_reading_max;
  const std::string objects = states_of(m, {percept_kind::object});
  const std::string robots = states_of(m, {percept_kind::robot, percept_kind::robot_leaving});
  auto add = [&](std::string_view name, double value, const std::string& what) {
    auto it = written.find(name);
    const source_pos pos = it != written.end() ? it->second : source_pos{};
    out.push_back({m.file, pos, severity::warning, "sensor-range",
                   fmt::format("`{} = {:g}` {}", name, value, what), std::string(name), {}});
  };
  // What a level no reading reaches takes away, and what one every reading reaches forces.
  auto above = [&](std::string_view what_change) {
    return fmt::format("is above the {}'s largest reading, {:g}: no {} reaches it", robot.name, top, what_change);
  };
  auto states_or = [](const std::string& states, const char* verb, const char* otherwise) {
    if (states.empty()) return std::string(otherwise);
    const bool one = states.find(", ") == std::string::npos;
    return fmt::format("{} {}{}", states, verb, one ? "s" : "");
  };
  if (!p.object_threshold_mm) {
    if (p.object_threshold > top)
      add("object-threshold", p.object_threshold,
          fmt::format("{}, so {} (and no push is ever felt: T never holds)", above("reading"),
                      states_or(objects, "never hold", "no object is ever seen")));
    else if (p.object_threshold <= 0)
      add("object-threshold", p.object_threshold,
          fmt::format("is reached by every reading of the {} (0..{:g}), nothing in front included, so {}", robot.name,
                      top, states_or(objects, "always hold", "an object is always seen")));
  }
  if (!p.presence_threshold_mm && p.presence_threshold > top)
    add("presence-threshold", p.presence_threshold,
        fmt::format("{}, so {} (no robot is sensed by proximity)", above("reading"),
                    states_or(robots, "never hold", "M never holds from the proximity sensors")));
  if (p.change_threshold > top)
    add("change-threshold", p.change_threshold,
        fmt::format("{}, so {} (no robot is sensed by proximity)", above("change of a reading"),
                    states_or(robots, "never hold", "M never holds from the proximity sensors")));
  if (p.light_change_threshold > top)
    add("light-change-threshold", p.light_change_threshold,
        fmt::format("{}, so no shadow ever reveals a robot", above("change of the light")));
  return out;
}

diagnostics speed_diagnostics(const model& m, const robot_model& robot) {
  diagnostics out;
  const double top = robot.max_wheel_speed_mm_s;
  for (auto& a : m.actions)
    for (auto& s : a.steps) {
      double fastest = 0;
      const char* what = "drives";
      switch (s.kind) {
        case primitive::drive: fastest = std::max(std::abs(s.left_mm_s), std::abs(s.right_mm_s)); break;
        case primitive::turn:
        case primitive::turn_toward_robot: fastest = std::abs(s.speed_mm_s), what = "turns"; break;
        case primitive::stop: break;
      }
      if (!(fastest > top)) continue;
      out.push_back({m.file, s.pos, severity::warning, "speed-limit",
                     fmt::format("`{}` {} a wheel at {:g} mm/s, above the {}'s top speed of {:g} "
                                 "mm/s: it runs at {:g} mm/s there",
                                 a.name, what, fastest, robot.name, top, top),
                     a.name, {}});
    }
  return out;
}

}  // namespace sbs
