#include "snapshot.hpp"

#include <algorithm>
#include <cmath>

#include "lang/disassembly.hpp"
#include "lang/explain.hpp"

namespace sbs::studio {
namespace {

using nlohmann::json;

double round1(double v) { return std::round(v * 10) / 10; }

// Headings in (-180, 180], as the trace writes them.
double heading_180(double deg) {
  double h = std::fmod(deg, 360.0);
  if (h <= -180) h += 360;
  if (h > 180) h -= 360;
  return h;
}

json robot_json(const robot_view& r, double now_s) {
  json j{{"name", r.name}, {"diameter_mm", r.diameter_mm}, {"x_mm", round1(r.x_mm)}, {"y_mm", round1(r.y_mm)},
         {"heading_deg", round1(heading_180(r.heading_deg))}, {"status", r.status}};
  if (!r.decided || !r.rules) {
    j["situation"] = nullptr, j["set"] = nullptr, j["behavior"] = nullptr, j["action"] = nullptr;
    j["states"] = json::array();
    return j;
  }
  const model& m = r.rules->model;
  const situation_def* sit = r.situation >= 0 ? &m.situations[static_cast<size_t>(r.situation)] : nullptr;
  j["situation"] = sit ? json(sit->name) : json();
  j["set"] = sit && sit->set >= 0 ? json(m.sets[static_cast<size_t>(sit->set)].name) : json();
  j["behavior"] = r.pause ? "pause" : r.behavior >= 0 ? m.behaviors[static_cast<size_t>(r.behavior)].id : "default";
  j["action"] = r.action >= 0 ? json(m.actions[static_cast<size_t>(r.action)].name) : json("stop (pause)");
  json states = json::array();
  for (size_t i = 0; i < m.states.size(); ++i)
    if (r.states & (state_vector{1} << i)) states.push_back(m.states[i].name);
  j["states"] = std::move(states);
  j["M"] = r.recognizer.M;
  j["T"] = r.recognizer.T;
  j["proximity"] = r.proximity;
  j["light"] = r.light;
  j["command_mm_s"] = {round1(r.command_mm_s[0]), round1(r.command_mm_s[1])};
  // What the recognizer waits for (section II-E): not-M t_M after the last robot seen; not-T
  // after t_T collisions in a row; T after push_cycles of pushing with push_travel_mm of travel.
  const auto& p = m.params;
  const auto& rs = r.recognizer;
  bool seen = rs.last_M_s > -1e299;
  j["recognizer"] = {{"t_M_s", p.t_M_s},
                     {"since_M_s", seen ? json(round1(now_s - rs.last_M_s)) : json()},
                     {"collisions", rs.collisions},
                     {"t_T", p.t_T},
                     {"push_cycles", rs.push_count},
                     {"push_cycles_needed", p.push_cycles},
                     {"push_travel_mm", round1(rs.push_travel_mm)},
                     {"push_travel_needed_mm", p.push_travel_mm},
                     {"pause", r.pause}};
  return j;
}

}  // namespace

json snapshot::rules_json(const rules_status& r) {
  return {{"file", r.file}, {"version", r.version}, {"refused", r.refused}, {"gone", r.gone},
          {"diagnostics", r.diagnostics}, {"diagnostics_text", r.diagnostics_text}, {"lint", r.lint}};
}

const std::string& snapshot::json() const {
  std::call_once(once_, [this] {
    const auto& d = d_;
    nlohmann::json j;
    j["time_s"] = std::round(d.time_s * 1000) / 1000;
    j["cycle"] = d.cycle;
    j["running"] = d.running;
    j["finished"] = d.finished;
    j["loading"] = d.loading;
    j["waiting_for_page"] = d.waiting_for_page;
    if (!d.error.empty()) j["error"] = d.error;
    j["speed"] = d.speed;
    j["scenario"] = d.scenario;
    j["seed"] = d.seed;
    j["run"] = d.run;
    j["seq"] = d.seq;
    j["arena"] = {{"w", d.arena.w_mm}, {"h", d.arena.h_mm}, {"lamp", {{"x", d.arena.lamp_x_mm}, {"y", d.arena.lamp_y_mm}}},
                  {"robot_d", d.arena.robot_d_mm}, {"cycle_s", d.arena.cycle_s}, {"time_limit_s", d.arena.time_limit_s}};
    j["situations"] = d.situations;
    j["sets"] = d.sets;
    if (d.rules) {
      j["rules"] = {{"file", d.rules->file}, {"version", d.rules->version}, {"refused", d.rules->refused},
                    {"gone", d.rules->gone}, {"lint", d.rules->lint}};
      j["diagnostics"] = d.rules->diagnostics;
      j["diagnostics_text"] = d.rules->diagnostics_text;
    }
    nlohmann::json robots = nlohmann::json::array();
    for (auto& r : d.robots) robots.push_back(robot_json(r, d.time_s));
    j["robots"] = std::move(robots);
    nlohmann::json boxes = nlohmann::json::array();
    for (auto& b : d.boxes)
      boxes.push_back({{"name", b.name}, {"x_mm", round1(b.x_mm)}, {"y_mm", round1(b.y_mm)},
                       {"angle_deg", round1(heading_180(b.angle_deg))}, {"at_goal", b.at_goal},
                       {"at_goal_s", b.at_goal_s < 0 ? nlohmann::json() : nlohmann::json(round1(b.at_goal_s))}, {"w_mm", b.w_mm},
                       {"h_mm", b.h_mm}, {"kind", b.kind}});
    j["boxes"] = std::move(boxes);
    nlohmann::json lines = nlohmann::json::array();
    for (auto& l : d.lines) lines.push_back({{"box", l.box}, {"robots", l.robots}});
    j["lines"] = std::move(lines);
    json_ = j.dump();
  });
  return json_;
}

nlohmann::json explain_robot(const snapshot& s, const std::string& name) {
  for (auto& r : s.data().robots) {
    if (r.name != name) continue;
    if (!r.decided || !r.rules || r.situation < 0) return nullptr;
    const model& m = r.rules->model;
    int set = m.situations[static_cast<size_t>(r.situation)].set;
    if (set < 0) return nullptr;
    auto e = explain(*r.rules, set, r.states);
    auto j = explanation_json(*r.rules, e);
    j["robot"] = r.name;
    j["situation"] = m.situations[static_cast<size_t>(r.situation)].name;
    j["time_s"] = r.decided_s;
    j["running_behavior"] = r.pause ? "pause" : r.behavior >= 0 ? m.behaviors[static_cast<size_t>(r.behavior)].id : "default";
    // The body for the panel's drawing: where each sensor is, its groups, the levels compared.
    json sensors = json::array();
    for (size_t i = 0; i < r.sensors.size(); ++i) {
      json groups = json::array();
      for (auto& g : m.groups)
        if (std::find(g.sensors.begin(), g.sensors.end(), static_cast<int>(i)) != g.sensors.end()) groups.push_back(g.name);
      sensors.push_back({{"x_mm", r.sensors[i].x_mm}, {"y_mm", r.sensors[i].y_mm},
                         {"facing_deg", r.sensors[i].facing_deg}, {"groups", groups}});
    }
    j["body"] = {{"diameter_mm", r.diameter_mm}, {"sensors", sensors}, {"object_threshold", r.object_threshold},
                 {"presence_threshold", r.presence_threshold}, {"light_dark", r.light_dark},
                 {"reading_max", r.reading_max}};
    return j;
  }
  return nullptr;
}

}  // namespace sbs::studio
