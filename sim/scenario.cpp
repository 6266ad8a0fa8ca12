// Scenario files: the checks across keys and files once they are read (sim/scenario_reader.cpp
// reads them), --physics overrides, and the scenario's names and JSON.
#include "sim/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <toml++/toml.h>

#include "sim/physics_key_table.hpp"
#include "sim/scenario_reader.hpp"

namespace sbs::sim {
namespace {

namespace fs = std::filesystem;

/// The control cycle must be a whole number of Box2D steps.
void check_step(const physics_params& p, const std::string& where) {
  const double n = p.robot.control_cycle_s / p.step_s;
  if (std::round(n) < 1 || std::abs(n - std::round(n)) > 1e-6 * n)
    throw scenario_error(fmt::format("{}: key 'physics.step_s': the control cycle ({} s) must be a whole "
                                     "multiple of step_s ({} s)", where, p.robot.control_cycle_s, p.step_s));
}

/// An override's key is a [physics] key: a retired one says what replaced it.
void check_override_key(const physics_override& o) {
  const std::string flag = fmt::format("--physics {}={}", o.key, o.value);
  for (const char* old : retired_physics_keys)
    if (o.key == old) throw scenario_error(fmt::format("{}: '{}' is {}", flag, o.key, retired_key_reason("step_s")));
  if (!physics_key_names().count(o.key))
    throw scenario_error(fmt::format("{}: unknown key '{}' (the [physics] keys are in docs/simulator.md)", flag, o.key));
}

/// Checks that cut across keys: names unique, events name bodies that exist then, fixed
/// poses inside the table. Done once all files are read, on the final scenario.
void check(scenario& s, const std::string& file) {
  // The table's own file (an included one's) and line.
  auto where = [&](const auto& spec) {
    const std::string& f = spec.file.empty() ? file : spec.file;
    return spec.line > 0 ? fmt::format("{}:{}", f, spec.line) : f;
  };
  int rn = 0, bn = 0;
  std::set<std::string> robots, boxes;
  for (auto& r : s.robots) {
    ++rn;
    if (r.name.empty()) r.name = fmt::format("r{}", rn);
    if (!robots.insert(r.name).second)
      throw scenario_error(fmt::format("{}: key '{}.name': duplicate robot name '{}'", where(r), r.key, r.name));
  }
  for (auto& b : s.boxes) {
    ++bn;
    if (b.name.empty()) b.name = fmt::format("b{}", bn);
    if (!boxes.insert(b.name).second)
      throw scenario_error(fmt::format("{}: key '{}.name': duplicate box name '{}'", where(b), b.key, b.name));
  }
  std::stable_sort(s.events.begin(), s.events.end(),
                   [](const event_spec& a, const event_spec& b) { return a.time_s < b.time_s; });
  std::set<std::string> live_r = robots, live_b = boxes;
  for (auto& e : s.events) {
    switch (e.action) {
      case event_action::add_robot:
        if (e.target.empty()) e.target = fmt::format("r{}", ++rn);
        e.robot.name = e.target;
        if (!robots.insert(e.target).second)
          throw scenario_error(fmt::format("{}: key '{}.robot': robot '{}' already exists", where(e), e.key, e.target));
        live_r.insert(e.target);
        break;
      case event_action::add_box:
        if (e.target.empty()) e.target = fmt::format("b{}", ++bn);
        e.box.name = e.target;
        if (!boxes.insert(e.target).second)
          throw scenario_error(fmt::format("{}: key '{}.box': box '{}' already exists", where(e), e.key, e.target));
        live_b.insert(e.target);
        break;
      case event_action::remove_robot:
      case event_action::break_robot:
        if (!live_r.count(e.target))
          throw scenario_error(fmt::format("{}: key '{}.robot': no robot '{}' on the table at {} s",
                                           where(e), e.key, e.target, e.time_s));
        if (e.action == event_action::remove_robot) live_r.erase(e.target);
        break;
      case event_action::remove_box:
        if (!live_b.count(e.target))
          throw scenario_error(fmt::format("{}: key '{}.box': no box '{}' on the table at {} s",
                                           where(e), e.key, e.target, e.time_s));
        live_b.erase(e.target);
        break;
    }
  }
  // A run with no robot would run out its time limit doing nothing: refuse it (no boxes is
  // allowed: a robot can be watched wandering; the command says so).
  bool robot_added = false;
  for (auto& e : s.events) robot_added |= e.action == event_action::add_robot;
  if (s.robots.empty() && !robot_added)
    throw scenario_error(fmt::format("{}: key 'robots': scenario has no robots (add a [[robots]] table)", file));
  check_bodies(s);
  if (s.time_limit_s < s.physics.robot.control_cycle_s)
    throw scenario_error(fmt::format("{}: key 'time_limit_s': shorter than one control cycle", file));
  check_step(s.physics, file);
}

}  // namespace

scenario parse_scenario(const std::string& text, const std::string& name, const std::string& base_dir) {
  scenario s;
  read_scenario_text(text, name, fs::path(base_dir), s, 0);
  s.path = "";
  if (s.name.empty()) s.name = fs::path(name).stem().string();
  check(s, name);
  return s;
}

scenario load_scenario(const std::string& path) {
  std::string text = read_scenario_file(path);
  scenario s = parse_scenario(text, path, fs::path(path).parent_path().string());
  s.path = path;
  s.files.insert(s.files.begin(), path);
  return s;
}

physics_override parse_physics_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw scenario_error(fmt::format("--physics: expected KEY=VALUE, got '{}'", text));
  physics_override o{text.substr(0, eq), text.substr(eq + 1)};
  check_override_key(o);
  return o;
}

void apply_physics_overrides(scenario& s, const std::vector<physics_override>& overrides) {
  for (const auto& o : overrides) {
    const std::string flag = fmt::format("--physics {}={}", o.key, o.value);
    check_override_key(o);
    toml::table t;
    try {
      const std::string line = fmt::format("{} = {}\n", o.key, o.value);
      t = toml::parse(std::string_view(line), std::string_view("--physics"));
    } catch (const toml::parse_error&) {
      throw scenario_error(fmt::format("{}: '{}' is not a number or a list of numbers", flag, o.value));
    }
    if (t.size() != 1 || !t.get(o.key))
      throw scenario_error(fmt::format("{}: '{}' is not a number or a list of numbers", flag, o.value));
    read_physics_flag(t, flag, s);
  }
  std::string flags;
  for (const auto& o : overrides) flags += fmt::format("{}--physics {}={}", flags.empty() ? "" : " ", o.key, o.value);
  check_step(s.physics, overrides.empty() ? s.path : flags);
  if (!overrides.empty()) check_bodies(s, flags);  // sizes may have changed
}

std::string line_json(const line_spec& l) {
  return fmt::format("{{\"behind_deg\": {}, \"box_ahead_deg\": {}, \"break_s\": {}, \"contact_mm\": {}, "
                     "\"gap_mm\": {}, \"heading_deg\": {}, \"min_hold_s\": {}, \"min_queued\": {}, "
                     "\"side_push_action\": \"{}\", \"side_push_within_s\": {}}}",
                     l.behind_deg, l.box_ahead_deg, l.break_s, l.contact_mm, l.gap_mm, l.heading_deg, l.min_hold_s,
                     l.min_queued, l.side_push_action, l.side_push_within_s);
}

const char* to_string(event_action a) {
  switch (a) {
    case event_action::add_robot: return "add_robot";
    case event_action::remove_robot: return "remove_robot";
    case event_action::break_robot: return "break_robot";
    case event_action::add_box: return "add_box";
    case event_action::remove_box: return "remove_box";
  }
  return "?";
}

const char* to_string(box_kind k) { return k == box_kind::heavy ? "heavy" : "light"; }

}  // namespace sbs::sim
