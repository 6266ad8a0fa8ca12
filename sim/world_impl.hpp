#pragma once
// Internals of the Box2D world: the table, bodies, events and stepping (sim/world.cpp). Not part
// of the API: only the world's own files include it. Its robots (sim/simulated_robot*.cpp) see
// it only through the robot_scene it keeps (sim/robot_scene.hpp).

#include "sim/world.hpp"

#include <box2d/box2d.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numbers>

#include "sim/rng.hpp"
#include "sim/robot_scene.hpp"
#include "sim/sim_model.hpp"
#include "sim/state_hash.hpp"
#include "sim/units.hpp"

namespace sbs::sim {
/// Helpers of the world; not part of the API.
namespace detail {

using std::numbers::pi;

/// What a fixture is, kept in its user data (Box2D 2.4.1: a uintptr_t).
enum class tag : std::uintptr_t { wall = 1, robot = 2, box = 3 };

}  // namespace detail

using namespace detail;

struct world::impl {
  scenario sc;
  const physics_params& p;
  b2World w{b2Vec2(0, 0)};
  b2Body* ground = nullptr;  ///< anchors the table-friction joints; no fixtures
  rng placement_rng;
  std::uint64_t seed;
  std::vector<std::unique_ptr<simulated_robot>> robots;
  std::vector<sim_box> boxes;
  std::map<std::string, std::size_t> robot_index, box_index;
  std::size_t next_event = 0;
  std::int64_t cycle = 0;
  /// What the robots sense and drive of the world (sim/robot_scene.hpp).
  robot_scene scene{w, p, cycle, robots, boxes};
  std::size_t boxes_replaced = 0;  ///< placement.replace_boxes_at_goal count
  std::vector<fired_event> fired;
  /// The robot models of this world: [0] the scenario's own (physics.robot, with its
  /// [physics] keys), then one per other model a robot names (scenario::models), by name.
  std::deque<sim_model> models;
  std::map<std::string, const sim_model*> model_by_name;
  /// Box2D steps per control cycle (physics_params::steps_per_cycle).
  int steps_per_cycle = 1;
  double box2d_step_s = 0.1;  ///< one Box2D step, s
  /// Sub-steps of a step while a robot is solved (physics_params::solved_substeps).
  int solved_substeps = 1;
  /// The wheels' lag over a step and over a sub-step (robot_scene::lag_end, lag_mean).
  double step_lag_end = 0, step_lag_mean = 0, sub_lag_end = 0, sub_lag_mean = 0;
  std::vector<std::array<double, 3>> reserved;  ///< fixed poses (x, y, half extent mm) while placing
  /// While the constructor places many bodies: the placed ones by cell (centre mm, half extent
  /// mm), so that a try tests its neighbours, not every body (swarm-10k: 10^8 tests). Empty
  /// otherwise (bodies move once the world steps; place() then tests them all).
  struct placed { double x, y, half; };
  std::map<std::pair<long, long>, std::vector<placed>> placed_cells;
  double placed_cell_mm = 0, placed_half_max = 0;
  bool placing_grid = false;
  void note_placed(b2Body* b, double half_mm);

  /// Kept between a free robot and any body beyond what both can travel in the cycle, mm:
  /// float rounding and Box2D's skin (0.1 mm) with room to spare.
  static constexpr double free_margin_mm = 2;
  std::size_t free_cycles = 0, free_interrupted = 0;
  std::vector<simulated_robot*> free_now;  ///< the robots moving outside the solver this cycle
  std::vector<char> free_pick;               ///< by robot: picked this cycle (filled on any thread)
  world::parallel_for parallel;              ///< world::set_parallel_for's
#ifdef B2_HAS_TASK_RUNNER
  /// Box2D's island solves on `parallel`'s threads (b2World::SetTaskRunner): the islands
  /// share no body that a solve changes, so the run is the same for any thread count. (The
  /// reference Box2D of the tests has no runner: its islands are solved on one thread.)
  struct island_runner final : b2TaskRunner {
    const world::parallel_for* run = nullptr;
    void ParallelFor(int32 count, void (*task)(void* context, int32 index), void* context) override {
      (*run)(static_cast<std::size_t>(count), [&](std::size_t i) { task(context, static_cast<int32>(i)); });
    }
  } island_solves;
#endif
  /// Runs f(i) for every robot index, through `parallel` when set and the world is big enough.
  void for_each_robot(const std::function<void(std::size_t)>& f);
  /// Picks this cycle's free robots (physics.robots_outside_solver) and puts them to sleep.
  void start_free_robots();
  /// Whether nothing but the table's walls is within `reach_u` of robot `r`'s disc, units.
  bool clear_of_bodies(const simulated_robot& r, double reach_u);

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
};

}  // namespace sbs::sim
