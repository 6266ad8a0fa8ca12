// What the world's unmeasured parameters do (docs/simulator.md, "What the world's uncertain
// parameters do"): how many Kheperas side by side move the heavy box as its mass grows, and where
// a robot pressed into a wall or the heavy box meets the paper's AS-2 (its wheels stop). The
// checks assert the shipped model's answers; bench/world_ranges_bench.cpp is the scans that
// found them (it prints the docs' tables).
#include <doctest/doctest.h>

#include "tests/world_range_scenes.hpp"

using namespace sbs::sim;
using namespace sbs::sim::world_range_scenes;


TEST_CASE("the shipped heavy box needs exactly two Kheperas; the masses where 3 and 4 are needed") {
  // The ranges "measure:" found at the shipped tyre_friction and box_table_friction
  // (docs/simulator.md): N - 1 robots stall and N move it for heavy_box_mass_g within
  // 2: 77-152 g, 3: 153-228 g, 4: 230-305 g. Checked here 4-6 g inside each end.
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
  // shipped heavy box (one stalls it only from 153 g there).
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
  // At tyre_friction 1.0, at 70 deg a lone robot moves the shipped 100 g box 20 mm as it turns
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
