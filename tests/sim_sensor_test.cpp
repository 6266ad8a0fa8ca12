// The simulated sensors against docs/khepera.md's measured tables (sim/proximity_sensor.hpp,
// sim/light_sensor.hpp).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "sim/light_sensor.hpp"
#include "sim/proximity_sensor.hpp"
#include "sim/rng.hpp"
#include "sim/world.hpp"

using namespace sbs::sim;

namespace {

const char* quiet = "[physics]\nproximity_noise_sd = 0\nlight_noise_relative = 0\n";

std::string robot_at(double x, double y, double heading, const char* name = "") {
  std::string s = "[[robots]]\n";
  if (*name) s += std::string("name = \"") + name + "\"\n";
  return s + "x_mm = " + std::to_string(x) + "\ny_mm = " + std::to_string(y) +
         "\nheading_deg = " + std::to_string(heading) + "\n";
}

sbs::sensor_frame frame_of(const std::string& text, std::size_t i = 0) {
  world w(parse_scenario(std::string(quiet) + text, "t.toml"), 1);
  return w.robot(i).read_sensors();
}

}  // namespace

TEST_CASE("proximity against a wall follows the measured table") {
  // docs/khepera.md: (1000, 10) (450, 20) (275, 30) (190, 40) (150, 50) (110, 70) (80, 100).
  const std::pair<double, int> table[] = {{10, 1000}, {20, 450}, {30, 275}, {40, 190},
                                          {50, 150},  {70, 110}, {100, 80}};
  for (auto [d, reading] : table) {
    CAPTURE(d);
    // Sensors 2 and 3 sit 27 mm ahead of the centre, facing the right wall.
    auto f = frame_of(robot_at(1100 - 27 - d, 450, 0));
    CHECK(f.proximity[2] == doctest::Approx(reading).epsilon(0.05));
    CHECK(f.proximity[3] == doctest::Approx(reading).epsilon(0.05));
    CHECK(f.proximity[6] == 0);  // the back sees nothing
  }
  // Far from everything: nothing.
  auto f = frame_of(robot_at(550, 450, 90));
  for (int s = 0; s < 8; ++s) CHECK(f.proximity[s] == 0);
  // Noise on (sd 10 by default), readings scatter around the table but stay in 0..1023.
  world w(parse_scenario(robot_at(1100 - 27 - 20, 450, 0), "t.toml"), 1);
  double sum = 0, sum2 = 0;
  const int n = 200;
  for (int c = 0; c < n; ++c) {
    const double v = w.robot(0).read_sensors().proximity[2];
    sum += v;
    sum2 += v * v;
    w.step();
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(mean == doctest::Approx(450).epsilon(0.03));
  CHECK(sd > 5);
  CHECK(sd < 15);
}

TEST_CASE("proximity sees boxes and robots, on the side sensors too") {
  // A light box (70 mm) touching-close to the left of the robot: sensor 0 high.
  auto f = frame_of(robot_at(300, 400, 0) + "[[boxes]]\nkind = \"light\"\nx_mm = 300\ny_mm = 480\n");
  CHECK(f.proximity[0] > 400);  // sensor 0 (y = 24.5) is ~20 mm from the box face (445)
  CHECK(f.proximity[5] == 0);
  // Another robot 15 mm behind.
  f = frame_of(robot_at(300, 400, 0) + robot_at(300 - 55 - 15, 400, 0));
  CHECK(f.proximity[6] > 450);
  CHECK(f.proximity[7] > 450);
  CHECK(f.proximity[2] == 0);
}

TEST_CASE("the light curves: facing the lamp, at an angle, from behind") {
  const physics_params p;
  auto at = [&](double d, double c) {
    return light_response(p.robot.light_curve.distance_mm, p.robot.light_curve.reading, p.robot.light_dark_reading, d, c);
  };
  CHECK(at(200, 1) == doctest::Approx(250));
  CHECK(at(100, 1) == doctest::Approx(100));
  CHECK(at(200, 0.5) > at(200, 1));   // off axis reads darker
  CHECK(at(200, -0.2) == doctest::Approx(500));  // nil from behind
  CHECK(proximity_response(p.robot.proximity_curve.distance_mm, p.robot.proximity_curve.reading, 20) == doctest::Approx(450));
  CHECK(proximity_response(p.robot.proximity_curve.distance_mm, p.robot.proximity_curve.reading, 500) == 0);
}

TEST_CASE("light readings fall toward the lamp, pass through a box, rise behind a robot") {
  // The lamp is at (1250, 450); the robot faces it, sensors 2/3 facing.
  auto far = frame_of(robot_at(200, 450, 0));
  auto mid = frame_of(robot_at(700, 450, 0));
  auto near = frame_of(robot_at(1050, 450, 0));
  CHECK(far.light[2] > mid.light[2]);
  CHECK(mid.light[2] > near.light[2]);
  CHECK(near.light[2] < 300);
  // Facing away, the front sensors are dark and the back ones lit.
  auto away = frame_of(robot_at(700, 450, 180));
  CHECK(away.light[2] == 500);
  CHECK(away.light[6] < 450);
  // A clear box in between changes nothing.
  auto boxed = frame_of(robot_at(700, 450, 0) + "[[boxes]]\nkind = \"heavy\"\nx_mm = 850\ny_mm = 450\n");
  CHECK(boxed.light[2] == mid.light[2]);
  CHECK(boxed.light[3] == mid.light[3]);
  // Another robot in between puts the facing sensors in the dark.
  auto shaded = frame_of(robot_at(700, 450, 0, "me") + robot_at(850, 450, 0, "other"));
  CHECK(shaded.light[2] > mid.light[2] + 50);
  CHECK(shaded.light[3] > mid.light[3] + 50);
  // ...but a robot off the line of sight does not.
  auto aside = frame_of(robot_at(700, 450, 0, "me") + robot_at(850, 650, 0, "other"));
  CHECK(aside.light[2] == mid.light[2]);
  // The shade does not depend on which side of the lamp's level the two stand (bearings
  // from the lamp wrap at +-180 deg just there: robots above and below it once missed
  // each other).
  auto alone = frame_of(robot_at(500, 460, 0));
  for (double y : {440.0, 455.0, 465.0}) {
    CAPTURE(y);
    auto behind = frame_of(robot_at(500, 460, 0, "me") + robot_at(1000, y, 90, "other"));
    CHECK(behind.light[2] + behind.light[3] > alone.light[2] + alone.light[3] + 40);
  }
}

TEST_CASE("the noise sampler draws a standard normal, tails included, repeatably") {
  rng r(2024);
  const int n = 400000;
  double sum = 0, sum2 = 0;
  int beyond2 = 0, beyond35 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = r.normal();
    sum += z;
    sum2 += z * z;
    beyond2 += std::abs(z) > 2;
    beyond35 += std::abs(z) > 3.5;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::abs(mean) < 0.01);
  CHECK(sd == doctest::Approx(1).epsilon(0.01));
  CHECK(beyond2 / double(n) == doctest::Approx(0.0455).epsilon(0.05));  // 2 * Phi(-2)
  CHECK(beyond35 > 0.5 * 0.000465 * n);                                // 2 * Phi(-3.5) = 0.000465
  CHECK(beyond35 < 1.5 * 0.000465 * n);
  rng a(5), b(5);
  for (int i = 0; i < 100; ++i) CHECK(a.normal() == b.normal());
}
