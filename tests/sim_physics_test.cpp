// Physical facts of the simulated arena (sim/world.hpp): pushing, stalling (AS-2),
// cooperation on a heavy box, walls that hold, events, determinism.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "sim/rng.hpp"
#include "sim/world.hpp"

using namespace sbs::sim;

namespace {

/// One robot at (x, y) facing +x, and a box `kind` at (bx, 450).
std::string pusher(const char* kind, double bx = 400, std::string robots = "[[robots]]\nx_mm = 300\ny_mm = 450\nheading_deg = 0\n") {
  return robots + "[[boxes]]\nkind = \"" + kind + "\"\nx_mm = " + std::to_string(bx) + "\ny_mm = 450\n";
}

/// Drives every robot straight at `speed` for `seconds`.
void drive(world& w, double seconds, double speed = 100) {
  const int cycles = static_cast<int>(std::lround(seconds / w.cycle_s()));
  for (int c = 0; c < cycles; ++c) {
    for (std::size_t i = 0; i < w.robot_count(); ++i) {
      w.robot(i).read_sensors();
      w.robot(i).set_wheel_speeds(speed, speed);
    }
    w.step();
  }
}

}  // namespace

TEST_CASE("a robot driving into a light box pushes it") {
  world w(parse_scenario(pusher("light"), "t.toml"), 1);
  drive(w, 5);
  // 5 s at 104 mm/s (100 quantized to 8 mm/s steps) less the 37 mm gap: ~480 mm.
  CHECK(w.box_pose(0).x_mm - 400 > 400);
  CHECK(std::abs(w.box_pose(0).y_mm - 450) < 20);
  CHECK(w.robot_pose(0).x_mm > 700);
}

TEST_CASE("a robot driving into a heavy box stalls and its encoders stop (AS-2)") {
  world w(parse_scenario(pusher("heavy"), "t.toml"), 1);
  drive(w, 1);  // reaches the box (27 mm gap) and pushes
  auto before = w.robot(0).read_sensors().encoders;
  const double box_before = w.box_pose(0).x_mm;
  // The stall shows within a few cycles: over 3 cycles the wheels turn less than 1 mm.
  drive(w, 0.3);
  auto after = w.robot(0).read_sensors().encoders;
  CHECK(std::abs(after[0] - before[0]) < 12);
  CHECK(std::abs(after[1] - before[1]) < 12);
  drive(w, 5);
  CHECK(std::abs(w.box_pose(0).x_mm - box_before) < 2);
  CHECK(w.robot_pose(0).x_mm < 332);  // never got past the box face (355 - 27.5, and the impact's 2-3 mm)
  // Yet the servo was pushing: the same command in free space makes ~125 pulses a cycle.
  CHECK(w.wheel_command(0)[0] > 90);
}

TEST_CASE("the encoders count the real wheel travel in free space") {
  // Ideal wheels: with speed noise the two wheels differ and the path bends, so a wheel's
  // travel is no longer the body's x travel (the encoders still count it; noise is tested in
  // sim_wheel_light_test.cpp).
  world w(parse_scenario("[physics]\nwheel_speed_noise_relative = 0\n[[robots]]\nx_mm = 200\ny_mm = 450\nheading_deg = 0\n", "t.toml"), 1);
  drive(w, 1);
  auto e0 = w.robot(0).read_sensors().encoders;
  const double x0 = w.robot_pose(0).x_mm;
  drive(w, 2);
  auto e1 = w.robot(0).read_sensors().encoders;
  const double travelled = w.robot_pose(0).x_mm - x0;
  CHECK(travelled == doctest::Approx(208).epsilon(0.02));  // 2 s at 104 mm/s
  CHECK((e1[0] - e0[0]) * 0.08 == doctest::Approx(travelled).epsilon(0.01));
  CHECK((e1[1] - e0[1]) * 0.08 == doctest::Approx(travelled).epsilon(0.01));
  // Turning on the spot: the wheels count opposite ways, and the heading changes.
  const double h0 = w.robot_pose(0).heading_deg;
  for (int c = 0; c < 10; ++c) {
    w.robot(0).set_wheel_speeds(-40, 40);
    w.step();
  }
  auto e2 = w.robot(0).read_sensors().encoders;
  CHECK(e2[0] - e1[0] < -300);
  CHECK(e2[1] - e1[1] > 300);
  // 1 s at 40 mm/s per wheel around a 53 mm base: 80/53 rad = 86 deg (minus the spin-up).
  CHECK(w.robot_pose(0).heading_deg - h0 == doctest::Approx(86).epsilon(0.1));
}

TEST_CASE("two robots side by side move the heavy box; one alone does not") {
  const std::string two =
      "[[robots]]\nx_mm = 300\ny_mm = 410\nheading_deg = 0\n"
      "[[robots]]\nx_mm = 300\ny_mm = 490\nheading_deg = 0\n";
  // With the wheels' speed noise, over six seeds: the box moves. (Driving open-loop, the
  // robots' drift can turn the box until they slide off it; each seed gets it 300 mm on.)
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    CAPTURE(seed);
    world w(parse_scenario(pusher("heavy", 400, two), "t.toml"), seed);
    drive(w, 5);
    CHECK(w.box_pose(0).x_mm - 400 > 300);
  }
  // With ideal wheels the push is straight, and pushed on to the goal wall the box is at the goal.
  world w(parse_scenario(pusher("heavy", 400, two) + "[physics]\nwheel_speed_noise_relative = 0\n", "t.toml"), 1);
  drive(w, 5);
  CHECK(w.box_pose(0).x_mm - 400 > 300);
  CHECK(std::abs(w.box_pose(0).heading_deg) < 10);
  drive(w, 8);
  CHECK(w.box_at_goal(0));
  CHECK(w.all_boxes_at_goal());
}

TEST_CASE("a robot driving into a wall stops, its encoders too") {
  world w(parse_scenario("[[robots]]\nx_mm = 1000\ny_mm = 450\nheading_deg = 0\n", "t.toml"), 1);
  drive(w, 2);
  auto a = w.robot(0).read_sensors().encoders;
  drive(w, 1);
  auto b = w.robot(0).read_sensors().encoders;
  CHECK(std::abs(b[0] - a[0]) < 5);
  CHECK(w.robot_pose(0).x_mm == doctest::Approx(1100 - 27.5).epsilon(0.002));
  CHECK(w.robot(0).read_sensors().proximity[2] > 900);
}

TEST_CASE("a robot pressed into a wall at a slant stalls: it does not skid along it (AS-2)") {
  // 45 deg into the bottom wall, 60 mm/s on both wheels: without the wheels' grip the contact
  // slid it along the wall at ~80 mm/s with its wheels turning, and the recognizer took the
  // wall for a pushable box. Nearer the square it stalls all the more.
  for (double heading : {-45.0, -135.0, -60.0, -90.0}) {
    CAPTURE(heading);
    world w(parse_scenario("[[robots]]\nx_mm = 550\ny_mm = 80\nheading_deg = " + std::to_string(heading) + "\n",
                           "t.toml"),
            1);
    drive(w, 3, 60);
    const auto before = w.robot_pose(0);
    const auto a = w.robot(0).read_sensors().encoders;
    drive(w, 2, 60);
    const auto after = w.robot(0).read_sensors().encoders;
    const auto p = w.robot_pose(0);
    CHECK(p.y_mm == doctest::Approx(27.5).epsilon(0.05));
    CHECK(std::abs(p.x_mm - before.x_mm) < 5);                // not along the wall
    // The wheels do not both advance (a shallow one may turn square to the wall, its wheels
    // counting opposite ways): under 30 pulses (2.4 mm) of common travel in 2 s.
    CHECK(std::abs((after[0] - a[0]) + (after[1] - a[1])) / 2 < 30);
  }
}

TEST_CASE("a robot driven into a wall at a shallow slant slides along it") {
  // 20 deg into the bottom wall: the motors' push along the wall (0.28 N) is more than the
  // tyres' sideways hold (0.17 N) and the wall's friction give back, so it slides, its wheels
  // turning, as a real robot scrapes along a wall (the tyres' friction circle, tyre_friction).
  world w(parse_scenario("[[robots]]\nx_mm = 550\ny_mm = 80\nheading_deg = -20\n", "t.toml"), 1);
  drive(w, 3, 60);
  const auto before = w.robot_pose(0);
  drive(w, 2, 60);
  CHECK(w.robot_pose(0).x_mm - before.x_mm > 50);
  CHECK(w.robot_pose(0).y_mm == doctest::Approx(27.5).epsilon(0.05));
}

TEST_CASE("no body leaves the table in an hour of random driving") {
  // 4 robots, a light and a heavy box, random poses; each robot picks a random command every
  // 2 s, sometimes at full speed (1016 mm/s) straight into whatever is in front.
  scenario s = parse_scenario(
      "time_limit_s = 3600\n[[robots]]\ncount = 4\n[[boxes]]\nkind = \"light\"\n[[boxes]]\nkind = \"heavy\"\n",
      "t.toml");
  // Contacts are discrete: a body may sink into a wall before it is pushed back (at most about
  // the travel of one step at full speed, 1016 mm/s x step_s; measured at 20 ms: robots 18.2 mm,
  // box corners 17.2 mm over seeds 1-4), never through.
  const double robot_sink_mm = 1016 * s.physics.step_s + 2, box_out_mm = robot_sink_mm;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    CAPTURE(seed);
    world w(s, seed);
    rng r(99);
    int sunk = 0, outside = 0;
    std::array<std::array<double, 2>, 4> cmd{};
    while (!w.time_up()) {
      const bool pick = static_cast<long>(std::lround(w.time_s() * 10)) % 20 == 0;
      for (std::size_t i = 0; i < w.robot_count(); ++i) {
        if (pick) {
          const double top = r.uniform() < 0.2 ? 1016 : 200;
          cmd[i] = {r.uniform(-top, top), r.uniform(-top, top)};
          if (r.uniform() < 0.5) cmd[i][1] = cmd[i][0];
        }
        w.robot(i).set_wheel_speeds(cmd[i][0], cmd[i][1]);
      }
      w.step();
      const double lo = 27.5 - robot_sink_mm;
      for (std::size_t i = 0; i < w.robot_count(); ++i) {
        auto p = w.robot_pose(i);
        if (p.x_mm < lo || p.x_mm > 1100 - lo || p.y_mm < lo || p.y_mm > 900 - lo) ++sunk;
        if (p.x_mm < 0 || p.x_mm > 1100 || p.y_mm < 0 || p.y_mm > 900) ++outside;
      }
      for (std::size_t j = 0; j < w.box_count(); ++j) {
        auto p = w.box_pose(j);
        auto size = w.box_size_mm(j);
        if (p.x_mm < 0 || p.x_mm > 1100 || p.y_mm < 0 || p.y_mm > 900) ++outside;
        const double a = p.heading_deg * 3.141592653589793 / 180;
        for (int cx = -1; cx <= 1; cx += 2)
          for (int cy = -1; cy <= 1; cy += 2) {
            const double x = p.x_mm + cx * size[0] / 2 * std::cos(a) - cy * size[1] / 2 * std::sin(a);
            const double y = p.y_mm + cx * size[0] / 2 * std::sin(a) + cy * size[1] / 2 * std::cos(a);
            if (x < -box_out_mm || x > 1100 + box_out_mm || y < -box_out_mm || y > 900 + box_out_mm) ++sunk;
          }
      }
    }
    CHECK(w.time_s() == doctest::Approx(3600));
    CHECK(outside == 0);
    CHECK(sunk == 0);
  }
}

TEST_CASE("same scenario and seed give the same run, bit for bit; another seed another") {
  auto run = [](std::uint64_t seed) {
    world w(parse_scenario("[[robots]]\ncount = 4\n[[boxes]]\nkind = \"heavy\"\n[[boxes]]\nkind = \"light\"\n"
                           "[[events]]\ntime_s = 5\naction = \"add_robot\"\n",
                           "t.toml"),
            seed);
    std::uint64_t sensors = 0;
    for (int c = 0; c < 300; ++c) {
      for (std::size_t i = 0; i < w.robot_count(); ++i) {
        auto f = w.robot(i).read_sensors();
        // A reactive wander: turn away from what the front sensors see.
        const int front = f.proximity[2] + f.proximity[3];
        sensors = sensors * 31 + static_cast<std::uint64_t>(front + f.light[0]);
        if (front > 400)
          w.robot(i).set_wheel_speeds(-60, 60);
        else
          w.robot(i).set_wheel_speeds(120, 100);
      }
      w.step();
    }
    return std::pair{w.state_hash(), sensors};
  };
  auto a = run(3), b = run(3), c = run(4);
  CHECK(a.first == b.first);
  CHECK(a.second == b.second);
  CHECK(a.first != c.first);
}

TEST_CASE("timed events add, break and remove robots and boxes") {
  world w(parse_scenario(
              "[[robots]]\nname = \"a\"\nx_mm = 200\ny_mm = 200\nheading_deg = 0\n"
              "[[robots]]\nname = \"b\"\nx_mm = 200\ny_mm = 600\nheading_deg = 0\n"
              "[[boxes]]\nname = \"L\"\nkind = \"light\"\nx_mm = 700\ny_mm = 450\n"
              "[[events]]\ntime_s = 1\naction = \"break_robot\"\nrobot = \"a\"\n"
              "[[events]]\ntime_s = 1\naction = \"add_robot\"\nrobot = \"c\"\n"
              "[[events]]\ntime_s = 2\naction = \"remove_robot\"\nrobot = \"b\"\n"
              "[[events]]\ntime_s = 2\naction = \"remove_box\"\nbox = \"L\"\n"
              "[[events]]\ntime_s = 2\naction = \"add_box\"\nbox = \"H\"\nkind = \"heavy\"\n",
              "t.toml"),
          5);
  CHECK(w.robot_count() == 2);
  drive(w, 1);
  CHECK(w.robot_count() == 2);
  drive(w, 0.1);  // the step at t = 1 s fires two events
  REQUIRE(w.events().size() == 2);
  CHECK(w.events()[0].action == event_action::break_robot);
  CHECK(w.events()[1].action == event_action::add_robot);
  CHECK(w.robot_count() == 3);
  CHECK(w.robot_name(2) == "c");
  CHECK(w.state(0) == robot_state::broken);
  const double xa = w.robot_pose(0).x_mm;
  drive(w, 1);
  CHECK(std::abs(w.robot_pose(0).x_mm - xa) < 3);  // broken: stays put
  CHECK(w.state(1) == robot_state::removed);
  CHECK(!w.box_present(0));
  CHECK(w.box_count() == 2);
  CHECK(w.kind(1) == box_kind::heavy);
  CHECK(w.box_present(1));
  // A removed robot ignores commands and senses nothing.
  auto f = w.robot(1).read_sensors();
  CHECK(f.proximity[2] == 0);
  CHECK(f.light[2] == 500);
}
