// Scenario files: TOML -> sbs::sim::scenario, with every error naming file, line and key
// (runtime/toml_reader.hpp). An `include` is applied first and the including file's keys then
// override it, so files are read into one struct in order (toml++ does not keep source regions
// on copied nodes, so the trees are never merged).
#include "sim/scenario_reader.hpp"

#include <fmt/format.h>

#include <map>

#include "lang/file_reader.hpp"
#include "runtime/robot_model_file.hpp"
#include "runtime/toml_reader.hpp"
#include "sim/data_dir.hpp"
#include "sim/physics_key_table.hpp"

namespace sbs::sim {

namespace fs = std::filesystem;

namespace {

/// Reads one file's tables into a scenario, throwing with place and key.
class scenario_reader : public toml_reader {
 public:
  scenario_reader(std::string file, scenario& s, bool lines = true) : toml_reader(std::move(file), lines), s_(s) {}
  fs::path dir_ = ".";  ///< the file's folder: `model` paths and robots/ are looked up from it

  /// A robot's or box's name: printable, so that every message, trace and table shows it
  /// on one line (CSV writers quote the commas and quotes it may hold, lang/csv.hpp).
  bool name(const toml::table& t, const std::string& prefix, std::string_view k, std::string& out) const {
    if (!opt_str(t, prefix, k, out)) return false;
    for (unsigned char c : out)
      if (c < 0x20 || c == 0x7f)
        fail(t.get(k), toml_key(prefix, k),
             fmt::format("a name must not hold a control character (found {:#04x}): names print on one line", c));
    return true;
  }

  box_kind kind(const toml::table& t, const std::string& prefix) const {
    std::string k = "light";
    opt_str(t, prefix, "kind", k);
    if (k == "light") return box_kind::light;
    if (k == "heavy") return box_kind::heavy;
    fail(t.get("kind"), toml_key(prefix, "kind"), fmt::format("'{}' is not 'light' or 'heavy'", k));
  }

  /// Reads x_mm, y_mm, and the angle key into a spec's optionals.
  template <class Spec>
  void place(const toml::table& t, const std::string& prefix, Spec& sp, std::optional<double>& angle,
             std::string_view angle_key) const {
    opt_num(t, prefix, "x_mm", sp.x_mm, 0, 1e7);
    opt_num(t, prefix, "y_mm", sp.y_mm, 0, 1e7);
    opt_num(t, prefix, angle_key, angle, -1e4, 1e4);
  }

  /// A `model` key: loads the file it names (once) into s_.models; true when given.
  bool model(const toml::table& t, const std::string& prefix, std::string& out) {
    if (!opt_str(t, prefix, "model", out)) return false;
    if (s_.models.count(out)) return true;
    const toml::node* n = t.get("model");
    const std::string key = toml_key(prefix, "model");
    if (out.empty()) fail(n, key, "must name a robot model (robots/NAME.toml) or a .toml file");
    fs::path file;
    if (is_robot_model_path(out)) {
      file = fs::path(out).is_absolute() ? fs::path(out) : dir_ / out;
      if (!fs::exists(file)) fail(n, key, fmt::format("no robot model file '{}'", file.string()));
    }
    try {
      if (!file.empty()) {
        s_.models[out] = load_robot_model(file.string());
        s_.files.push_back(file.string());
      } else if (auto m = find_robot_model(out, dir_)) {  // a name: the one search (data_dir.hpp)
        s_.models[out] = std::move(*m);
        // A model read from a file is an input of the run too (a built-in one has no file).
        const auto found = find_data_file(data_folders(data_kind::robots, dir_), out, data_kind::robots);
        if (!found.empty()) s_.files.push_back(found.string());
      } else {
        fail(n, key, fmt::format("no robot model '{}'; {}", out,
                                 looked_in(data_folders(data_kind::robots, dir_), out + ".toml", data_kind::robots)));
      }
    } catch (const robot_model_error& e) {
      fail(n, key, e.what());
    }
    return true;
  }

  /// Each table of the array of tables `key` ([[robots]], [[boxes]], [[events]]) in turn:
  /// f(the table, its key as messages name it ("robots[2]"), its line).
  template <class F>
  void each_table(const toml::node& n, const char* key, F&& f) {
    auto a = n.as_array();
    if (!a) fail(&n, key, fmt::format("expected an array of tables ([[{}]])", key));
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string prefix = fmt::format("{}[{}]", key, i);
      auto& t = table((*a)[i], prefix);
      f(t, prefix, static_cast<int>(t.source().begin.line));
    }
  }

  /// [[robots]] or [[boxes]]: each table's `count` copies (a group of more takes no name or
  /// position) onto `out`; read(table, key, spec) reads what is the kind's own, before the place.
  template <class Spec, class Read>
  void bodies(const toml::node& n, const char* key, std::initializer_list<std::string_view> keys,
              std::optional<double> Spec::*angle, std::string_view angle_key, std::vector<Spec>& out, Read&& read) {
    each_table(n, key, [&](const toml::table& t, const std::string& prefix, int line) {
      only(t, prefix, keys);
      int count = 1;
      opt_int(t, prefix, "count", count, 1, 100000);
      Spec sp;
      sp.line = line;
      sp.file = file(), sp.key = prefix;
      read(t, prefix, sp);
      place(t, prefix, sp, sp.*angle, angle_key);
      if (count > 1 && (sp.x_mm || sp.y_mm || !sp.name.empty()))
        fail(t.get("count"), prefix + ".count", "a group (count > 1) takes no name or position");
      for (int c = 0; c < count; ++c) out.push_back(sp);
    });
  }

  void robots(const toml::node& n) {
    bodies(n, "robots", {"name", "count", "x_mm", "y_mm", "heading_deg", "model"}, &robot_spec::heading_deg,
           "heading_deg", s_.robots, [&](const toml::table& t, const std::string& prefix, robot_spec& r) {
             model(t, prefix, r.model);
             name(t, prefix, "name", r.name);
           });
  }

  void boxes(const toml::node& n) {
    bodies(n, "boxes", {"name", "count", "kind", "x_mm", "y_mm", "angle_deg"}, &box_spec::angle_deg, "angle_deg",
           s_.boxes, [&](const toml::table& t, const std::string& prefix, box_spec& b) {
             name(t, prefix, "name", b.name);
             b.kind = kind(t, prefix);
           });
  }

  void events(const toml::node& n) {
    each_table(n, "events", [&](const toml::table& t, const std::string& prefix, int line) {
      event_spec e;
      e.line = line;
      e.file = file(), e.key = prefix;
      if (!opt_num(t, prefix, "time_s", e.time_s, 0, 1e9)) fail(&t, prefix + ".time_s", "missing");
      std::string act;
      if (!opt_str(t, prefix, "action", act)) fail(&t, prefix + ".action", "missing");
      static const std::map<std::string, event_action> acts{
          {"add_robot", event_action::add_robot},     {"remove_robot", event_action::remove_robot},
          {"break_robot", event_action::break_robot}, {"add_box", event_action::add_box},
          {"remove_box", event_action::remove_box}};
      auto it = acts.find(act);
      if (it == acts.end())
        fail(t.get("action"), prefix + ".action",
             fmt::format("'{}' is not one of add_robot, remove_robot, break_robot, add_box, remove_box", act));
      e.action = it->second;
      switch (e.action) {
        case event_action::add_robot:
          only(t, prefix, {"time_s", "action", "robot", "x_mm", "y_mm", "heading_deg", "model"});
          name(t, prefix, "robot", e.target);
          model(t, prefix, e.robot.model);
          e.robot.line = e.line, e.robot.file = file(), e.robot.key = prefix;
          place(t, prefix, e.robot, e.robot.heading_deg, "heading_deg");
          break;
        case event_action::remove_robot:
        case event_action::break_robot:
          only(t, prefix, {"time_s", "action", "robot"});
          if (!opt_str(t, prefix, "robot", e.target)) fail(&t, prefix + ".robot", "missing: which robot");
          break;
        case event_action::add_box:
          only(t, prefix, {"time_s", "action", "box", "kind", "x_mm", "y_mm", "angle_deg"});
          name(t, prefix, "box", e.target);
          e.box.line = e.line, e.box.file = file(), e.box.key = prefix;
          e.box.kind = kind(t, prefix);
          place(t, prefix, e.box, e.box.angle_deg, "angle_deg");
          break;
        case event_action::remove_box:
          only(t, prefix, {"time_s", "action", "box"});
          if (!opt_str(t, prefix, "box", e.target)) fail(&t, prefix + ".box", "missing: which box");
          break;
      }
      s_.events.push_back(std::move(e));
    });
  }

  void physics(const toml::table& t) {
    auto& p = s_.physics;
    const std::string pre = "physics";
    for (const char* old : retired_physics_keys)
      if (auto* n = t.get(old)) fail(n, fmt::format("physics.{}", old), retired_key_reason("physics.step_s"));
    only(t, pre, physics_key_names());
    for (auto& k : physics_keys) opt_num(t, pre, k.name, p.*(k.m), k.lo, k.hi);
    for (auto& k : robot_keys) opt_num(t, pre, k.name, p.robot.*(k.m), k.lo, k.hi);
    for (auto& k : physics_int_keys) opt_int(t, pre, k.name, p.*(k.m), k.lo, k.hi);
    for (auto& k : physics_switch_keys)
      if (int on = 0; opt_int(t, pre, k.name, on, 0, 1)) p.*(k.m) = on != 0;
    for (auto& k : physics_curve_keys) curve(t, k.x, k.y, (p.robot.*(k.curve)).distance_mm, (p.robot.*(k.curve)).reading);
    // Name the key this table wrote: the other figure may be the robot model's (robots/NAME.toml).
    if (p.robot.wheel_base_mm > p.robot.body_diameter_mm) {
      auto source = [&](const char* model_key) {
        return s_.model.empty() ? std::string("the Khepera's") : fmt::format("{} of robot model '{}'", model_key, s_.model);
      };
      if (auto* n = t.get("wheel_base_mm"))
        fail(n, "physics.wheel_base_mm",
             fmt::format("{:g} mm is wider than the robot, {:g} mm across{}", p.robot.wheel_base_mm,
                         p.robot.body_diameter_mm, t.get("robot_diameter_mm") ? "" : " (" + source("body.diameter_mm") + ")"));
      fail(t.get("robot_diameter_mm") ? t.get("robot_diameter_mm") : &t, "physics.robot_diameter_mm",
           fmt::format("{:g} mm is narrower than the wheel base, {:g} mm ({})", p.robot.body_diameter_mm,
                       p.robot.wheel_base_mm, source("wheels.base_mm")));
    }
  }

  void line(const toml::table& t) {
    auto& l = s_.line;
    const std::string pre = "line";
    only(t, pre, {"contact_mm", "box_ahead_deg", "gap_mm", "heading_deg", "behind_deg", "min_queued", "min_hold_s",
                  "break_s", "side_push_within_s", "side_push_action"});
    opt_num(t, pre, "contact_mm", l.contact_mm, 0, 1000);
    opt_num(t, pre, "box_ahead_deg", l.box_ahead_deg, 0, 180);
    opt_num(t, pre, "gap_mm", l.gap_mm, 0, 1000);
    opt_num(t, pre, "heading_deg", l.heading_deg, 0, 180);
    opt_num(t, pre, "behind_deg", l.behind_deg, 0, 180);
    opt_int(t, pre, "min_queued", l.min_queued, 1, 100000);
    opt_num(t, pre, "min_hold_s", l.min_hold_s, 0, max_time_limit_s);
    opt_num(t, pre, "break_s", l.break_s, 0, max_time_limit_s);
    opt_num(t, pre, "side_push_within_s", l.side_push_within_s, 0, max_time_limit_s);
    if (opt_str(t, pre, "side_push_action", l.side_push_action) && l.side_push_action.empty())
      fail(t.get("side_push_action"), "line.side_push_action", "must name an action");
  }

  void curve(const toml::table& t, std::string_view xk, std::string_view yk, std::vector<double>& xs,
             std::vector<double>& ys) const {
    bool hx = opt_nums(t, "physics", xk, xs), hy = opt_nums(t, "physics", yk, ys);
    if (!hx && !hy) return;
    const toml::node* n = t.get(hx ? xk : yk);
    std::string key = std::string("physics.") + std::string(hx ? xk : yk);
    if (xs.size() != ys.size())
      fail(n, key, fmt::format("{} and {} differ in length ({} vs {})", xk, yk, xs.size(), ys.size()));
    if (xs.size() < 2) fail(n, key, "needs at least 2 points");
    for (std::size_t i = 1; i < xs.size(); ++i)
      if (!(xs[i] > xs[i - 1])) fail(t.get(xk), fmt::format("physics.{}[{}]", xk, i), "distances must increase");
    for (std::size_t i = 0; i < ys.size(); ++i)
      if (ys[i] < 0 || ys[i] > s_.physics.robot.ir_reading_max)
        fail(t.get(yk), fmt::format("physics.{}[{}]", yk, i), fmt::format("reading outside 0..{}", s_.physics.robot.ir_reading_max));
  }

  void read(const toml::table& root, int depth, const fs::path& dir);

 protected:
  std::exception_ptr error(const std::string& message) const override {
    return std::make_exception_ptr(scenario_error(message));
  }

 private:
  scenario& s_;
};

}  // namespace

std::string read_scenario_file(const std::string& path) {
  std::string why;
  auto text = read_whole_file(path, why, max_scenario_bytes);
  if (!text) throw scenario_unreadable(fmt::format("{}: cannot open the scenario file: {}", path, why));
  return std::move(*text);
}

void scenario_reader::read(const toml::table& root, int depth, const fs::path& dir) {
  only(root, "", {"include", "name", "description", "time_limit_s", "seed", "arena", "lamp",
                  "physics", "placement", "line", "robots", "boxes", "events", "model"});
  dir_ = dir;
  std::string inc;
  if (opt_str(root, "", "include", inc)) {
    if (depth >= 8) fail(root.get("include"), "include", "includes nested too deep (a cycle?)");
    fs::path p = fs::path(inc).is_absolute() ? fs::path(inc) : dir / inc;
    std::string text;
    try {
      text = read_scenario_file(p.string());
    } catch (const scenario_error&) {
      fail(root.get("include"), "include", fmt::format("cannot open '{}'", p.string()));
    }
    s_.files.push_back(p.string());
    read_scenario_text(text, p.string(), p.parent_path(), s_, depth + 1);
  }
  std::string own;
  if (model(root, "", own)) {
    // The scenario's own model: the body's physics keys start from it ([physics] may change them).
    s_.physics.robot = s_.models.at(own);
    s_.model = own;
  }
  opt_str(root, "", "name", s_.name);
  opt_str(root, "", "description", s_.description);
  opt_num(root, "", "time_limit_s", s_.time_limit_s, 0.001, max_time_limit_s);
  if (auto* n = root.get("seed")) {
    auto i = n->as_integer();
    if (!i || i->get() < 0) fail(n, "seed", "expected a non-negative integer");
    s_.seed = static_cast<std::uint64_t>(i->get());
  }
  if (auto* n = root.get("arena")) {
    auto& t = table(*n, "arena");
    only(t, "arena", {"width_mm", "height_mm"});
    opt_num(t, "arena", "width_mm", s_.arena.width_mm, 100, 1e6);
    opt_num(t, "arena", "height_mm", s_.arena.height_mm, 100, 1e6);
  }
  if (auto* n = root.get("lamp")) {
    auto& t = table(*n, "lamp");
    only(t, "lamp", {"x_mm", "y_mm", "power_w"});
    opt_num(t, "lamp", "x_mm", s_.lamp.x_mm, -1e7, 1e7);
    opt_num(t, "lamp", "power_w", s_.lamp.power_w, 0.01, 1e5);
    opt_num(t, "lamp", "y_mm", s_.lamp.y_mm, -1e7, 1e7);
  }
  if (auto* n = root.get("physics")) physics(table(*n, "physics"));
  if (auto* n = root.get("placement")) {
    auto& t = table(*n, "placement");
    only(t, "placement", {"clearance_mm", "wall_clearance_mm", "box_goal_clearance_mm", "max_attempts",
                          "start_spread_s", "replace_boxes_at_goal"});
    opt_num(t, "placement", "clearance_mm", s_.placement.clearance_mm, 0, 1e5);
    opt_num(t, "placement", "wall_clearance_mm", s_.placement.wall_clearance_mm, 0, 1e5);
    opt_num(t, "placement", "box_goal_clearance_mm", s_.placement.box_goal_clearance_mm, 0, 1e6);
    opt_int(t, "placement", "max_attempts", s_.placement.max_attempts, 1, 100000000);
    opt_num(t, "placement", "start_spread_s", s_.placement.start_spread_s, 0, 1e6);
    opt_flag(t, "placement", "replace_boxes_at_goal", s_.placement.replace_boxes_at_goal);
  }
  if (auto* n = root.get("line")) line(table(*n, "line"));
  if (auto* n = root.get("robots")) robots(*n);
  if (auto* n = root.get("boxes")) boxes(*n);
  if (auto* n = root.get("events")) events(*n);
}

void read_scenario_text(const std::string& text, const std::string& file, const fs::path& dir, scenario& s,
                        int depth) {
  scenario_reader r(file, s);
  r.read(r.parse(text), depth, dir);
}

void read_physics_flag(const toml::table& t, const std::string& flag, scenario& s) {
  scenario_reader(flag, s, false).physics(t);
}

}  // namespace sbs::sim
