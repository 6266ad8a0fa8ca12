// Scenario files: the shipped ones load and place their bodies; bad ones get file, line, key.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/world.hpp"

using namespace sbs::sim;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "bad.toml");
  } catch (const scenario_error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("every shipped scenario loads and builds a world") {
  int n = 0;
  for (auto& e : std::filesystem::recursive_directory_iterator(SBS_SOURCE_DIR + "/sim/scenarios")) {
    if (e.path().extension() != ".toml" || e.path().stem() == "base" || e.path().stem() == "change-base") continue;
    CAPTURE(e.path().string());
    ++n;
    scenario s = load_scenario(e.path().string());
    CHECK(!s.name.empty());
    if (s.name == "swarm-400" || s.name == "swarm-10k" || s.name == "swarm-100k") {
      CHECK(s.robots.size() == (s.name == "swarm-400" ? 400u : s.name == "swarm-10k" ? 10000u : 100000u));
      // The same density: 0.2475 m^2 per robot, as 4 robots on the paper's table.
      CHECK(s.arena.width_mm * s.arena.height_mm / static_cast<double>(s.robots.size()) == doctest::Approx(247500));
      CHECK(s.boxes.size() == s.robots.size() * 3 / 20);
      continue;  // built by the benchmark
    }
    world w(s, 1);
    CHECK(w.robot_count() >= 1);
    for (std::size_t i = 0; i < w.robot_count(); ++i) {
      auto p = w.robot_pose(i);
      CHECK(p.x_mm > 27.5);
      CHECK(p.x_mm < s.arena.width_mm - 27.5);
    }
  }
  CHECK(n == 25);  // s1..s4, the 12 changes, swarm-400, -10k and -100k, eight-robots/s2 and s3, e-puck/s1..s4
}

TEST_CASE("the paper's situations have the paper's robots and boxes") {
  auto s3 = load_scenario(SBS_SOURCE_DIR + "/sim/scenarios/s3.toml");
  CHECK(s3.robots.size() == 4);
  REQUIRE(s3.boxes.size() == 1);
  CHECK(s3.boxes[0].kind == box_kind::heavy);
  CHECK(s3.arena.width_mm == 1100);  // from base.toml
  auto ch = load_scenario(SBS_SOURCE_DIR + "/sim/scenarios/s1-to-s3.toml");
  world w(ch, 2);
  while (w.time_s() < 121) w.step();
  int robots = 0, heavy = 0, light = 0;
  for (std::size_t i = 0; i < w.robot_count(); ++i) robots += w.state(i) == robot_state::active;
  for (std::size_t j = 0; j < w.box_count(); ++j)
    if (w.box_present(j)) (w.kind(j) == box_kind::heavy ? heavy : light)++;
  CHECK(robots == 4);
  CHECK(heavy == 1);
  CHECK(light == 0);
}

TEST_CASE("random placement is seeded and keeps its clearances") {
  auto s = parse_scenario("[[robots]]\ncount = 4\n[[boxes]]\nkind = \"heavy\"\n", "t.toml");
  world a(s, 11), b(s, 11), c(s, 12);
  CHECK(a.robot_pose(0).x_mm == b.robot_pose(0).x_mm);
  CHECK(a.robot_pose(0).x_mm != c.robot_pose(0).x_mm);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t k = i + 1; k < 4; ++k) {
      auto p = a.robot_pose(i), q = a.robot_pose(k);
      CHECK(std::hypot(p.x_mm - q.x_mm, p.y_mm - q.y_mm) >= 55 + 30 - 1e-9);
    }
  // Too many bodies for the table: a message, not a hang or a crash.
  auto crowded = parse_scenario("[[robots]]\ncount = 500\n", "crowded.toml");
  CHECK_THROWS_WITH_AS(world(crowded, 1), doctest::Contains("could not place"), scenario_error);
}

TEST_CASE("bad scenario files: an error naming file, line and key") {
  CHECK(error_of("[arena]\nwidth_mm = \"wide\"\n") == "bad.toml:2:12: key 'arena.width_mm': expected a number, found a string");
  CHECK(error_of("[[robots]]\n[[robots]]\nx_mm = 100\nheadin_deg = 3\n") ==
        "bad.toml:4:14: key 'robots[1].headin_deg': unknown key");
  CHECK(error_of("[placement]\nstart_spread_s = -1\n") ==
        "bad.toml:2:18: key 'placement.start_spread_s': -1 is out of range [0, 1000000]");
  CHECK(error_of("[placement]\nreplace_boxes_at_goal = 1\n") ==
        "bad.toml:2:25: key 'placement.replace_boxes_at_goal': expected true or false, found an integer");
  CHECK(error_of("[physics]\nsubsteps = 4\n") ==
        "bad.toml:2:12: key 'physics.substeps': no longer a key: the Box2D step is physics.step_s, in seconds (a "
        "whole fraction of the control cycle)");
  CHECK(error_of("[physics]\nmax_substep_travel_mm = 6\n").find("key 'physics.max_substep_travel_mm': no longer a key: "
                                                              "the Box2D step is physics.step_s") != std::string::npos);
  CHECK(error_of("[[robots]]\n[physics]\nstep_s = 0.03\n") ==
        "bad.toml: key 'physics.step_s': the control cycle (0.1 s) must be a whole multiple of step_s (0.03 s)");
  CHECK(error_of("[physics]\nstep_s = 0\n") == "bad.toml:2:10: key 'physics.step_s': 0 is out of range [1e-05, 10]");
  CHECK(error_of("[[boxes]]\nkind = \"medium\"\n") == "bad.toml:2:8: key 'boxes[0].kind': 'medium' is not 'light' or 'heavy'");
  CHECK(error_of("[[events]]\ntime_s = 3\naction = \"remove_robot\"\nrobot = \"ghost\"\n") ==
        "bad.toml:1: key 'events.robot': no robot 'ghost' on the table at 3 s");
  CHECK(error_of("[[events]]\ntime_s = 3\naction = \"explode\"\n").find("bad.toml:3:10: key 'events[0].action'") == 0);
  CHECK(error_of("[arena\nwidth_mm = 3\n").find("bad.toml:1:") == 0);  // TOML syntax, toml++'s message
  CHECK(error_of("[physics]\nproximity_distance_mm = [0, 10, 5]\nproximity_reading = [1023, 500, 0]\n")
            .find("key 'physics.proximity_distance_mm[2]': distances must increase") != std::string::npos);
  CHECK(error_of("[[robots]]\nx_mm = 5000\ny_mm = 100\n").find("position outside the 1100 x 900 mm table") != std::string::npos);
  CHECK(error_of("include = \"nowhere.toml\"\n").find("bad.toml:1:11: key 'include': cannot open") == 0);
  CHECK_THROWS_WITH_AS(load_scenario("/nonexistent/x.toml"), doctest::Contains("/nonexistent/x.toml: cannot open"),
                       scenario_error);
}

TEST_CASE("with replace_boxes_at_goal a box at the goal goes back onto the table") {
  // A light box touching the goal wall (70 mm wide, centre 35 mm from it), a robot far off.
  const std::string text =
      "[[robots]]\nx_mm = 200\ny_mm = 450\nheading_deg = 0\n"
      "[[boxes]]\nkind = \"light\"\nx_mm = 1065\ny_mm = 450\n";
  world kept(parse_scenario(text, "t.toml"), 3);
  kept.step();
  CHECK(kept.box_at_goal(0));
  CHECK(kept.boxes_replaced() == 0);

  world put_back(parse_scenario(text + "[placement]\nreplace_boxes_at_goal = true\n", "t.toml"), 3);
  put_back.step();
  REQUIRE(put_back.box_present(0));
  CHECK_FALSE(put_back.box_at_goal(0));
  CHECK(put_back.boxes_replaced() == 1);
  // Placed like any random box: box_goal_clearance_mm (150) from the goal, 40 mm from the
  // other walls (on its half-diagonal, 49.5 mm), 30 mm from the robot.
  const pose b = put_back.box_pose(0);
  const double half = 0.5 * std::hypot(70.0, 70.0);
  CHECK(b.x_mm + half <= 1100 - 150 + 1e-9);
  CHECK(b.x_mm - half >= 40 - 1e-9);
  CHECK(b.y_mm - half >= 40 - 1e-9);
  CHECK(b.y_mm + half <= 900 - 40 + 1e-9);
  const pose r = put_back.robot_pose(0);
  CHECK(std::hypot(b.x_mm - r.x_mm, b.y_mm - r.y_mm) >= half + 27.5 + 30 - 1e-6);
  // It is pushed and counted again like any box: a second step leaves it alone.
  put_back.step();
  CHECK(put_back.boxes_replaced() == 1);
}

TEST_CASE("a scenario picks a robot model per robot, and a world mixes them") {
  // robots/NAME.toml is found in the scenario's folder or the nearest folder above it.
  const std::string dir = SBS_SOURCE_DIR + "/sim/scenarios";
  const auto s = parse_scenario(R"([[robots]]
name = "k"
x_mm = 200
y_mm = 200
heading_deg = 0
[[robots]]
name = "e"
model = "e-puck"
x_mm = 200
y_mm = 600
heading_deg = 0
[physics]
wheel_speed_noise_relative = 0
)",
                                dir + "/mixed.toml", dir);
  world w(s, 1);
  REQUIRE(w.robot_count() == 2);
  CHECK(w.model(0).name == "khepera");
  CHECK(w.model(1).name == "e-puck");
  CHECK(w.model(1).body_diameter_mm == 70);
  // Both asked for 300 mm/s: the e-puck runs at its limit, 1000 steps/s of 0.1288 mm.
  for (int c = 0; c < 20; ++c) {
    w.robot(0).set_wheel_speeds(300, 300);
    w.robot(1).set_wheel_speeds(300, 300);
    w.step();
  }
  CHECK(w.wheel_command(1)[0] == doctest::Approx(128.8));
  const double k = w.robot_pose(0).x_mm - 200, e = w.robot_pose(1).x_mm - 200;
  CHECK(k == doctest::Approx(300 * 2).epsilon(0.05));
  CHECK(e == doctest::Approx(128.8 * 2).epsilon(0.05));
  // A whole scenario of e-pucks: the top-level model is the scenario's own.
  const auto all = load_scenario(dir + "/e-puck/s3.toml");
  world w3(all, 2);
  for (std::size_t i = 0; i < w3.robot_count(); ++i) CHECK(w3.model(i).name == "e-puck");
  CHECK(all.physics.robot.name == "e-puck");
}

TEST_CASE("a made-up robot model file is a robot of the simulator, no C++ change") {
  const auto dir = std::filesystem::temp_directory_path() / "sbs-sim-made-up-robot";
  std::filesystem::create_directories(dir / "robots");
  std::string mounts;
  for (int k = 0; k < 8; ++k)
    mounts += "[[ir.mounts]]\nx_mm = " + std::to_string(k < 6 ? 40 : -40) + "\ny_mm = " + std::to_string(10 * k - 35) +
              "\nfacing_deg = " + std::to_string(k < 6 ? 60 - 24 * k : 180) + "\nchannel = " + std::to_string(k) + "\n";
  {
    std::ofstream f(dir / "robots" / "wide.toml");
    f << "name = \"wide\"\n[body]\ndiameter_mm = 110\nmass_g = 270\n[wheels]\nbase_mm = 95\ndiameter_mm = 43\n"
         "force_max_n = 0.8\n[speed]\nstep_mm_s = 0.5\nlimit_steps = 400\n[encoders]\nmm_per_pulse = 0.05\n"
         "[serial]\ndialect = \"e-puck\"\nbaud = 115200\n[ir]\nmax_reading = 5000\n"
      << mounts << "[ir.proximity]\ndistance_mm = [0, 10, 100]\nreading = [4500, 3000, 0]\n"
      << "[ir.light]\ndistance_mm = [0, 1000]\nreading = [100, 4000]\ndark_reading = 4500\n";
  }
  const auto s = parse_scenario("[[robots]]\nmodel = \"wide\"\nx_mm = 300\ny_mm = 450\nheading_deg = 0\n"
                                "[physics]\nwheel_speed_noise_relative = 0\n",
                                (dir / "w.toml").string(), dir.string());
  world w(s, 1);
  CHECK(w.model(0).name == "wide");
  CHECK(w.model(0).max_wheel_speed_mm_s == doctest::Approx(200));
  for (int c = 0; c < 10; ++c) {
    w.robot(0).set_wheel_speeds(500, 500);
    w.step();
  }
  CHECK(w.robot_pose(0).x_mm - 300 == doctest::Approx(200).epsilon(0.05));
  // A wall at 55 mm from the centre of a 110 mm robot: it touches, the front sensors see it.
  const auto near_wall = parse_scenario("[[robots]]\nmodel = \"wide\"\nx_mm = 1043\ny_mm = 450\nheading_deg = 0\n",
                                        (dir / "n.toml").string(), dir.string());
  world v(near_wall, 1);
  const auto f = v.robot(0).read_sensors();
  CHECK(f.proximity[2] > 500);
  std::filesystem::remove_all(dir);
}

TEST_CASE("a robot model that cannot be found or read is an error with its place") {
  const std::string dir = SBS_SOURCE_DIR + "/sim/scenarios";
  auto err = [&](const std::string& text) {
    try {
      parse_scenario(text, dir + "/bad.toml", dir);
    } catch (const scenario_error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(err("[[robots]]\nmodel = \"thymio\"\n").find("bad.toml:2:9: key 'robots[0].model': no robot model 'thymio'; looked for `thymio.toml` in:\n  `" +
                                                  dir + "/robots` (the scenario's folder; no such folder)") !=
        std::string::npos);
  CHECK(err("model = \"nowhere/x.toml\"\n").find("key 'model': no robot model file") != std::string::npos);
  CHECK(err("model = 3\n").find("key 'model': expected a string") != std::string::npos);
}

TEST_CASE("the body's [physics] keys set the scenario's robot model, whose defaults are the model's") {
  const sbs::robot_model def;
  const physics_params p;
  CHECK(p.robot.body_mass_g == def.body_mass_g);
  CHECK(p.robot.proximity_curve.reading == def.proximity_curve.reading);
  const auto s = parse_scenario(
      "[physics]\nrobot_mass_g = 90\nwheel_force_max_n = 0.2\nlight_dark_reading = 600\n"
      "proximity_distance_mm = [0, 50]\nproximity_reading = [1000, 0]\n"
      "light_distance_mm = [0, 100]\nlight_reading = [10, 500]\n[[robots]]\n",
      "body.toml");
  const sbs::robot_model& m = s.physics.robot;
  CHECK(m.body_mass_g == 90);
  CHECK(m.wheel_force_max_n == 0.2);
  CHECK(m.light_dark_reading == 600);
  CHECK(m.proximity_curve.distance_mm == std::vector<double>{0, 50});
  CHECK(m.proximity_curve.reading == std::vector<double>{1000, 0});
  CHECK(m.light_curve.distance_mm == std::vector<double>{0, 100});
  CHECK(m.light_curve.reading == std::vector<double>{10, 500});
  const std::string json = physics_json(s.physics);
  CHECK(json.find("\"robot_mass_g\": 90") != std::string::npos);
  CHECK(json.find("\"proximity_reading\": [1000, 0]") != std::string::npos);
}
