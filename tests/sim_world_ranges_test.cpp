// What the world's unmeasured parameters do (docs/simulator.md, "What the world's uncertain
// parameters do"): scenes on the shipped Khepera (robots/khepera.toml) and the shipped [physics]
// defaults, every noise off. How many Kheperas side by side move the heavy box as its mass
// grows, and where a robot pressed into a wall or the heavy box meets the paper's AS-2 (its
// wheels stop). The checks assert the shipped model's answers; the case named "measure:" is
// the scans that found them (skipped in ctest; run it with --no-skip to print the docs' tables).
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "lang/model.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

using namespace sbs::sim;

namespace {

/// The pushers' command, mm/s on both wheels (an ordinary forward push).
constexpr double push_mm_s = 100;

/// The shipped Khepera (robots/khepera.toml, as a scenario names it) with the shipped [physics]
/// defaults, ideal wheels, `bodies` ([[robots]] / [[boxes]] tables) and `overrides` applied as
/// `--physics KEY=VALUE` flags are.
scenario shipped(const std::string& bodies, const std::vector<physics_override>& overrides = {}) {
  scenario s = parse_scenario("model = \"khepera\"\ntime_limit_s = 100\n[physics]\nwheel_speed_noise_relative = 0\n"
                              "proximity_noise_sd = 0\nlight_noise_relative = 0\n" + bodies,
                              "ranges.toml", SBS_SOURCE_DIR);
  apply_physics_overrides(s, overrides);
  return s;
}

std::string robot(double x, double y, double heading) {
  return fmt::format("[[robots]]\nx_mm = {}\ny_mm = {}\nheading_deg = {}\n", x, y, heading);
}

/// The shipped physics (a scenario must place a robot to load).
physics_params shipped_physics() { return shipped(robot(100, 100, 0)).physics; }

/// The heavy box's centre, mm, and the side of it the robots push (its -x face).
constexpr double box_x = 500, box_y = 450;

/// `n` robots side by side, touching the heavy box's -x face head-on, centres spread over the
/// face (2: 80 mm apart; 3 and 4: the outer ones 1 mm inside its ends); `mass_g` sets
/// heavy_box_mass_g. Returns how far the box moved in `seconds` of a straight push, mm.
double heavy_push_mm(int n, double mass_g, std::vector<physics_override> overrides = {}, double seconds = 5) {
  const physics_params base = shipped_physics();
  const double r = base.robot.body_radius_mm();
  const double face_x = box_x - base.heavy_box_size_x_mm / 2;
  const double half_span = std::min(40.0 * (n - 1), base.heavy_box_size_y_mm / 2 - 1);
  std::string bodies;
  for (int k = 0; k < n; ++k)
    bodies += robot(face_x - r, n == 1 ? box_y : box_y - half_span + k * 2 * half_span / (n - 1), 0);
  bodies += fmt::format("[[boxes]]\nkind = \"heavy\"\nx_mm = {}\ny_mm = {}\n", box_x, box_y);
  overrides.push_back({"heavy_box_mass_g", fmt::format("{}", mass_g)});
  world w(shipped(bodies, overrides), 1);
  const int cycles = static_cast<int>(std::lround(seconds / w.cycle_s()));
  for (int c = 0; c < cycles; ++c) {
    for (std::size_t i = 0; i < w.robot_count(); ++i) w.robot(i).set_wheel_speeds(push_mm_s, push_mm_s);
    w.step();
  }
  return std::hypot(w.box_pose(0).x_mm - box_x, w.box_pose(0).y_mm - box_y);
}

/// The brief's two readings of a push: the box stays (under 5 mm in 5 s) or moves (over 50 mm).
constexpr double stall_mm = 5, moved_mm = 50;

/// What one robot pressed into an unmovable thing did over the measured 2 s.
struct press {
  double wheel_mm[2] = {0, 0};  ///< each wheel's travel, mm (encoders)
  int still_cycles = 0;         ///< cycles in which both wheels were still as the recognizer reads them
  int cycles = 0;               ///< cycles measured
  double slid_mm = 0;           ///< how far the robot's centre moved
  double turned_deg = 0;        ///< how far its heading turned
  double box_mm = 0;            ///< how far the box moved in the whole 5 s (box scenes)
  double end_angle_deg = 0;     ///< its heading's angle to the normal at the end, deg
  double still_from_s = -1;     ///< from when on its wheels were still to the end, s from the start (-1: not at the end)
  /// AS-2: every measured cycle both wheels still (the recognizer's stall threshold).
  bool stopped() const { return still_cycles == cycles; }
};

/// What it is pressed into.
enum class target { wall, heavy_box };

/// One robot driven forward at `angle_deg` to the normal of the bottom wall or of the heavy box's
/// -x face, starting touching it (as the heavy box scenes: no impact): 3 s to settle, then 2 s measured.
press pressed(target t, double angle_deg, std::vector<physics_override> overrides = {}) {
  const physics_params base = shipped_physics();
  const double r = base.robot.body_radius_mm();
  std::string bodies;
  if (t == target::wall) {
    bodies = robot(550, r, -90 + angle_deg);
  } else {
    bodies = robot(box_x - base.heavy_box_size_x_mm / 2 - r, box_y, angle_deg) +
             fmt::format("[[boxes]]\nkind = \"heavy\"\nx_mm = {}\ny_mm = {}\n", box_x, box_y);
  }
  world w(shipped(bodies, overrides), 1);
  const pose box_start = t == target::heavy_box ? w.box_pose(0) : pose{};
  const int settle = static_cast<int>(std::lround(3 / w.cycle_s())), measure = static_cast<int>(std::lround(2 / w.cycle_s()));
  const double per_pulse = w.model(0).mm_per_pulse;
  auto go = [&] {
    w.robot(0).set_wheel_speeds(push_mm_s, push_mm_s);
    w.step();
  };
  press p;
  const double threshold = sbs::recognizer_params{}.stall_threshold;
  auto enc = w.robot(0).read_sensors().encoders;
  // Both wheels still in a cycle, as the recognizer reads them; `enc` becomes the cycle's end.
  auto still = [&] {
    const auto now = w.robot(0).read_sensors().encoders;
    const bool s = std::abs(now[0] - enc[0]) < threshold && std::abs(now[1] - enc[1]) < threshold;
    enc = now;
    return s;
  };
  int moved_last = 0;  // the last cycle (1-based) in which a wheel turned
  for (int c = 1; c <= settle; ++c) {
    go();
    if (!still()) moved_last = c;
  }
  const pose start = w.robot_pose(0);
  const auto first = enc;
  for (int c = 1; c <= measure; ++c) {
    go();
    if (still())
      ++p.still_cycles;
    else
      moved_last = settle + c;
  }
  p.cycles = measure;
  if (p.stopped()) p.still_from_s = moved_last * w.cycle_s();
  for (int i = 0; i < 2; ++i) p.wheel_mm[i] = (enc[i] - first[i]) * per_pulse;
  const pose end = w.robot_pose(0);
  p.slid_mm = std::hypot(end.x_mm - start.x_mm, end.y_mm - start.y_mm);
  p.turned_deg = end.heading_deg - start.heading_deg;
  p.end_angle_deg = end.heading_deg - (t == target::wall ? -90 : 0);
  if (t == target::heavy_box)
    p.box_mm = std::hypot(w.box_pose(0).x_mm - box_start.x_mm, w.box_pose(0).y_mm - box_start.y_mm);
  return p;
}

/// A push's box travel, mm, against heavy_box_mass_g on a grid of 1 g from 1 g (entry k: k + 1 g).
std::vector<double> mass_scan(int n, const std::vector<physics_override>& o, double top_g) {
  std::vector<double> mm;
  for (double m = 1; m <= top_g; m += 1) mm.push_back(heavy_push_mm(n, m, o));
  return mm;
}

/// From the scan: the lightest mass from which every heavier one stalls, g (the top + 1 if none).
double stall_from_g(const std::vector<double>& mm) {
  std::size_t k = mm.size();
  while (k > 0 && mm[k - 1] < stall_mm) --k;
  return static_cast<double>(k + 1);
}
/// From the scan: the heaviest mass up to which every lighter one moves, g (0 if none).
double move_to_g(const std::vector<double>& mm) {
  std::size_t k = 0;
  while (k < mm.size() && mm[k] > moved_mm) ++k;
  return static_cast<double>(k);
}

/// One robot's AS-2 reading at `angle_deg` against `t` with `overrides`, as the table prints it.
std::string as2_row(const char* name, target t, double angle_deg, const std::vector<physics_override>& o) {
  const press p = pressed(t, angle_deg, o);
  std::string v;
  for (const auto& x : o) v += fmt::format(" | {}", x.value);
  return fmt::format("| {} | {:g}{} | {} | {:.1f}, {:.1f} | {:.1f} | {:.1f} | {} | {} |\n", name, angle_deg, v,
                     p.stopped() ? fmt::format("yes, from {:.1f} s", p.still_from_s) : std::string("no"), p.wheel_mm[0],
                     p.wheel_mm[1], p.slid_mm, p.turned_deg,
                     p.stopped() ? fmt::format("{:.1f}", p.end_angle_deg) : std::string("-"),
                     t == target::wall ? std::string("-") : fmt::format("{:.1f}", p.box_mm));
}

}  // namespace

TEST_CASE("the shipped heavy box needs exactly two Kheperas; the masses where 3 and 4 are needed") {
  // The ranges "measure:" found at the shipped tyre_friction and box_table_friction
  // (docs/simulator.md): N - 1 robots stall and N move it for heavy_box_mass_g within
  // 2: 77-152 g, 3: 154-229 g, 4: 231-305 g. Checked here 5 g inside each end.
  const double shipped_mass = shipped_physics().heavy_box_mass_g;
  CHECK(heavy_push_mm(1, shipped_mass) < stall_mm);
  CHECK(heavy_push_mm(2, shipped_mass) > moved_mm);
  struct range { int n; double lo, hi; };
  for (const range& g : {range{2, 82, 147}, range{3, 159, 224}, range{4, 236, 300}}) {
    for (double m : {g.lo, g.hi}) {
      CAPTURE(g.n);
      CAPTURE(m);
      CHECK(heavy_push_mm(g.n - 1, m) < stall_mm);
      CHECK(heavy_push_mm(g.n, m) > moved_mm);
    }
  }
  // The ranges scale with the table's friction: at box_table_friction 0.2 one robot moves the
  // shipped heavy box (one moves up to 152 g there).
  CHECK(heavy_push_mm(1, shipped_mass, {{"box_table_friction", "0.2"}}) > moved_mm);
}

TEST_CASE("one robot at a slant wedges a heavier box than head-on, and with firmer tyres nudges the shipped one") {
  // docs/simulator.md: one robot stalls the box from 77 g head-on but only from 86 g at 30 deg
  // (its tyres hold sideways while its motors push); at 80 g the slant moves it.
  const auto box_mm = [](double angle_deg, double mass_g, const char* tyre = "0.5") {
    return pressed(target::heavy_box, angle_deg, {{"heavy_box_mass_g", fmt::format("{}", mass_g)}, {"tyre_friction", tyre}})
        .box_mm;
  };
  CHECK(box_mm(0, 80) < stall_mm);
  CHECK(box_mm(30, 80) > stall_mm);
  CHECK(box_mm(30, 91) < stall_mm);
  // At tyre_friction 1.0, at 70 deg a lone robot moves the shipped 100 g box 19 mm as it turns
  // toward the square (then stalls); at the shipped 0.5 it stays.
  const double shipped_mass = shipped_physics().heavy_box_mass_g;
  CHECK(box_mm(70, shipped_mass, "1.0") > 10);
  CHECK(box_mm(70, shipped_mass) < 1);
}

TEST_CASE("AS-2 at the shipped values: pressed head-on, at 20 and at 45 deg the wheels stop") {
  // docs/simulator.md's AS-2 table at tyre_friction 0.5, wall_friction 0.09: into the wall and
  // into the heavy box's face the wheels are still from the first cycles on, the box stays.
  for (target t : {target::wall, target::heavy_box})
    for (double a : {0.0, 20.0, 45.0}) {
      CAPTURE(std::string(t == target::wall ? "wall" : "heavy box"));
      CAPTURE(a);
      const press p = pressed(t, a);
      CAPTURE(p.wheel_mm[0]);
      CAPTURE(p.wheel_mm[1]);
      CHECK(p.stopped());
      CHECK(std::abs(p.wheel_mm[0]) + std::abs(p.wheel_mm[1]) < 0.5);
      CHECK(p.slid_mm < 0.5);
      CHECK(p.box_mm < 0.5);
    }
  // Shallower, 70 deg to the wall's normal, it scrapes along the wall with its wheels turning.
  const press w70 = pressed(target::wall, 70);
  CAPTURE(w70.slid_mm);
  CHECK(!w70.stopped());
  CHECK(w70.slid_mm > 100);
}

TEST_CASE("AS-2 fails below tyre_friction 0.44: at 20 and 45 deg the robot slews with its wheels turning") {
  // The tyres' circle leaves no sideways hold once tyre_friction x half the robot's weight is
  // no more than the motor's push; then a slanted push turns the robot on the face. At 0.40:
  for (target t : {target::wall, target::heavy_box})
    for (double a : {20.0, 45.0}) {
      CAPTURE(std::string(t == target::wall ? "wall" : "heavy box"));
      CAPTURE(a);
      const press p = pressed(t, a, {{"tyre_friction", "0.40"}});
      CAPTURE(p.wheel_mm[0]);
      CAPTURE(p.wheel_mm[1]);
      CHECK(!p.stopped());
      CHECK(std::max(std::abs(p.wheel_mm[0]), std::abs(p.wheel_mm[1])) > 2);
      CHECK(p.box_mm < 0.5);
    }
  // Head-on nothing turns it: the wheels stop even at 0.3.
  CHECK(pressed(target::wall, 0, {{"tyre_friction", "0.3"}}).stopped());
  CHECK(pressed(target::heavy_box, 0, {{"tyre_friction", "0.3"}}).stopped());
}

TEST_CASE("measure: the heavy box's ranges and the AS-2 grid" * doctest::skip()) {
  // Prints docs/simulator.md's tables (about a minute):
  //   build/tests/sim_world_ranges_test --no-skip -tc='measure*'
  const std::vector<std::pair<std::string, std::vector<physics_override>>> settings{
      {"shipped", {}},
      {"tyre_friction = 0.3", {{"tyre_friction", "0.3"}}},
      {"tyre_friction = 1.0", {{"tyre_friction", "1.0"}}},
      {"box_table_friction = 0.2", {{"box_table_friction", "0.2"}}},
      {"box_table_friction = 0.6", {{"box_table_friction", "0.6"}}},
  };
  std::string t = "| setting | N | N - 1 stall from, g | N move up to, g | N needed, g | N creep (5-50 mm) between, g |\n"
                  "|---|---|---|---|---|---|\n";
  for (const auto& [name, o] : settings) {
    const double top = name.find("0.2") != std::string::npos ? 700 : 400;
    std::vector<std::vector<double>> scan{{}};
    for (int n = 1; n <= 4; ++n) scan.push_back(mass_scan(n, o, top));
    for (int n = 2; n <= 4; ++n) {
      const double lo = stall_from_g(scan[n - 1]), hi = move_to_g(scan[n]);
      t += fmt::format("| {} | {} | {:g} | {:g} | {:g}-{:g} | {:g}-{:g} |\n", name, n, lo, hi, lo, hi, hi, stall_from_g(scan[n]));
    }
  }
  fmt::print("heavy box (N robots head-on, {} mm/s, 5 s; stall < {} mm, move > {} mm; masses on a 1 g grid):\n{}\n",
             push_mm_s, stall_mm, moved_mm, t);
  std::string g = "| target | angle to normal, deg | tyre_friction | wall_friction | wheels stop | wheels mm (L, R) | slid mm | "
                  "turned deg | end angle to normal, deg | box mm |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (target tg : {target::wall, target::heavy_box})
    for (double a : {0.0, 20.0, 45.0, 70.0})
      for (const char* tyre : {"0.3", "0.5", "0.7", "1.0"})
        for (const char* wall : {"0.01", "0.09", "0.3", "0.6"}) {
          if (tg == target::heavy_box && std::string(wall) != "0.09") continue;  // its faces are box_friction's
          g += as2_row(tg == target::wall ? "wall" : "heavy box", tg, a, {{"tyre_friction", tyre}, {"wall_friction", wall}});
        }
  fmt::print("AS-2 (one robot at {} mm/s touching, 3 s, then 2 s measured):\n{}\n", push_mm_s, g);
  // Where AS-2 starts to hold as the tyres grip more: tyre_friction on a grid of 0.01.
  std::string f = "| target | angle to normal, deg | wheels stop from tyre_friction |\n|---|---|---|\n";
  for (target tg : {target::wall, target::heavy_box})
    for (double a : {20.0, 45.0, 70.0}) {
      double from = 0;
      for (int k = 100; k >= 20; --k) {
        if (!pressed(tg, a, {{"tyre_friction", fmt::format("{:.2f}", k / 100.0)}}).stopped()) break;
        from = k / 100.0;
      }
      f += fmt::format("| {} | {:g} | {:.2f} |\n", tg == target::wall ? "wall" : "heavy box", a, from);
    }
  fmt::print("{}\n", f);
  // One robot at a slant wedges the box along with more than its straight push (its tyres hold
  // sideways while its motors push): the lightest heavy_box_mass_g from which one robot
  // stalls it (box under 5 mm in 5 s) at every heavier mass, on a grid of 1 g.
  std::string l = "| angle to the face's normal, deg | one robot stalls it from, g |\n|---|---|\n";
  for (double a : {0.0, 10.0, 20.0, 30.0, 45.0, 60.0, 70.0}) {
    double from = 200;
    while (from > 1 && pressed(target::heavy_box, a, {{"heavy_box_mass_g", fmt::format("{}", from - 1)}}).box_mm < stall_mm)
      --from;
    l += fmt::format("| {:g} | {:g} |\n", a, from);
  }
  fmt::print("{}", l);
}
