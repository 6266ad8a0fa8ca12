// Robot model files: TOML -> sbs::robot_model, every error naming file, line, column and key
// (runtime/toml_reader.hpp, which reads scenario files too). Every fact of the body is
// required: a file that leaves one out would silently get the Khepera's value.
#include "runtime/robot_model_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <toml++/toml.h>

#include "lang/file_reader.hpp"
#include "runtime/proximity_levels.hpp"
#include "runtime/serial_rates.hpp"
#include "runtime/toml_reader.hpp"

namespace sbs {
namespace {

namespace fs = std::filesystem;

/// Reads a robot model file; its errors are robot_model_errors.
class reader : public toml_reader {
 public:
  using toml_reader::toml_reader;

  /// distance_mm and reading of one curve: same length, at least 2 points, distances increasing.
  response_curve curve(const toml::table& t, const std::string& prefix, double max_reading) const {
    response_curve c;
    c.distance_mm = nums(t, prefix, "distance_mm", 0, 1e6);
    c.reading = nums(t, prefix, "reading", 0, max_reading);
    const toml::node* d = t.get("distance_mm");
    if (c.distance_mm.size() != c.reading.size())
      fail(d, toml_key(prefix, "distance_mm"), fmt::format("distance_mm and reading differ in length ({} vs {})",
                                                        c.distance_mm.size(), c.reading.size()));
    if (c.distance_mm.size() < 2) fail(d, toml_key(prefix, "distance_mm"), "needs at least 2 points");
    for (std::size_t i = 1; i < c.distance_mm.size(); ++i)
      if (!(c.distance_mm[i] > c.distance_mm[i - 1]))
        fail(&(*d->as_array())[i], fmt::format("{}.distance_mm[{}]", prefix, i), "distances must increase");
    return c;
  }

  robot_model read(const toml::table& root) const {
    robot_model m;
    only(root, "", {"name", "description", "body", "wheels", "speed", "encoders", "control", "serial", "ir",
                    "controller"}, true);
    m.name = str(root, "", "name");
    if (m.name.empty()) fail(root.get("name"), "name", "must not be empty");
    if (auto* n = root.get("description"); n && !n->is_string())
      fail(n, "description", fmt::format("expected a string, found {}", toml_type_name(*n)));

    auto& body = sub(root, "", "body");
    only(body, "body", {"diameter_mm", "mass_g"}, true);
    m.body_diameter_mm = num(body, "body", "diameter_mm", 5, 1000);
    m.body_mass_g = num(body, "body", "mass_g", 1, 1e5);

    auto& wheels = sub(root, "", "wheels");
    only(wheels, "wheels", {"base_mm", "diameter_mm", "force_max_n"}, true);
    m.wheel_base_mm = num(wheels, "wheels", "base_mm", 1, 1000);
    m.wheel_diameter_mm = num(wheels, "wheels", "diameter_mm", 1, 1000);
    m.wheel_force_max_n = num(wheels, "wheels", "force_max_n", 0, 1000);
    if (m.wheel_base_mm > m.body_diameter_mm)
      fail(wheels.get("base_mm"), "wheels.base_mm",
           fmt::format("{:g} mm is wider than the body, {:g} mm across (body.diameter_mm)", m.wheel_base_mm,
                       m.body_diameter_mm));

    auto& speed = sub(root, "", "speed");
    only(speed, "speed", {"step_mm_s", "limit_steps"}, true);
    // A serial robot counts speeds in whole steps: 0 (not quantized) is for simulation only.
    m.speed_step_mm_s = num(speed, "speed", "step_mm_s", 1e-4, 1000);
    const int limit = integer(need(speed, "speed", "limit_steps"), "speed.limit_steps", 1, 1000000);
    m.max_wheel_speed_mm_s = m.speed_step_mm_s * limit;
    if (m.max_wheel_speed_mm_s > 1e4)
      fail(speed.get("limit_steps"), "speed.limit_steps",
           fmt::format("a limit of {} mm/s is out of range [0, 10000]", m.max_wheel_speed_mm_s));

    auto& enc = sub(root, "", "encoders");
    only(enc, "encoders", {"mm_per_pulse"}, true);
    m.mm_per_pulse = num(enc, "encoders", "mm_per_pulse", 1e-4, 100);

    if (auto* n = root.get("control")) {
      auto& c = table(*n, "control");
      only(c, "control", {"cycle_s"}, true);
      opt_num(c, "control", "cycle_s", m.control_cycle_s, 1e-3, 10);
    }
    if (auto* n = root.get("controller")) {
      auto& c = table(*n, "controller");
      only(c, "controller", {"turn_speed_mm_s", "turn_timeout_factor", "turn_timeout_extra_s"}, true);
      opt_num(c, "controller", "turn_speed_mm_s", m.default_turn_speed_mm_s, 1, 1e4);
      opt_num(c, "controller", "turn_timeout_factor", m.turn_timeout_factor, 1, 100);
      opt_num(c, "controller", "turn_timeout_extra_s", m.turn_timeout_extra_s, 0, 100);
    }

    auto& serial = sub(root, "", "serial");
    only(serial, "serial", {"dialect", "baud"}, true);
    const std::string dialect = str(serial, "serial", "dialect");
    if (dialect == "khepera") m.dialect = serial_dialect::khepera;
    else if (dialect == "e-puck") m.dialect = serial_dialect::epuck;
    else fail(serial.get("dialect"), "serial.dialect", fmt::format("'{}' is not 'khepera' or 'e-puck'", dialect));
    m.default_baud = integer(need(serial, "serial", "baud"), "serial.baud", 300, 4000000);
    // A rate the dialect does not talk at would pass here and fail only at `sbs run --robot`,
    // blaming a --baud the user never gave.
    if (!dialect_baud(m.dialect, m.default_baud))
      fail(serial.get("baud"), "serial.baud",
           fmt::format("{} is not a rate {} talks at ({})", m.default_baud,
                       m.dialect == serial_dialect::epuck ? "an e-puck" : "a Khepera", dialect_bauds_text(m.dialect)));

    auto& ir = sub(root, "", "ir");
    only(ir, "ir", {"max_reading", "mounts", "proximity", "light"}, true);
    m.ir_reading_max = integer(need(ir, "ir", "max_reading"), "ir.max_reading", 1, 65535);
    mounts(ir, m);
    auto& prox = sub(ir, "ir", "proximity");
    only(prox, "ir.proximity", {"distance_mm", "reading", "reach_mm"}, true);
    m.proximity_curve = curve(prox, "ir.proximity", m.ir_reading_max);
    m.proximity_reach_mm = num(prox, "ir.proximity", "reach_mm", 0, 1e6);
    // A reach where the curve reads 0 would count robots the sensors cannot see as near.
    if (const double zero = curve_zero_mm(m.proximity_curve); !(m.proximity_reach_mm < zero))
      fail(prox.get("reach_mm"), "ir.proximity.reach_mm",
           fmt::format("{:g} mm is beyond the proximity curve, which reads 0 from {:g} mm (ir.proximity.distance_mm)",
                       m.proximity_reach_mm, zero));
    auto& light = sub(ir, "ir", "light");
    only(light, "ir.light", {"distance_mm", "reading", "dark_reading"}, true);
    m.light_curve = curve(light, "ir.light", m.ir_reading_max);
    m.light_dark_reading = num(light, "ir.light", "dark_reading", 0, m.ir_reading_max);
    return m;
  }

  /// [[ir.mounts]]: exactly 8, in the runtime's order; `channel` is the robot's own number.
  void mounts(const toml::table& ir, robot_model& m) const {
    auto& n = need(ir, "ir", "mounts");
    auto a = n.as_array();
    if (!a) fail(&n, "ir.mounts", fmt::format("expected an array of tables ([[ir.mounts]]), found {}", toml_type_name(n)));
    if (a->size() != 8) fail(&n, "ir.mounts", fmt::format("expected 8 sensors, found {}", a->size()));
    std::set<int> channels;
    for (std::size_t i = 0; i < 8; ++i) {
      const std::string prefix = fmt::format("ir.mounts[{}]", i);
      auto& t = table((*a)[i], prefix);
      only(t, prefix, {"x_mm", "y_mm", "facing_deg", "channel"}, true);
      auto& s = m.sensors[i];
      s.x_mm = num(t, prefix, "x_mm", -m.body_diameter_mm, m.body_diameter_mm);
      s.y_mm = num(t, prefix, "y_mm", -m.body_diameter_mm, m.body_diameter_mm);
      s.facing_deg = num(t, prefix, "facing_deg", -360, 360);
      m.sensor_channels[i] = static_cast<int>(i);
      if (auto* c = t.get("channel")) {
        m.sensor_channels[i] = integer(*c, prefix + ".channel", 0, 7);
        if (!channels.insert(m.sensor_channels[i]).second)
          fail(c, prefix + ".channel", fmt::format("channel {} is already another mount's", m.sensor_channels[i]));
      } else if (!channels.insert(static_cast<int>(i)).second) {
        fail(&t, prefix + ".channel", fmt::format("missing, and its default {} is already another mount's", i));
      }
    }
  }

 protected:
  std::exception_ptr error(const std::string& message) const override {
    return std::make_exception_ptr(robot_model_error(message));
  }
};

}  // namespace

robot_model parse_robot_model(const std::string& text, const std::string& file) {
  const reader r(file);
  return r.read(r.parse(text));
}

robot_model load_robot_model(const std::string& path) {
  std::string why;
  auto text = read_whole_file(path, why, max_scenario_bytes);
  if (!text) throw robot_model_error(fmt::format("{}: cannot read the robot model: {}", path, why));
  return parse_robot_model(*text, path);
}

bool is_robot_model_path(const std::string& name_or_path) {
  return name_or_path.find('/') != std::string::npos || fs::path(name_or_path).extension() == ".toml";
}

}  // namespace sbs
