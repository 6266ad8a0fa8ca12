// Scenario files: TOML -> sbs::sim::scenario, with every error naming file, line and key.
// An `include` is applied first and the including file's keys then override it, so files are
// read into one struct in order (toml++ does not keep source regions on copied nodes, so the
// trees are never merged).
#include "sim/scenario.hpp"
#include "sim/physics_keys.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "lang/file_reader.hpp"
#include "runtime/robot_model_file.hpp"
#include "runtime/toml_keys.hpp"
#include "sim/data_dir.hpp"

namespace sbs::sim {
namespace {

namespace fs = std::filesystem;

/// The [physics] table's numeric keys: name, member, range (one list: read, override, print).
struct physics_key { std::string_view name; double physics_params::*m; double lo, hi; };
/// The robot model's keys in [physics] (runtime/robot_model.hpp).
struct robot_key { std::string_view name; double robot_model::*m; double lo, hi; };
inline constexpr physics_key physics_keys[] = {
    {"step_s", &physics_params::step_s, 1e-5, 10},
    {"gravity_m_s2", &physics_params::gravity_m_s2, 0.01, 100},
    {"tyre_friction", &physics_params::tyre_friction, 0, 10},
    {"wheel_response_time_s", &physics_params::wheel_response_time_s, 0, 10},
    {"wheel_speed_noise_relative", &physics_params::wheel_speed_noise_relative, 0, 1},
    {"wheel_speed_noise_time_s", &physics_params::wheel_speed_noise_time_s, 0, 1e6},
    {"robot_restitution", &physics_params::robot_restitution, 0, 1},
    {"robot_friction", &physics_params::robot_friction, 0, 10},
    {"light_box_size_x_mm", &physics_params::light_box_size_x_mm, 5, 1e4},
    {"light_box_size_y_mm", &physics_params::light_box_size_y_mm, 5, 1e4},
    {"light_box_mass_g", &physics_params::light_box_mass_g, 0.1, 1e6},
    {"heavy_box_size_x_mm", &physics_params::heavy_box_size_x_mm, 5, 1e4},
    {"heavy_box_size_y_mm", &physics_params::heavy_box_size_y_mm, 5, 1e4},
    {"heavy_box_mass_g", &physics_params::heavy_box_mass_g, 0.1, 1e6},
    {"box_table_friction", &physics_params::box_table_friction, 0, 100},
    {"box_friction", &physics_params::box_friction, 0, 10},
    {"wall_friction", &physics_params::wall_friction, 0, 10},
    {"goal_tolerance_mm", &physics_params::goal_tolerance_mm, 0, 1000},
    {"proximity_ray_half_angle_deg", &physics_params::proximity_ray_half_angle_deg, 0, 89},
    {"proximity_noise_sd", &physics_params::proximity_noise_sd, 0, 1023},
    {"light_noise_relative", &physics_params::light_noise_relative, 0, 1},
};
inline constexpr robot_key robot_keys[] = {
    {"control_cycle_s", &robot_model::control_cycle_s, 1e-3, 10},
    {"robot_diameter_mm", &robot_model::body_diameter_mm, 5, 1000},
    {"wheel_base_mm", &robot_model::wheel_base_mm, 1, 1000},
    {"max_wheel_speed_mm_s", &robot_model::max_wheel_speed_mm_s, 1, 1e4},
    {"encoder_mm_per_pulse", &robot_model::mm_per_pulse, 1e-4, 100},
    {"speed_quantum_mm_s", &robot_model::speed_step_mm_s, 0, 1000},
    {"robot_mass_g", &robot_model::body_mass_g, 1, 1e5},
    {"wheel_force_max_n", &robot_model::wheel_force_max_n, 0, 1000},
    {"light_dark_reading", &robot_model::light_dark_reading, 0, 10000},
};
/// Integer keys: name, member, range.
struct physics_int_key { std::string_view name; int physics_params::*m; int lo, hi; };
inline constexpr physics_int_key physics_int_keys[] = {
    {"velocity_iterations", &physics_params::velocity_iterations, 1, 100},
    {"position_iterations", &physics_params::position_iterations, 0, 100},
    {"robots_outside_solver", &physics_params::robots_outside_solver, 0, 1},
};
/// Curve keys: distances, readings, the robot model's curve they set.
struct physics_curve_key { std::string_view x, y; response_curve robot_model::*curve; };
inline const physics_curve_key physics_curve_keys[] = {
    {"proximity_distance_mm", "proximity_reading", &robot_model::proximity_curve},
    {"light_distance_mm", "light_reading", &robot_model::light_curve},
};

/// The control cycle must be a whole number of Box2D steps.
void check_step(const physics_params& p, const std::string& where) {
  const double n = p.robot.control_cycle_s / p.step_s;
  if (std::round(n) < 1 || std::abs(n - std::round(n)) > 1e-6 * n)
    throw scenario_error(fmt::format("{}: key 'physics.step_s': the control cycle ({} s) must be a whole "
                                     "multiple of step_s ({} s)", where, p.robot.control_cycle_s, p.step_s));
}

/// Keys of an earlier model, whose step was cut by travel: refused with what replaced them.
constexpr const char* retired_physics_keys[] = {"substeps", "max_substep_travel_mm"};
/// Why: `key` is step_s as the place names it (physics.step_s in a file, step_s in a flag).
std::string retired_key_reason(std::string_view key) {
  return fmt::format("no longer a key: the Box2D step is {}, in seconds (a whole fraction of the control cycle)", key);
}

/// Every [physics] key.
const std::set<std::string>& physics_key_names() {
  static const std::set<std::string> names = [] {
    std::set<std::string> n;
    for (auto& k : physics_keys) n.insert(std::string(k.name));
    for (auto& k : robot_keys) n.insert(std::string(k.name));
    for (auto& k : physics_int_keys) n.insert(std::string(k.name));
    for (auto& k : physics_curve_keys) n.insert(std::string(k.x)), n.insert(std::string(k.y));
    return n;
  }();
  return names;
}

/// An override's key is a [physics] key: a retired one says what replaced it.
void check_override_key(const physics_override& o) {
  const std::string flag = fmt::format("--physics {}={}", o.key, o.value);
  for (const char* old : retired_physics_keys)
    if (o.key == old) throw scenario_error(fmt::format("{}: '{}' is {}", flag, o.key, retired_key_reason("step_s")));
  if (!physics_key_names().count(o.key))
    throw scenario_error(fmt::format("{}: unknown key '{}' (the [physics] keys are in docs/simulator.md)", flag, o.key));
}

/// Reads one file's tables into a scenario, throwing with place and key.
class reader {
 public:
  reader(std::string file, scenario& s, bool lines = true) : file_(std::move(file)), s_(s), lines_(lines) {}
  fs::path dir_ = ".";  ///< the file's folder: `model` paths and robots/ are looked up from it

  [[noreturn]] void fail(const toml::node* n, const std::string& key, const std::string& msg) const {
    int line = 0, col = 0;
    if (n) {
      line = static_cast<int>(n->source().begin.line);
      col = static_cast<int>(n->source().begin.column);
    }
    if (line > 0 && lines_)
      throw scenario_error(fmt::format("{}:{}:{}: key '{}': {}", file_, line, col, key, msg));
    throw scenario_error(fmt::format("{}: key '{}': {}", file_, key, msg));
  }

  /// Every key of t must be in `allowed`; catches misspelt keys that would silently default.
  void only(const toml::table& t, const std::string& prefix,
            std::initializer_list<std::string_view> allowed) const {
    for (auto&& [k, v] : t) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end())
        fail(&v, toml_key(prefix, k.str()), "unknown key");
    }
  }
  void only(const toml::table& t, const std::string& prefix, const std::set<std::string>& allowed) const {
    for (auto&& [k, v] : t)
      if (!allowed.count(std::string(k.str()))) fail(&v, toml_key(prefix, k.str()), "unknown key");
  }

  double number(const toml::node& n, const std::string& key) const {
    if (auto i = n.as_integer()) return static_cast<double>(i->get());
    if (auto f = n.as_floating_point()) {
      double v = f->get();
      if (!std::isfinite(v)) fail(&n, key, "must be a finite number");
      return v;
    }
    fail(&n, key, fmt::format("expected a number, found {}", toml_type_name(n)));
  }

  /// Reads key `k` of `t` into `out` when present, checking lo <= v <= hi.
  bool num(const toml::table& t, const std::string& prefix, std::string_view k, double& out,
           double lo = -1e300, double hi = 1e300) const {
    auto* n = t.get(k);
    if (!n) return false;
    std::string key = toml_key(prefix, k);
    double v = number(*n, key);
    if (v < lo || v > hi) fail(n, key, fmt::format("{} is out of range [{}, {}]", v, lo, hi));
    out = v;
    return true;
  }
  bool opt_num(const toml::table& t, const std::string& prefix, std::string_view k,
               std::optional<double>& out, double lo = -1e300, double hi = 1e300) const {
    double v = 0;
    if (!num(t, prefix, k, v, lo, hi)) return false;
    out = v;
    return true;
  }
  bool integer(const toml::table& t, const std::string& prefix, std::string_view k, int& out,
               int lo, int hi) const {
    auto* n = t.get(k);
    if (!n) return false;
    std::string key = toml_key(prefix, k);
    auto i = n->as_integer();
    if (!i) fail(n, key, fmt::format("expected an integer, found {}", toml_type_name(*n)));
    if (i->get() < lo || i->get() > hi)
      fail(n, key, fmt::format("{} is out of range [{}, {}]", i->get(), lo, hi));
    out = static_cast<int>(i->get());
    return true;
  }
  bool flag(const toml::table& t, const std::string& prefix, std::string_view k, bool& out) const {
    auto* n = t.get(k);
    if (!n) return false;
    auto b = n->as_boolean();
    if (!b) fail(n, toml_key(prefix, k), fmt::format("expected true or false, found {}", toml_type_name(*n)));
    out = b->get();
    return true;
  }
  bool str(const toml::table& t, const std::string& prefix, std::string_view k, std::string& out) const {
    auto* n = t.get(k);
    if (!n) return false;
    auto s = n->as_string();
    if (!s) fail(n, toml_key(prefix, k), fmt::format("expected a string, found {}", toml_type_name(*n)));
    out = s->get();
    return true;
  }
  bool numbers(const toml::table& t, const std::string& prefix, std::string_view k,
               std::vector<double>& out) const {
    auto* n = t.get(k);
    if (!n) return false;
    std::string key = toml_key(prefix, k);
    auto a = n->as_array();
    if (!a) fail(n, key, fmt::format("expected an array of numbers, found {}", toml_type_name(*n)));
    std::vector<double> v;
    for (std::size_t i = 0; i < a->size(); ++i) v.push_back(number((*a)[i], fmt::format("{}[{}]", key, i)));
    out = std::move(v);
    return true;
  }
  const toml::table& table(const toml::node& n, const std::string& key) const {
    auto t = n.as_table();
    if (!t) fail(&n, key, fmt::format("expected a table, found {}", toml_type_name(n)));
    return *t;
  }

  /// A robot's or box's name: printable, so that every message, trace and table shows it
  /// on one line (CSV writers quote the commas and quotes it may hold, lang/csv.hpp).
  bool name(const toml::table& t, const std::string& prefix, std::string_view k, std::string& out) const {
    if (!str(t, prefix, k, out)) return false;
    for (unsigned char c : out)
      if (c < 0x20 || c == 0x7f)
        fail(t.get(k), toml_key(prefix, k),
             fmt::format("a name must not hold a control character (found {:#04x}): names print on one line", c));
    return true;
  }

  box_kind kind(const toml::table& t, const std::string& prefix) const {
    std::string k = "light";
    str(t, prefix, "kind", k);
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
    if (!str(t, prefix, "model", out)) return false;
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

  void robots(const toml::node& n) {
    auto a = n.as_array();
    if (!a) fail(&n, "robots", "expected an array of tables ([[robots]])");
    for (std::size_t i = 0; i < a->size(); ++i) {
      std::string prefix = fmt::format("robots[{}]", i);
      auto& t = table((*a)[i], prefix);
      only(t, prefix, {"name", "count", "x_mm", "y_mm", "heading_deg", "model"});
      int count = 1;
      integer(t, prefix, "count", count, 1, 100000);
      robot_spec r;
      model(t, prefix, r.model);
      r.line = static_cast<int>(t.source().begin.line);
      r.file = file_, r.key = prefix;
      name(t, prefix, "name", r.name);
      place(t, prefix, r, r.heading_deg, "heading_deg");
      if (count > 1 && (r.x_mm || r.y_mm || !r.name.empty()))
        fail(t.get("count"), prefix + ".count", "a group (count > 1) takes no name or position");
      for (int c = 0; c < count; ++c) s_.robots.push_back(r);
    }
  }

  void boxes(const toml::node& n) {
    auto a = n.as_array();
    if (!a) fail(&n, "boxes", "expected an array of tables ([[boxes]])");
    for (std::size_t i = 0; i < a->size(); ++i) {
      std::string prefix = fmt::format("boxes[{}]", i);
      auto& t = table((*a)[i], prefix);
      only(t, prefix, {"name", "count", "kind", "x_mm", "y_mm", "angle_deg"});
      int count = 1;
      integer(t, prefix, "count", count, 1, 100000);
      box_spec b;
      b.line = static_cast<int>(t.source().begin.line);
      b.file = file_, b.key = prefix;
      name(t, prefix, "name", b.name);
      b.kind = kind(t, prefix);
      place(t, prefix, b, b.angle_deg, "angle_deg");
      if (count > 1 && (b.x_mm || b.y_mm || !b.name.empty()))
        fail(t.get("count"), prefix + ".count", "a group (count > 1) takes no name or position");
      for (int c = 0; c < count; ++c) s_.boxes.push_back(b);
    }
  }

  void events(const toml::node& n) {
    auto a = n.as_array();
    if (!a) fail(&n, "events", "expected an array of tables ([[events]])");
    for (std::size_t i = 0; i < a->size(); ++i) {
      std::string prefix = fmt::format("events[{}]", i);
      auto& t = table((*a)[i], prefix);
      event_spec e;
      e.line = static_cast<int>(t.source().begin.line);
      e.file = file_, e.key = prefix;
      if (!num(t, prefix, "time_s", e.time_s, 0, 1e9)) fail(&t, prefix + ".time_s", "missing");
      std::string act;
      if (!str(t, prefix, "action", act)) fail(&t, prefix + ".action", "missing");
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
          e.robot.line = e.line, e.robot.file = file_, e.robot.key = prefix;
          place(t, prefix, e.robot, e.robot.heading_deg, "heading_deg");
          break;
        case event_action::remove_robot:
        case event_action::break_robot:
          only(t, prefix, {"time_s", "action", "robot"});
          if (!str(t, prefix, "robot", e.target)) fail(&t, prefix + ".robot", "missing: which robot");
          break;
        case event_action::add_box:
          only(t, prefix, {"time_s", "action", "box", "kind", "x_mm", "y_mm", "angle_deg"});
          name(t, prefix, "box", e.target);
          e.box.line = e.line, e.box.file = file_, e.box.key = prefix;
          e.box.kind = kind(t, prefix);
          place(t, prefix, e.box, e.box.angle_deg, "angle_deg");
          break;
        case event_action::remove_box:
          only(t, prefix, {"time_s", "action", "box"});
          if (!str(t, prefix, "box", e.target)) fail(&t, prefix + ".box", "missing: which box");
          break;
      }
      s_.events.push_back(std::move(e));
    }
  }

  void physics(const toml::table& t) {
    auto& p = s_.physics;
    const std::string pre = "physics";
    for (const char* old : retired_physics_keys)
      if (auto* n = t.get(old)) fail(n, fmt::format("physics.{}", old), retired_key_reason("physics.step_s"));
    only(t, pre, physics_key_names());
    for (auto& k : physics_keys) num(t, pre, k.name, p.*(k.m), k.lo, k.hi);
    for (auto& k : robot_keys) num(t, pre, k.name, p.robot.*(k.m), k.lo, k.hi);
    for (auto& k : physics_int_keys) integer(t, pre, k.name, p.*(k.m), k.lo, k.hi);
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
    num(t, pre, "contact_mm", l.contact_mm, 0, 1000);
    num(t, pre, "box_ahead_deg", l.box_ahead_deg, 0, 180);
    num(t, pre, "gap_mm", l.gap_mm, 0, 1000);
    num(t, pre, "heading_deg", l.heading_deg, 0, 180);
    num(t, pre, "behind_deg", l.behind_deg, 0, 180);
    integer(t, pre, "min_queued", l.min_queued, 1, 100000);
    num(t, pre, "min_hold_s", l.min_hold_s, 0, max_time_limit_s);
    num(t, pre, "break_s", l.break_s, 0, max_time_limit_s);
    num(t, pre, "side_push_within_s", l.side_push_within_s, 0, max_time_limit_s);
    if (str(t, pre, "side_push_action", l.side_push_action) && l.side_push_action.empty())
      fail(t.get("side_push_action"), "line.side_push_action", "must name an action");
  }

  void curve(const toml::table& t, std::string_view xk, std::string_view yk, std::vector<double>& xs,
             std::vector<double>& ys) const {
    bool hx = numbers(t, "physics", xk, xs), hy = numbers(t, "physics", yk, ys);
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

 private:
  std::string file_;
  scenario& s_;
  bool lines_ = true;  ///< messages give line:col (false: the text is a command-line flag's)
};

std::string read_text(const std::string& path) {
  std::string why;
  auto text = read_whole_file(path, why, max_scenario_bytes);
  if (!text) throw scenario_unreadable(fmt::format("{}: cannot open the scenario file: {}", path, why));
  return std::move(*text);
}

void apply(const std::string& text, const std::string& file, const fs::path& dir, scenario& s, int depth);

void reader::read(const toml::table& root, int depth, const fs::path& dir) {
  only(root, "", {"include", "name", "description", "time_limit_s", "seed", "arena", "lamp",
                  "physics", "placement", "line", "robots", "boxes", "events", "model"});
  dir_ = dir;
  std::string inc;
  if (str(root, "", "include", inc)) {
    if (depth >= 8) fail(root.get("include"), "include", "includes nested too deep (a cycle?)");
    fs::path p = fs::path(inc).is_absolute() ? fs::path(inc) : dir / inc;
    std::string text;
    try {
      text = read_text(p.string());
    } catch (const scenario_error&) {
      fail(root.get("include"), "include", fmt::format("cannot open '{}'", p.string()));
    }
    s_.files.push_back(p.string());
    apply(text, p.string(), p.parent_path(), s_, depth + 1);
  }
  std::string own;
  if (model(root, "", own)) {
    // The scenario's own model: the body's physics keys start from it ([physics] may change them).
    s_.physics.robot = s_.models.at(own);
    s_.model = own;
  }
  str(root, "", "name", s_.name);
  str(root, "", "description", s_.description);
  num(root, "", "time_limit_s", s_.time_limit_s, 0.001, max_time_limit_s);
  if (auto* n = root.get("seed")) {
    auto i = n->as_integer();
    if (!i || i->get() < 0) fail(n, "seed", "expected a non-negative integer");
    s_.seed = static_cast<std::uint64_t>(i->get());
  }
  if (auto* n = root.get("arena")) {
    auto& t = table(*n, "arena");
    only(t, "arena", {"width_mm", "height_mm"});
    num(t, "arena", "width_mm", s_.arena.width_mm, 100, 1e6);
    num(t, "arena", "height_mm", s_.arena.height_mm, 100, 1e6);
  }
  if (auto* n = root.get("lamp")) {
    auto& t = table(*n, "lamp");
    only(t, "lamp", {"x_mm", "y_mm", "power_w"});
    num(t, "lamp", "x_mm", s_.lamp.x_mm, -1e7, 1e7);
    num(t, "lamp", "power_w", s_.lamp.power_w, 0.01, 1e5);
    num(t, "lamp", "y_mm", s_.lamp.y_mm, -1e7, 1e7);
  }
  if (auto* n = root.get("physics")) physics(table(*n, "physics"));
  if (auto* n = root.get("placement")) {
    auto& t = table(*n, "placement");
    only(t, "placement", {"clearance_mm", "wall_clearance_mm", "box_goal_clearance_mm", "max_attempts",
                          "start_spread_s", "replace_boxes_at_goal"});
    num(t, "placement", "clearance_mm", s_.placement.clearance_mm, 0, 1e5);
    num(t, "placement", "wall_clearance_mm", s_.placement.wall_clearance_mm, 0, 1e5);
    num(t, "placement", "box_goal_clearance_mm", s_.placement.box_goal_clearance_mm, 0, 1e6);
    integer(t, "placement", "max_attempts", s_.placement.max_attempts, 1, 100000000);
    num(t, "placement", "start_spread_s", s_.placement.start_spread_s, 0, 1e6);
    flag(t, "placement", "replace_boxes_at_goal", s_.placement.replace_boxes_at_goal);
  }
  if (auto* n = root.get("line")) line(table(*n, "line"));
  if (auto* n = root.get("robots")) robots(*n);
  if (auto* n = root.get("boxes")) boxes(*n);
  if (auto* n = root.get("events")) events(*n);
}

void apply(const std::string& text, const std::string& file, const fs::path& dir, scenario& s, int depth) {
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    throw scenario_error(fmt::format("{}:{}:{}: {}", file, e.source().begin.line,
                                     e.source().begin.column, e.description()));
  }
  reader r(file, s);
  r.read(root, depth, dir);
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
  apply(text, name, fs::path(base_dir), s, 0);
  s.path = "";
  if (s.name.empty()) s.name = fs::path(name).stem().string();
  check(s, name);
  return s;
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

scenario load_scenario(const std::string& path) {
  std::string text = read_text(path);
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
    reader(flag, s, false).physics(t);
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
