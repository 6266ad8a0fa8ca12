#pragma once
// Internals of the Box2D world: the table, bodies, events and stepping (sim/world.cpp), shared
// with the simulated Khepera (sim/simulated_khepera.cpp: its drive;
// sim/simulated_khepera_sensors.cpp: what it senses). Not part of the API: only those files
// include it.

#include "sim/world.hpp"

#include <box2d/box2d.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <map>

#include "sim/light_sensor.hpp"
#include "sim/proximity_sensor.hpp"
#include "sim/rng.hpp"
#include "sim/simulated_khepera.hpp"
#include "sim/units.hpp"

namespace sbs::sim {
/// Helpers shared by the world and the robots' sensing; not part of the API.
namespace detail {

inline constexpr double pi = 3.141592653589793;

/// What a fixture is, kept in its user data (Box2D 2.4.1: a uintptr_t).
enum class tag : std::uintptr_t { wall = 1, robot = 2, box = 3 };

/// Mixes 64 bits into a running hash (FNV-like with a strong finalizer; sim/rng.hpp).
inline void mix(std::uint64_t& h, std::uint64_t v) {
  std::uint64_t x = v + golden_gamma + (h << 6) + (h >> 2);
  h ^= splitmix64(x);
}
inline void mix(std::uint64_t& h, double d) {
  std::uint64_t v;
  std::memcpy(&v, &d, sizeof v);
  mix(h, v);
}

/// A reading rounded to the nearest count and clamped to 0..max (robot_model::ir_reading_max;
/// NaN: 0). Branch-free: the noise makes the clamps unpredictable.
inline int to_count(double v, int max) {
  const double top = max;
  v = v > 0 ? v : 0.0;
  v = v < top ? v : top;
  return static_cast<int>(v + 0.5);
}

/// A response curve with a bucket index over its segments: the same points and the same
/// arithmetic as interpolate_curve (sim/sensor_curves.cpp), so the same value bit for bit,
/// without the binary search (two readings per sensor per cycle).
struct fast_curve {
  std::vector<double> xs, ys;
  double past_end = 0;
  double x0 = 0, inv_w = 0;
  /// Per bucket: a segment index i >= 1 with xs[i-1] <= every x that falls in the bucket.
  std::vector<std::uint8_t> start;

  void build(const std::vector<double>& x, const std::vector<double>& y, double past) {
    xs = x;
    ys = y;
    past_end = past;
    start.clear();
    if (xs.size() < 2 || xs.size() > 255 || !(xs.back() > xs.front())) return;  // the slow path
    constexpr int buckets = 128;
    x0 = xs.front();
    const double w = (xs.back() - x0) / buckets;
    inv_w = 1 / w;
    for (int b = 0; b < buckets; ++b) {
      const double edge = x0 + b * w - 1e-6 * w;  // below any x the bucket can receive
      std::size_t i = 1;
      while (i + 1 < xs.size() && xs[i] <= edge) ++i;
      start.push_back(static_cast<std::uint8_t>(i));
    }
  }

  double operator()(double x) const {
    if (start.empty()) return interpolate_curve(xs, ys, x, past_end);
    if (x <= xs.front()) return ys.front();
    if (!(x < xs.back())) return x == xs.back() ? ys.back() : past_end;
    std::size_t b = static_cast<std::size_t>((x - x0) * inv_w);
    if (b >= start.size()) b = start.size() - 1;
    std::size_t i = start[b];
    while (xs[i] <= x) ++i;
    const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    return ys[i - 1] + t * (ys[i] - ys[i - 1]);
  }
};

/// A sensor's mount in the robot frame, Box2D units, with its three ray directions.
struct mount {
  b2Vec2 pos, axis;
  b2Vec2 ray[3];
  double ray_cos[3];
};

}  // namespace detail

using namespace detail;

/// A robot model as the world uses it: the model and what its robots' steps and reads need,
/// precomputed in Box2D units.
struct sim_model {
  robot_model m;
  double radius_u = 0;        ///< body radius, units
  double half_base_u = 0;     ///< half the wheel base, units
  double mount_reach_u = 0;   ///< the farthest sensor mount from the centre, units
  std::array<mount, 8> mounts;  ///< the 8 sensors
  fast_curve proximity_curve, light_curve;
  /// Builds it; `half_angle_rad` is the proximity rays' spread (physics).
  sim_model(const robot_model& model, double half_angle_rad);
};

struct sim_box {
  std::string name;
  box_kind kind = box_kind::light;
  b2Body* body = nullptr;  ///< null once removed
  pose last{};
  double size_x_mm = 0, size_y_mm = 0;
};

struct world::impl {
  scenario sc;
  const physics_params& p;
  b2World w{b2Vec2(0, 0)};
  b2Body* ground = nullptr;  ///< anchors the table-friction joints; no fixtures
  b2Body* walls = nullptr;   ///< its own body: joint partners never collide with each other
  rng placement_rng;
  std::uint64_t seed;
  std::vector<std::unique_ptr<simulated_khepera>> robots;
  std::vector<sim_box> boxes;
  std::map<std::string, std::size_t> robot_index, box_index;
  std::size_t next_event = 0;
  std::int64_t cycle = 0;
  std::size_t boxes_replaced = 0;  ///< placement.replace_boxes_at_goal count
  std::vector<fired_event> fired;
  /// The robot models of this world: [0] the scenario's own (physics.robot, with its
  /// [physics] keys), then one per other model a robot names (scenario::models), by name.
  std::deque<sim_model> models;
  std::map<std::string, const sim_model*> model_by_name;
  double radius_max_u = 0;  ///< the largest robot radius of any model, units
  /// Light curve distance scale: sqrt(lamp.power_w / 50), the curve being for 50 W.
  double light_scale = 1;
  /// Wheel speed drift, AR(1) per control cycle: e = a * e + k * N(0, 1) (simulated_khepera::drift_wheels).
  double wheel_drift_a = 0, wheel_drift_k = 0;
  /// Box2D steps per control cycle (physics_params::steps_per_cycle).
  int steps_per_cycle = 1;
  double step_s = 0.1;  ///< one Box2D step, s
  /// The speed PID's lag over one step (simulated_khepera::drive): a wheel's speed error keeps
  /// lag_end of itself by the step's end, lag_mean of it on average over the step.
  double lag_end = 0, lag_mean = 0;

  // Light occlusion: robots sorted by their bearing from the lamp, built once per cycle.
  struct bearing {
    double phi, rho;  ///< bearing (rad) and distance (units) from the lamp
    b2Vec2 c;
    std::size_t index;
    int tier;  ///< see tier_start
    double r;  ///< the robot's radius, units
  };
  std::vector<bearing> bearings;
  /// The bearings in tiers by distance from the lamp: tier k holds the robots at rho_min x 2^k
  /// up to twice that, sorted by bearing within it, bearings[tier_start[k] .. tier_start[k+1]).
  /// A robot of tier k subtends at most asin(radius / (rho_min x 2^k)) from the lamp, so each
  /// tier is searched with its own window instead of the nearest robot's (whose window, on a
  /// 174 m table with the lamp 8 m off, held hundreds of robots).
  std::vector<std::size_t> tier_start;
  /// Per block of bearing_block consecutive bearings (in bearing order): the least rho, so
  /// that a read skips the blocks whose robots are all farther from the lamp than it.
  static constexpr std::size_t bearing_block = 16;
  std::vector<double> block_rho_min;
  b2Vec2 lamp_u;                        ///< lamp position, units
  double width_u = 0, height_u = 0;     ///< the table, units
  std::vector<std::array<double, 3>> reserved;  ///< fixed poses (x, y, half extent mm) while placing
  /// While the constructor places many bodies: the placed ones by cell (centre mm, half extent
  /// mm), so that a try tests its neighbours, not every body (swarm-10k: 10^8 tests). Empty
  /// otherwise (bodies move once the world steps; place() then tests them all).
  struct placed { double x, y, half; };
  std::map<std::pair<long, long>, std::vector<placed>> placed_cells;
  double placed_cell_mm = 0, placed_half_max = 0;
  bool placing_grid = false;
  void note_placed(b2Body* b, double half_mm);
  std::int64_t bearings_cycle = -1;
  /// Up to this many robots the occluder search tests them all (bearings unsorted, phi 0):
  /// cheaper than atan2, asin and the binary search, and the same candidates after the
  /// exact segment test (the bearing window is conservative).
  static constexpr std::size_t bearings_all_max = 16;
  bool bearings_all = false;
  /// Up to this many robots + boxes a sensor read tests them all instead of querying Box2D's
  /// broad-phase tree (simulated_khepera::gather_near).
  static constexpr std::size_t scan_bodies_max = 32;
  double rho_min = 0;
  /// Above scan_bodies_max, a sensor read finds the robots and boxes near it in this grid of
  /// their centres, built once per cycle, instead of Box2D's broad-phase tree (whose walls'
  /// huge AABBs make every query walk much of it: 22k instructions a query at 10,000 robots).
  struct body_grid {
    double x0 = 0, y0 = 0, cell = 1;  ///< units
    long nx = 1, ny = 1;
    double pad = 0;  ///< the largest half extent of a body's AABB about its centre, units
    std::vector<std::uint32_t> start;  ///< cell c's fixtures: items[start[c] .. start[c+1])
    std::vector<b2Fixture*> items;
    long cx(double x) const { return std::clamp(static_cast<long>(std::floor((x - x0) / cell)), 0L, nx - 1); }
    long cy(double y) const { return std::clamp(static_cast<long>(std::floor((y - y0) / cell)), 0L, ny - 1); }
  } grid;
  std::int64_t grid_cycle = -1;
  void build_grid();

  /// Kept between a free robot and any body beyond what both can travel in the cycle, mm:
  /// float rounding and Box2D's skin (0.1 mm) with room to spare.
  static constexpr double free_margin_mm = 2;
  std::size_t free_cycles = 0, free_interrupted = 0;
  std::vector<simulated_khepera*> free_now;  ///< the robots moving outside the solver this cycle
  std::vector<char> free_pick;               ///< by robot: picked this cycle (filled on any thread)
  world::parallel_for parallel;              ///< world::set_parallel_for's
  /// Runs f(i) for every robot index, through `parallel` when set and the world is big enough.
  void for_each_robot(const std::function<void(std::size_t)>& f);
  /// Picks this cycle's free robots (physics.robots_outside_solver) and puts them to sleep.
  void start_free_robots();
  /// Whether nothing but the table's walls is within `reach_u` of robot `r`'s disc, units.
  bool clear_of_bodies(const simulated_khepera& r, double reach_u);

  impl(const scenario& s, std::uint64_t seed_)
      : sc(s), p(sc.physics), placement_rng(seed_ ^ 0x5eed5eed5eedULL), seed(seed_) {}

  double time_s() const { return static_cast<double>(cycle) * p.robot.control_cycle_s; }

  void build_table();
  b2Body* make_box_body(const sim_box& b, double x_mm, double y_mm, double angle_deg);
  void add_box(const box_spec& spec);
  /// A box whose rightmost point is at or past this x, mm, touches the goal: within
  /// goal_tolerance_mm, plus the polygon radius and slop Box2D keeps between bodies.
  double goal_line_mm() const { return sim::goal_line_mm(sc); }
  /// The (present) box touches the goal: its rightmost corner is at or past goal_line_mm().
  bool at_goal(const sim_box& b) const {
    const auto* s = static_cast<const b2PolygonShape*>(b.body->GetFixtureList()->GetShape());
    const b2Transform& xf = b.body->GetTransform();
    double xmax = -1e300;
    for (int i = 0; i < s->m_count; ++i) xmax = std::max(xmax, static_cast<double>(b2Mul(xf, s->m_vertices[i]).x));
    return units::mm(xmax) >= goal_line_mm();
  }
  /// placement.replace_boxes_at_goal: boxes at the goal go back to random poses.
  void replace_boxes_at_goal();
  void add_robot(const robot_spec& spec);
  void fire(const event_spec& e);
  void place(double half_extent_mm, bool is_box, std::optional<double>& x, std::optional<double>& y,
             const std::string& what, const std::string& where);
  /// "FILE:LINE: key 'boxes[0]'" of a spec's table, for place()'s messages.
  template <class Spec>
  std::string where(const Spec& spec) const {
    const std::string& f = !spec.file.empty() ? spec.file : (sc.path.empty() ? sc.name : sc.path);
    std::string out = spec.line > 0 ? fmt::format("{}:{}", f, spec.line) : f;
    return spec.key.empty() ? out : fmt::format("{}: key '{}'", out, spec.key);
  }
  void build_bearings();
};

}  // namespace sbs::sim
