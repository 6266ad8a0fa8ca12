#pragma once
// The scene as a simulated robot senses and drives it: the Box2D world its bodies live in, the
// physics, the cycle, the table and lamp, the other robots and the boxes, and the indexes over
// them that every read of a cycle shares (the lamp's bearings, the bodies' grid). The world
// (sim/world.cpp) owns it and fills it in; the robots (sim/simulated_robot*.cpp) see the world
// only through it. Internal to sim/.
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/cell_grid.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace sbs::sim {

class simulated_robot;

/// A box on the table as the world keeps it.
struct sim_box {
  std::string name;                   ///< the scenario's name for it
  box_kind kind = box_kind::light;    ///< light or heavy
  b2Body* body = nullptr;             ///< null once removed
  pose last{};                        ///< its pose when removed
  double size_x_mm = 0, size_y_mm = 0;  ///< its sides, mm
};

/// What a robot senses and drives: the world as its robots see it.
struct robot_scene {
  /// A view of the world's Box2D world, physics, cycle count, robots and boxes (all outlive it).
  robot_scene(b2World& box2d_world, const physics_params& physics, const std::int64_t& cycle_count,
              const std::vector<std::unique_ptr<simulated_robot>>& all_robots, const std::vector<sim_box>& all_boxes)
      : box2d(box2d_world), p(physics), cycle(cycle_count), robots(all_robots), boxes(all_boxes) {}

  b2World& box2d;           ///< where a robot's body, drive body and wheel joints live
  const physics_params& p;  ///< the scenario's physics
  const std::int64_t& cycle;  ///< control cycles stepped so far (world::step counts them)
  const std::vector<std::unique_ptr<simulated_robot>>& robots;  ///< every robot, by index
  const std::vector<sim_box>& boxes;                              ///< every box, by index
  /// Simulated time, s.
  double time_s() const { return static_cast<double>(cycle) * p.robot.control_cycle_s; }

  b2Body* walls = nullptr;           ///< the table's four walls (one body)
  double width_u = 0, height_u = 0;  ///< the table, units
  b2Vec2 lamp_u;                     ///< lamp position, units (float, as the sensors use it)
  double lamp_x_u = 0, lamp_y_u = 0;  ///< lamp position, units (double, as the bearings use it)
  /// Light curve distance scale: sqrt(lamp.power_w / 50), the curve being for 50 W.
  double light_scale = 1;
  double radius_max_u = 0;  ///< the largest robot radius of any model, units
  /// Wheel speed drift, AR(1) per control cycle: e = a * e + k * N(0, 1) (simulated_robot::drift_wheels).
  double wheel_drift_a = 0, wheel_drift_k = 0;
  /// The speed PID's lag over one step (simulated_robot::drive): a wheel's speed error keeps
  /// lag_end of itself by the step's end, lag_mean of it on average over the step.
  double lag_end = 0, lag_mean = 0;

  // Light occlusion: robots sorted by their bearing from the lamp, built once per cycle.
  struct bearing {
    double phi, rho;  ///< bearing (rad) and distance (units) from the lamp
    b2Vec2 c;         ///< the robot's centre, units
    std::size_t index;  ///< the robot's index
    int tier;  ///< see tier_start
    double r;  ///< the robot's radius, units
  };
  std::vector<bearing> bearings;  ///< this cycle's, in tiers (build_bearings)
  /// The bearings in tiers by distance from the lamp: tier k holds the robots at rho_min x 2^k
  /// up to twice that, sorted by bearing within it, bearings[tier_start[k] .. tier_start[k+1]).
  /// A robot of tier k subtends at most asin(radius / (rho_min x 2^k)) from the lamp, so each
  /// tier is searched with its own window instead of the nearest robot's (whose window, on a
  /// 174 m table with the lamp 8 m off, held hundreds of robots).
  std::vector<std::size_t> tier_start;
  /// Per block of bearing_block consecutive bearings (in bearing order): the least rho, so
  /// that a read skips the blocks whose robots are all farther from the lamp than it.
  static constexpr std::size_t bearing_block = 16;
  std::vector<double> block_rho_min;  ///< per block, units
  std::int64_t bearings_cycle = -1;   ///< the cycle the bearings are of
  /// Up to this many robots the occluder search tests them all (bearings unsorted, phi 0):
  /// cheaper than atan2, asin and the binary search, and the same candidates after the
  /// exact segment test (the bearing window is conservative).
  static constexpr std::size_t bearings_all_max = 16;
  bool bearings_all = false;  ///< this cycle's bearings are unsorted (bearings_all_max)
  double rho_min = 0;         ///< the nearest robot's distance from the lamp, units
  /// Builds the bearings of this cycle (once a cycle).
  void build_bearings();

  /// Up to this many robots + boxes a sensor read tests them all instead of querying Box2D's
  /// broad-phase tree (simulated_robot::gather_near).
  static constexpr std::size_t scan_bodies_max = 32;
  /// Above scan_bodies_max, a sensor read finds the robots and boxes near it in this grid of
  /// their centres, built once per cycle, instead of Box2D's broad-phase tree (whose walls'
  /// huge AABBs make every query walk much of it: 22k instructions a query at 10,000 robots).
  /// Cells grid_cell_u wide from one cell outside the table's corner, clamped.
  cell_grid<b2Fixture*> grid;
  /// The grid's cell, units: the farthest read's reach of any robot model (sim_model::read_reach_u)
  /// plus the largest box's half diagonal, so that a read's square (its reach plus the largest
  /// half extent of a body) spans at most 3 x 3 cells (Khepera and the paper's boxes: 250 mm).
  double grid_cell_u = 25.6;
  double grid_pad = 0;  ///< the largest half extent of a body's AABB about its centre, units
  std::int64_t grid_cycle = -1;  ///< the cycle the grid is of
  /// Builds the grid of this cycle (once a cycle).
  void build_grid();
};

}  // namespace sbs::sim
