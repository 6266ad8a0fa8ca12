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

TEST_CASE("a scenario lists the files it read: itself, its includes, its robot models") {
  namespace fs = std::filesystem;
  const std::string file = SBS_SOURCE_DIR + "/tests/scenarios/two-models.toml";
  scenario s = load_scenario(file);
  auto has = [&](const fs::path& p) {
    for (const auto& f : s.files)
      if (fs::equivalent(f, p)) return true;
    return false;
  };
  REQUIRE(!s.files.empty());
  CHECK(s.files.front() == file);
  CHECK(has(SBS_SOURCE_DIR + "/sim/scenarios/base.toml"));
  CHECK(has(SBS_SOURCE_DIR + "/robots/e-puck.toml"));  // the one robot that names a model
  CHECK(s.files.size() == 3);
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
  CHECK_THROWS_WITH_AS(world(crowded, 1), doctest::Contains("crowded.toml:1: key 'robots[0]': could not place robot 'r"),
                       scenario_error);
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
        "bad.toml:1: key 'events[0].robot': no robot 'ghost' on the table at 3 s");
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
  // A static trial refuses it (it would be done at once: "What a careful new user broke").
  CHECK(error_of(text).find("bad.toml:5: key 'boxes[0].x_mm': box 'b1' (light, 70 x 70 mm at 0 deg) starts at the goal") == 0);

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
      << mounts << "[ir.proximity]\ndistance_mm = [0, 10, 100]\nreading = [4500, 3000, 0]\nreach_mm = 50\n"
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

TEST_CASE("a fixed box lies wholly on the table by its turned footprint") {
  const std::string robot = "[[robots]]\nx_mm = 200\ny_mm = 450\n";
  // Through the top-right corner at 45 deg: its centre is on the table, its corners are not.
  CHECK(error_of(robot + "[[boxes]]\nx_mm = 1099\ny_mm = 899\nangle_deg = 45\n") ==
        "bad.toml:4: key 'boxes[0].x_mm': position outside the 1100 x 900 mm table: box 'b1' (light, 70 x 70 mm at "
        "45 deg) spans x = 1049.5 to 1148.5 mm");
  CHECK(error_of(robot + "[[boxes]]\nx_mm = 10\ny_mm = 10\n").find("key 'boxes[0].x_mm': position outside") !=
        std::string::npos);
  // 40 mm from the left wall: square it fits (35 mm half-width), at 45 deg it does not (49.5).
  CHECK(error_of(robot + "[[boxes]]\nx_mm = 40\ny_mm = 700\n") == "(no error)");
  CHECK(error_of(robot + "[[boxes]]\nx_mm = 40\ny_mm = 700\nangle_deg = 45\n").find("key 'boxes[0].x_mm'") !=
        std::string::npos);
  // Only y given (x drawn at random): y is checked by itself; the heavy box by its own size.
  CHECK(error_of(robot + "[[boxes]]\nkind = \"heavy\"\ny_mm = 60\n") ==
        "bad.toml:4: key 'boxes[0].y_mm': position outside the 1100 x 900 mm table: box 'b1' (heavy, 90 x 170 mm at "
        "0 deg) spans y = -25 to 145 mm");
  // An added box too, named by its event.
  CHECK(error_of(robot + "[[events]]\ntime_s = 5\naction = \"add_box\"\nx_mm = 5\ny_mm = 450\n")
            .find("bad.toml:4: key 'events[0].x_mm': position outside") == 0);
}

TEST_CASE("a robot lies wholly on the table by its own model's body") {
  const std::string dir = SBS_SOURCE_DIR + "/sim/scenarios";
  // 30 mm from the wall: a Khepera (27.5 mm radius) fits, an e-puck (35 mm) does not.
  CHECK_NOTHROW(parse_scenario("[[robots]]\nx_mm = 30\ny_mm = 450\n", "ok.toml", dir));
  try {
    parse_scenario("[[robots]]\nmodel = \"e-puck\"\nx_mm = 30\ny_mm = 450\n", "bad.toml", dir);
    FAIL("an e-puck through the wall loaded");
  } catch (const scenario_error& e) {
    CHECK(std::string(e.what()) == "bad.toml:1: key 'robots[0].x_mm': position outside the 1100 x 900 mm table: "
                                   "robot 'r1' (70 mm across) spans x = -5 to 65 mm");
  }
}

TEST_CASE("a box that starts at the goal is an error for a static trial only") {
  const std::string robot = "[[robots]]\nx_mm = 200\ny_mm = 450\n";
  CHECK(error_of(robot + "[[boxes]]\nx_mm = 1060\ny_mm = 450\n") == "(no error)");  // 5 mm short
  CHECK(error_of(robot + "[physics]\ngoal_tolerance_mm = 10\n[[boxes]]\nx_mm = 1060\ny_mm = 450\n")
            .find("bad.toml:6: key 'boxes[0].x_mm': box 'b1' (light, 70 x 70 mm at 0 deg) starts at the goal: its "
                  "right edge at x = 1095 mm is within goal_tolerance_mm = 10 mm") == 0);
  // Turned, its corner reaches the goal.
  CHECK(error_of(robot + "[[boxes]]\nx_mm = 1051.5\ny_mm = 450\nangle_deg = 30\n").find("starts at the goal") !=
        std::string::npos);
  CHECK(error_of(robot + "[placement]\nreplace_boxes_at_goal = true\n[[boxes]]\nx_mm = 1065\ny_mm = 450\n") ==
        "(no error)");
}

TEST_CASE("bodies of fixed pose must not overlap: the message names both tables") {
  const std::string robot = "[[robots]]\nx_mm = 500\ny_mm = 450\n";
  CHECK(error_of(robot + "[[boxes]]\nx_mm = 540\ny_mm = 450\n") ==
        "bad.toml:4: key 'boxes[0]': box 'b1' overlaps robot 'r1' (robots[0], line 1) at their fixed poses: move one of "
        "them");
  CHECK(error_of(robot + "[[boxes]]\nx_mm = 563\ny_mm = 450\n") == "(no error)");  // 0.5 mm apart
  CHECK(error_of(robot + "[[boxes]]\nx_mm = 700\ny_mm = 450\n[[boxes]]\nx_mm = 750\ny_mm = 470\nangle_deg = 30\n")
            .find("bad.toml:7: key 'boxes[1]': box 'b2' overlaps box 'b1' (boxes[0], line 4)") == 0);
}

TEST_CASE("the body checks name an included file's own place, and run again after --physics") {
  const auto dir = sbs_test::make_scratch_dir("sbs-sim-bodies");
  std::ofstream(dir / "inc.toml") << "[[robots]]\nx_mm = 200\ny_mm = 450\n[[boxes]]\nx_mm = 1000\ny_mm = 450\n";
  std::ofstream(dir / "main.toml") << "include = \"inc.toml\"\n[[boxes]]\nx_mm = 1099\ny_mm = 100\n";
  try {
    load_scenario((dir / "main.toml").string());
    FAIL("a box through the goal wall loaded");
  } catch (const scenario_error& e) {
    CHECK(std::string(e.what()).find((dir / "main.toml").string() + ":2: key 'boxes[0].x_mm'") == 0);
  }
  std::ofstream(dir / "main.toml") << "include = \"inc.toml\"\n";
  scenario s = load_scenario((dir / "main.toml").string());
  // A wider light box now reaches the goal wall from its place in inc.toml.
  try {
    apply_physics_overrides(s, {parse_physics_override("light_box_size_x_mm=300")});
    FAIL("a box grown through the wall loaded");
  } catch (const scenario_error& e) {
    CHECK(std::string(e.what()) ==
          (dir / "inc.toml").string() + ":4: key 'boxes[0].x_mm': position outside the 1100 x 900 mm table (with "
          "--physics light_box_size_x_mm=300): box 'b1' (light, 300 x 70 mm at 0 deg) spans x = 850 to 1150 mm");
  }
}

TEST_CASE("random placement puts no box in a wall or at the goal, whatever the clearances") {
  // No clearance from the walls or the goal, a wide goal tolerance, boxes turned 45 deg.
  const auto s = parse_scenario(
      "[[robots]]\ncount = 2\n[[boxes]]\ncount = 12\nangle_deg = 45\n[[boxes]]\ncount = 3\nkind = \"heavy\"\n"
      "[placement]\nwall_clearance_mm = 0\nbox_goal_clearance_mm = 0\nclearance_mm = 0\n"
      "[physics]\ngoal_tolerance_mm = 100\n",
      "t.toml");
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    world w(s, seed);
    for (std::size_t j = 0; j < w.box_count(); ++j) {
      CAPTURE(seed);
      CAPTURE(j);
      const pose b = w.box_pose(j);
      const auto size = w.box_size_mm(j);
      const double a = b.heading_deg * 3.141592653589793 / 180;
      const double ex = 0.5 * (size[0] * std::abs(std::cos(a)) + size[1] * std::abs(std::sin(a)));
      const double ey = 0.5 * (size[0] * std::abs(std::sin(a)) + size[1] * std::abs(std::cos(a)));
      CHECK(b.x_mm - ex >= -1e-3);
      CHECK(b.y_mm - ey >= -1e-3);
      CHECK(b.y_mm + ey <= 900 + 1e-3);
      CHECK_FALSE(w.box_at_goal(j));
    }
  }
}

TEST_CASE("names print on one line: a control character is refused at its key") {
  CHECK(error_of("[[robots]]\nname = \"r\\n1\"\n") ==
        "bad.toml:2:8: key 'robots[0].name': a name must not hold a control character (found 0x0a): names print on "
        "one line");
  CHECK(error_of("[[robots]]\n[[boxes]]\nname = \"b\\t\"\n").find("key 'boxes[0].name'") != std::string::npos);
  CHECK(error_of("[[robots]]\n[[events]]\ntime_s = 1\naction = \"add_robot\"\nrobot = \"x\\u007f\"\n")
            .find("key 'events[0].robot'") != std::string::npos);
  // Commas and quotes are fine: CSV writers quote them.
  CHECK(error_of("[[robots]]\nname = 'r,1 \"q\"'\n") == "(no error)");
}

TEST_CASE("a body narrower than its wheel base names the key the file wrote") {
  const std::string dir = SBS_SOURCE_DIR + "/sim/scenarios";
  auto error_in = [&](const std::string& text) {
    try {
      parse_scenario(text, "bad.toml", dir);
    } catch (const scenario_error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  // The e-puck's 53 mm wheel base comes from its model file: the diameter is what was written.
  CHECK(error_in("model = \"e-puck\"\n[physics]\nrobot_diameter_mm = 40\n[[robots]]\n") ==
        "bad.toml:3:21: key 'physics.robot_diameter_mm': 40 mm is narrower than the wheel base, 53 mm (wheels.base_mm "
        "of robot model 'e-puck')");
  CHECK(error_in("[physics]\nrobot_diameter_mm = 50\n[[robots]]\n") ==
        "bad.toml:2:21: key 'physics.robot_diameter_mm': 50 mm is narrower than the wheel base, 53 mm (the Khepera's)");
  CHECK(error_in("[physics]\nwheel_base_mm = 60\n[[robots]]\n") ==
        "bad.toml:2:17: key 'physics.wheel_base_mm': 60 mm is wider than the robot, 55 mm across (the Khepera's)");
  CHECK(error_in("[physics]\nwheel_base_mm = 60\nrobot_diameter_mm = 58\n[[robots]]\n") ==
        "bad.toml:2:17: key 'physics.wheel_base_mm': 60 mm is wider than the robot, 58 mm across");
  // A flag is named as the flag.
  scenario s = parse_scenario("model = \"e-puck\"\n[[robots]]\n", "ok.toml", dir);
  try {
    apply_physics_overrides(s, {parse_physics_override("robot_diameter_mm=40")});
    FAIL("a 40 mm e-puck was accepted");
  } catch (const scenario_error& e) {
    CHECK(std::string(e.what()) == "--physics robot_diameter_mm=40: key 'physics.robot_diameter_mm': 40 mm is narrower "
                                   "than the wheel base, 53 mm (wheels.base_mm of robot model 'e-puck')");
  }
}

TEST_CASE("the sub-steps while a robot is solved: the fewest of at most solved_step_s") {
  physics_params p;
  CHECK(p.solved_substeps() == 5);  // 12.5 ms in 2.5 ms
  p.step_s = 0.1 / 6;
  CHECK(p.solved_substeps() == 7);  // 16.7 ms in 2.38 ms
  p.step_s = 0.002;
  CHECK(p.solved_substeps() == 1);  // below it: none
  p.step_s = 0.0125;
  p.solved_step_s = 0.0125;
  CHECK(p.solved_substeps() == 1);
}
