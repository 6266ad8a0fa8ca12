// Robot models as data (runtime/robot_model_file.hpp): robots/khepera.toml is exactly the
// built-in defaults, robots/e-puck.toml loads, a robot no C++ knows loads from a file written
// here, and bad files are refused with FILE:LINE:COL and the key.
#include <doctest/doctest.h>

#include <fstream>
#include <string>

#include "runtime/proximity_levels.hpp"
#include "runtime/robot_model_file.hpp"

using namespace sbs;

namespace {

std::string robots_dir() { return std::string(SBS_SOURCE_DIR) + "/robots"; }

// A whole valid file; tests replace one line of it.
const std::string third_robot = R"(name = "thymio-ish"
description = "a made-up robot"
[body]
diameter_mm = 110
mass_g = 270
[wheels]
base_mm = 95
diameter_mm = 43
force_max_n = 0.8
[speed]
step_mm_s = 0.4
limit_steps = 500
[encoders]
mm_per_pulse = 0.05
[serial]
dialect = "e-puck"
baud = 115200
[ir]
max_reading = 5000
[[ir.mounts]]
x_mm = 40
y_mm = 40
facing_deg = 60
channel = 7
[[ir.mounts]]
x_mm = 50
y_mm = 20
facing_deg = 30
channel = 6
[[ir.mounts]]
x_mm = 54
y_mm = 5
facing_deg = 5
channel = 5
[[ir.mounts]]
x_mm = 54
y_mm = -5
facing_deg = -5
channel = 4
[[ir.mounts]]
x_mm = 50
y_mm = -20
facing_deg = -30
channel = 3
[[ir.mounts]]
x_mm = 40
y_mm = -40
facing_deg = -60
channel = 2
[[ir.mounts]]
x_mm = -30
y_mm = -20
facing_deg = 180
channel = 1
[[ir.mounts]]
x_mm = -30
y_mm = 20
facing_deg = 180
channel = 0
[ir.proximity]
distance_mm = [0, 10, 100]
reading = [4500, 3000, 0]
reach_mm = 40
[ir.light]
distance_mm = [0, 1000]
reading = [100, 4000]
dark_reading = 4500
)";

// third_robot with the first line starting with `from` replaced by `to` ("" removes it).
std::string with(const std::string& from, const std::string& to) {
  std::string s = third_robot;
  auto at = s.find("\n" + from);
  REQUIRE(at != std::string::npos);
  auto end = s.find('\n', at + 1);
  s.replace(at + 1, end - at, to.empty() ? "" : to + "\n");
  return s;
}

std::string error_of(const std::string& text) {
  try {
    parse_robot_model(text, "bad.toml");
  } catch (const robot_model_error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("robots/khepera.toml is the built-in Khepera, field by field") {
  const robot_model file = load_robot_model(robots_dir() + "/khepera.toml");
  const robot_model def;
  CHECK(file.name == def.name);
  CHECK(file.body_diameter_mm == def.body_diameter_mm);
  CHECK(file.wheel_base_mm == def.wheel_base_mm);
  CHECK(file.mm_per_pulse == def.mm_per_pulse);
  for (std::size_t i = 0; i < 8; ++i) {
    CAPTURE(i);
    CHECK(file.sensors[i].x_mm == def.sensors[i].x_mm);
    CHECK(file.sensors[i].y_mm == def.sensors[i].y_mm);
    CHECK(file.sensors[i].facing_deg == def.sensors[i].facing_deg);
    CHECK(file.sensor_channels[i] == def.sensor_channels[i]);
  }
  CHECK(file.speed_step_mm_s == def.speed_step_mm_s);
  CHECK(file.max_wheel_speed_mm_s == def.max_wheel_speed_mm_s);
  CHECK(file.max_speed_steps() == 127);
  CHECK(file.control_cycle_s == def.control_cycle_s);
  CHECK(file.ir_reading_max == def.ir_reading_max);
  CHECK(file.default_turn_speed_mm_s == def.default_turn_speed_mm_s);
  CHECK(file.turn_timeout_factor == def.turn_timeout_factor);
  CHECK(file.turn_timeout_extra_s == def.turn_timeout_extra_s);
  CHECK(file.body_mass_g == def.body_mass_g);
  CHECK(file.wheel_diameter_mm == def.wheel_diameter_mm);
  CHECK(file.wheel_force_max_n == def.wheel_force_max_n);
  CHECK(file.proximity_curve.distance_mm == def.proximity_curve.distance_mm);
  CHECK(file.proximity_curve.reading == def.proximity_curve.reading);
  CHECK(file.proximity_reach_mm == def.proximity_reach_mm);
  CHECK(file.proximity_reach_mm == 50);
  CHECK(file.light_curve.distance_mm == def.light_curve.distance_mm);
  CHECK(file.light_curve.reading == def.light_curve.reading);
  CHECK(file.light_dark_reading == def.light_dark_reading);
  CHECK(file.dialect == serial_dialect::khepera);
  CHECK(file.default_baud == 38400);
}

TEST_CASE("robots/e-puck.toml loads with the e-puck's figures") {
  const robot_model m = load_robot_model(robots_dir() + "/e-puck.toml");
  CHECK(m.name == "e-puck");
  CHECK(m.body_diameter_mm == 70);
  CHECK(m.wheel_base_mm == 53);
  CHECK(m.wheel_diameter_mm == 41);
  CHECK(m.body_mass_g == 150);
  CHECK(m.speed_step_mm_s == doctest::Approx(0.1288));
  CHECK(m.max_speed_steps() == 1000);
  CHECK(m.max_wheel_speed_mm_s == doctest::Approx(128.8));
  CHECK(m.mm_per_pulse == doctest::Approx(0.1288));
  CHECK(m.ir_reading_max == 4095);
  CHECK(m.dialect == serial_dialect::epuck);
  CHECK(m.default_baud == 115200);
  // The Khepera's order: 0 is the left sensor (the e-puck's IR5), 3 front right of centre (IR0).
  CHECK(m.sensor_channels == std::array<int, 8>{5, 6, 7, 0, 1, 2, 3, 4});
  CHECK(m.sensors[0].facing_deg == 90);
  CHECK(m.sensors[3].facing_deg == -16);
  // Speeds in mm/s become steps/s, clamped at 1000.
  CHECK(m.speed_steps(64.4) == 500);
  CHECK(m.speed_steps(300) == 1000);
  CHECK(m.speed_steps(-300) == -1000);
  // Its reach is where its curve reads what the Khepera's reads at 50 mm (150 counts).
  CHECK(m.proximity_reach_mm == 35);
  const robot_model k;
  CHECK(curve_reading(k.proximity_curve, k.proximity_reach_mm) == 150);
  CHECK(curve_reading(m.proximity_curve, m.proximity_reach_mm) == doctest::Approx(150).epsilon(0.05));
}

TEST_CASE("a robot no C++ knows loads from its file") {
  const robot_model m = parse_robot_model(third_robot, "third.toml");
  CHECK(m.name == "thymio-ish");
  CHECK(m.body_diameter_mm == 110);
  CHECK(m.wheel_base_mm == 95);
  CHECK(m.max_speed_steps() == 500);
  CHECK(m.max_wheel_speed_mm_s == doctest::Approx(200));
  CHECK(m.speed_steps(100) == 250);
  CHECK(m.sensor_channels == std::array<int, 8>{7, 6, 5, 4, 3, 2, 1, 0});
  CHECK(m.sensors[6].x_mm == -30);
  CHECK(m.proximity_curve.reading == std::vector<double>{4500, 3000, 0});
  CHECK(m.light_dark_reading == 4500);
  CHECK(m.ir_reading_max == 5000);
  CHECK(m.control_cycle_s == 0.1);  // not in the file: the paper's cycle
  CHECK(m.proximity_reach_mm == 40);
}

TEST_CASE("is_robot_model_path: a path, or a name (found by sim/data_dir)") {
  CHECK(!is_robot_model_path("e-puck"));
  CHECK(!is_robot_model_path("khepera"));
  CHECK(!is_robot_model_path(".."));
  CHECK(is_robot_model_path("../secret"));  // a path, as given
  CHECK(is_robot_model_path("my/robot.toml"));
  CHECK(is_robot_model_path("robot.toml"));
}

TEST_CASE("bad robot files: the place and the key") {
  SUBCASE("unknown key") {
    CHECK(error_of(with("mass_g", "mass_kg = 0.27")) ==
          "bad.toml:5:11: key 'body.mass_kg': unknown key (known here: diameter_mm, mass_g)");
  }
  SUBCASE("missing key") {
    CHECK(error_of(with("mass_g", "")) == "bad.toml:3:1: key 'body.mass_g': missing");
  }
  SUBCASE("out of range") {
    CHECK(error_of(with("diameter_mm = 110", "diameter_mm = -3")) ==
          "bad.toml:4:15: key 'body.diameter_mm': -3 is out of range [5, 1000]");
  }
  SUBCASE("wrong type") {
    CHECK(error_of(with("limit_steps", "limit_steps = 500.5")) ==
          "bad.toml:12:15: key 'speed.limit_steps': expected an integer, found a number");
  }
  SUBCASE("unknown dialect") {
    CHECK(error_of(with("dialect", "dialect = \"rs485\"")) ==
          "bad.toml:16:11: key 'serial.dialect': 'rs485' is not 'khepera' or 'e-puck'");
  }
  SUBCASE("a wheel base wider than the body") {
    CHECK(error_of(with("base_mm", "base_mm = 200")) ==
          "bad.toml:7:11: key 'wheels.base_mm': 200 mm is wider than the body, 110 mm across (body.diameter_mm)");
  }
  SUBCASE("a rate the dialect does not talk at") {
    // Refused where it is read, not later by `sbs run --robot` as if a --baud had been given.
    CHECK(error_of(with("baud = 115200", "baud = 12345")) ==
          "bad.toml:17:8: key 'serial.baud': 12345 is not a rate an e-puck talks at (115200)");
    CHECK(error_of(with("dialect = \"e-puck\"", "dialect = \"khepera\"")) ==
          "bad.toml:17:8: key 'serial.baud': 115200 is not a rate a Khepera talks at (9600, 19200 or 38400)");
  }
  SUBCASE("seven mounts") {
    std::string s = third_robot;
    auto at = s.find("[[ir.mounts]]");
    s.erase(at, s.find("[[ir.mounts]]", at + 1) - at);
    CHECK(error_of(s).find("key 'ir.mounts': expected 8 sensors, found 7") != std::string::npos);
  }
  SUBCASE("a channel twice") {
    CHECK(error_of(with("channel = 6", "channel = 7")) ==
          "bad.toml:29:11: key 'ir.mounts[1].channel': channel 7 is already another mount's");
  }
  SUBCASE("a reading above the converter's range") {
    CHECK(error_of(with("reading = [4500", "reading = [4500, 5001, 0]")) ==
          "bad.toml:62:18: key 'ir.proximity.reading[1]': 5001 is out of range [0, 5000]");
  }
  SUBCASE("distances that do not increase") {
    CHECK(error_of(with("distance_mm = [0, 10", "distance_mm = [0, 10, 10]")) ==
          "bad.toml:61:23: key 'ir.proximity.distance_mm[2]': distances must increase");
  }
  SUBCASE("a reach that is missing, negative or where the curve reads 0") {
    CHECK(error_of(with("reach_mm", "")) == "bad.toml:60:1: key 'ir.proximity.reach_mm': missing");
    CHECK(error_of(with("reach_mm", "reach_mm = -5")) ==
          "bad.toml:63:12: key 'ir.proximity.reach_mm': -5 is out of range [0, 1000000]");
    CHECK(error_of(with("reach_mm", "reach_mm = 100")) ==
          "bad.toml:63:12: key 'ir.proximity.reach_mm': 100 mm is beyond the proximity curve, which reads 0 from "
          "100 mm (ir.proximity.distance_mm)");
  }
  SUBCASE("curves of different lengths") {
    CHECK(error_of(with("distance_mm = [0, 1000]", "distance_mm = [0, 500, 1000]")).find(
              "key 'ir.light.distance_mm': distance_mm and reading differ in length (3 vs 2)") != std::string::npos);
  }
  SUBCASE("not TOML") {
    CHECK(error_of("name = \n").rfind("bad.toml:1:", 0) == 0);
  }
  SUBCASE("a missing file") {
    try {
      load_robot_model("/nonexistent/robot.toml");
      FAIL("no error");
    } catch (const robot_model_error& e) {
      CHECK(std::string(e.what()).rfind("/nonexistent/robot.toml: cannot read the robot model: ", 0) == 0);
    }
  }
}
