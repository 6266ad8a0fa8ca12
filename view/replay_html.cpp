#include "replay_html.hpp"

#include "replay_player.hpp"
#include "run_marks.hpp"
#include "xml_escape.hpp"

#include <cmath>
#include <fmt/format.h>
#include <iterator>
#include <string>

namespace sbs::sim {
namespace {

// A JSON string; '<' is written \u003c so that no "</script>" can end the data block.
std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (unsigned char ch : s) {
    if (ch == '"') o += "\\\"";
    else if (ch == '\\') o += "\\\\";
    else if (ch == '<') o += "\\u003c";
    else if (ch < 0x20) o += fmt::format("\\u{:04x}", static_cast<unsigned>(ch));
    else o += static_cast<char>(ch);
  }
  return o + "\"";
}

double heading_0_360(double deg) {
  double h = std::fmod(deg, 360.0);
  return h < 0 ? h + 360 : h;
}

// One body's frames: "k" the cycle numbers, "f" flat [x, y, heading(, situation, behavior)].
template <class It>
void write_frames(It it, const std::vector<path_point>& path, double cycle_s, bool robot) {
  fmt::format_to(it, "\"k\":[");
  for (size_t i = 0; i < path.size(); ++i)
    fmt::format_to(it, "{}{}", i ? "," : "", std::lround(path[i].time_s / cycle_s));
  fmt::format_to(it, "],\"f\":[");
  for (size_t i = 0; i < path.size(); ++i) {
    const auto& p = path[i];
    fmt::format_to(it, "{}{:.1f},{:.1f},{:.0f}", i ? "," : "", p.where.x_mm, p.where.y_mm,
                   heading_0_360(p.where.heading_deg));
    if (robot) fmt::format_to(it, ",{},{}", p.situation, p.behavior);
  }
  fmt::format_to(it, "]");
}

// The box at `p` (w x h mm) touches the goal: its rightmost corner is at or past the goal line,
// the test the world makes (sim/world_impl.hpp, at_goal), on the recorded pose.
bool box_touches_goal(const scenario& s, const pose& p, double w, double h) {
  const double a = p.heading_deg * M_PI / 180;
  return p.x_mm + std::abs(std::cos(a)) * w / 2 + std::abs(std::sin(a)) * h / 2 >= goal_line_mm(s);
}

// The boxes' names in the world's order: the scenario's boxes, then those its events add.
std::vector<std::string> box_names(const scenario& s, std::size_t count) {
  std::vector<std::string> names;
  for (const auto& b : s.boxes) names.push_back(b.name);
  for (const auto& e : s.events)
    if (e.action == event_action::add_box) names.push_back(e.box.name);
  for (std::size_t j = names.size(); j < count; ++j) names.push_back(fmt::format("b{}", j + 1));
  return names;
}

}  // namespace

std::vector<std::string> behavior_actions(const model& m, const run_result& r) {
  std::vector<std::string> out;
  for (const auto& id : r.behavior_ids) {
    int b = m.find_behavior(id);
    const int a = b >= 0 ? m.behaviors[static_cast<size_t>(b)].action : -1;
    out.push_back(a >= 0 ? m.actions[static_cast<size_t>(a)].name : std::string());
  }
  return out;
}

void write_replay_html(std::ostream& out, const scenario& s, const run_result& r, const std::string& title,
                       const std::vector<std::string>& actions) {
  fmt::memory_buffer b;
  auto it = std::back_inserter(b);
  const double cycle_s = s.physics.robot.control_cycle_s;
  // The controls and the progress above the arena (in view as the page opens, whatever the
  // table's height); they wrap between their items on a narrow page, never inside one (nor the
  // slider below 200 px); the legend's items wrap the same way (SbsPlayer.legend). The robot
  // list under it is folded above 20 robots, its summary counting them by situation.
  fmt::format_to(it,
                 "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{0}</title>\n"
                 "<style>body{{font-family:sans-serif;margin:16px}} pre{{margin:4px 0}} "
                 "#bar{{display:flex;flex-wrap:wrap;align-items:center;gap:4px 10px;margin:6px 0}} "
                 "#bar>*{{white-space:nowrap}} #time{{flex:0 1 600px;min-width:200px}} "
                 "#progress{{margin:4px 0}} #progress.done{{color:#1a7f1a;font-weight:bold}}</style></head>\n"
                 "<body><h3>{0}</h3>\n"
                 "<div id=\"bar\"><button id=\"play\">play</button> <label>speed <select id=\"speed\">"
                 "<option value=\"1\">1x</option><option value=\"10\">10x</option>"
                 "<option value=\"30\" selected>30x</option><option value=\"100\">100x</option>"
                 "<option value=\"300\">300x</option></select></label> "
                 "<input id=\"time\" type=\"range\" min=\"0\" value=\"0\"> <span id=\"clock\"></span> "
                 "<label><input id=\"trails\" type=\"checkbox\" checked> trails (20 s)</label></div>\n"
                 "<div id=\"progress\"></div>\n<canvas id=\"view\"></canvas><br><canvas id=\"timeline\"></canvas>\n"
                 "<div id=\"legend\"></div><details id=\"list\"><summary id=\"summary\"></summary><pre id=\"info\"></pre></details>\n",
                 xml_escape(title));
  fmt::format_to(it, "<script type=\"application/json\" id=\"run\">{{");
  fmt::format_to(it, "\"title\":{},\"scenario\":{},\"cycle_s\":{},\"end_s\":{:.1f},\"success_s\":{},",
                 json_string(title), json_string(s.name), cycle_s, r.end_s,
                 r.success_s ? fmt::format("{:.1f}", *r.success_s) : std::string("null"));
  fmt::format_to(it, "\"arena\":{{\"w\":{},\"h\":{}}},\"lamp\":{{\"x\":{},\"y\":{}}},\"robot_d\":{},",
                 s.arena.width_mm, s.arena.height_mm, s.lamp.x_mm, s.lamp.y_mm, s.physics.robot.body_diameter_mm);
  fmt::format_to(it, "\"situations\":[");
  for (size_t i = 0; i < r.situation_names.size(); ++i)
    fmt::format_to(it, "{}{}", i ? "," : "", json_string(r.situation_names[i]));
  fmt::format_to(it, "],\"behaviors\":[");
  for (size_t i = 0; i < r.behavior_ids.size(); ++i)
    fmt::format_to(it, "{}{}", i ? "," : "", json_string(r.behavior_ids[i]));
  fmt::format_to(it, "],\"actions\":[");
  for (size_t i = 0; i < actions.size(); ++i) fmt::format_to(it, "{}{}", i ? "," : "", json_string(actions[i]));
  fmt::format_to(it, "],\"robots\":[");
  for (size_t i = 0; i < r.robot_paths.size(); ++i) {
    std::string name = i < r.robots.size() ? r.robots[i].name : fmt::format("r{}", i + 1);
    bool on_table = i < r.robots.size() ? r.robots[i].on_table_at_end : true;
    double added_s = i < r.robots.size() ? r.robots[i].added_s : 0;
    const double d = i < r.robots.size() && r.robots[i].diameter_mm > 0 ? r.robots[i].diameter_mm
                                                                        : s.physics.robot.body_diameter_mm;
    fmt::format_to(it, "{}{{\"name\":{},\"d\":{},\"added_s\":{:.1f},\"on_table_at_end\":{},", i ? "," : "",
                   json_string(name), d, added_s, on_table);
    write_frames(it, r.robot_paths[i], cycle_s, true);
    fmt::format_to(it, "}}");
  }
  fmt::format_to(it, "],\"boxes\":[");
  const auto names = box_names(s, r.box_paths.size());
  for (size_t j = 0; j < r.box_paths.size(); ++j) {
    double w = s.physics.light_box_size_x_mm, h = s.physics.light_box_size_y_mm;
    if (j < r.box_sizes_mm.size()) w = r.box_sizes_mm[j][0], h = r.box_sizes_mm[j][1];
    // A box's last frame is the end of the run unless an event took it away.
    bool on_table = !r.box_paths[j].empty() && r.box_paths[j].back().time_s >= r.end_s - cycle_s / 2;
    fmt::format_to(it, "{}{{\"name\":{},\"w\":{},\"h\":{},\"on_table_at_end\":{},", j ? "," : "",
                   json_string(names[j]), w, h, on_table);
    // "goal": the spans of cycles [first, last] in which it touched the goal, in order.
    fmt::format_to(it, "\"goal\":[");
    const auto& path = r.box_paths[j];
    for (size_t q = 0, spans = 0; q < path.size(); ++q) {
      if (!box_touches_goal(s, path[q].where, w, h)) continue;
      const size_t first = q;
      while (q + 1 < path.size() && box_touches_goal(s, path[q + 1].where, w, h)) ++q;
      fmt::format_to(it, "{}[{},{}]", spans++ ? "," : "", std::lround(path[first].time_s / cycle_s),
                     std::lround(path[q].time_s / cycle_s));
    }
    fmt::format_to(it, "],");
    write_frames(it, path, cycle_s, false);
    fmt::format_to(it, "}}");
  }
  // The scenario's events before the end, for the timeline: "t" s, "label" ("+r3", "-box b1").
  fmt::format_to(it, "],\"events\":[");
  const auto marks = run_marks(s, r);
  for (size_t e = 0; e < marks.size(); ++e)
    fmt::format_to(it, "{}{{\"t\":{:.1f},\"label\":{}}}", e ? "," : "", marks[e].time_s, json_string(marks[e].label));
  // The cycles at which a counted line held: "k" the cycle, "c" each line's robots (head first).
  fmt::format_to(it, "],\"lines_watched\":{},\"lines\":[", r.lines_watched);
  for (size_t f = 0; f < r.line_frames.size(); ++f) {
    fmt::format_to(it, "{}{{\"k\":{},\"c\":[", f ? "," : "", std::lround(r.line_frames[f].time_s / cycle_s));
    for (size_t c = 0; c < r.line_frames[f].chains.size(); ++c) {
      fmt::format_to(it, "{}[", c ? "," : "");
      const auto& robots = r.line_frames[f].chains[c].robots;
      for (size_t q = 0; q < robots.size(); ++q) fmt::format_to(it, "{}{}", q ? "," : "", robots[q]);
      fmt::format_to(it, "]");
    }
    fmt::format_to(it, "]}}");
  }
  fmt::format_to(it, "]}}</script>\n<script>{}</script>\n<script>{}</script>\n</body></html>\n",
                 embedded::replay_player_js, embedded::replay_html_js);
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

}  // namespace sbs::sim
