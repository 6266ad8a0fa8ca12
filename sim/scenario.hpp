#pragma once
// A scenario: the arena, the lamp, robots and boxes, physical constants and timed events, as
// read from a TOML file (sim/scenarios/*.toml). Every constant has a default here; this header
// is the one documented place for them (docs/simulator.md repeats the table with reasons).
// Lengths are mm, angles degrees, times s, masses g, forces N in the file and in these structs;
// the world converts to its own scale (1 Box2D unit = 1 cm) in one place (sim/units.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "runtime/robot_model.hpp"

namespace sbs::sim {

/// A bad scenario file. what() reads "FILE:LINE:COL: key 'robots[2].x_mm': message".
class scenario_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// The scenario file itself cannot be read (missing, a directory, over the size limit): wrong
/// usage rather than an error in the file.
class scenario_unreadable : public scenario_error {
 public:
  using scenario_error::scenario_error;
};

/// Which kind of box: a light one moves under one robot, a heavy one needs two.
enum class box_kind { light, heavy };

/// Physical constants. Defaults chosen so that one robot pushes a light box, stalls against a
/// heavy one, and two robots side by side move the heavy one (tests/sim_physics_test.cpp).
struct physics_params {
  /// The robot: body, wheel base, encoder scale, sensor mounts, speed step and limit, and the
  /// control cycle (the runner calls world::step() once per cycle). Its defaults are the
  /// Khepera's, defined once in runtime/robot_model.hpp; the file's keys physics.
  /// control_cycle_s, robot_diameter_mm, wheel_base_mm, encoder_mm_per_pulse,
  /// speed_quantum_mm_s, max_wheel_speed_mm_s, robot_mass_g, wheel_force_max_n,
  /// light_dark_reading and the proximity_* and light_* curves set it. The world, the
  /// controllers and the emulator all get this one.
  robot_model robot;
  /// The Box2D step, s. The control cycle must be a whole multiple of it (the scenario is
  /// refused otherwise). Every rule and constant of the model is a rate, a force or a time, so
  /// the answer converges as this shrinks (tests/sim_convergence_test.cpp); the default was the
  /// largest step whose answer stayed within the test's tolerances of a 0.5 ms step before
  /// the sub-steps while a robot is solved (solved_step_s), with which longer ones pass too.
  double step_s = 0.0125;
  /// Box2D steps per control cycle: control_cycle_s / step_s, rounded (the loader refuses a
  /// cycle that is not a whole number of steps), at least 1.
  int steps_per_cycle() const {
    return std::max(1, static_cast<int>(std::lround(robot.control_cycle_s / step_s)));
  }
  /// The longest Box2D step while any robot is in Box2D's solver (it touches something, is
  /// about to, or its wheels push at their caps), s: each step_s is then cut into the fewest
  /// equal sub-steps of at most this (at or above step_s: none). Box2D moves a body by its
  /// step's final velocity, so a robot that speeds up against its motors' cap, or meets a
  /// body, gains half a step's change of speed times the step: 1.2 mm for a push from rest at
  /// 200 mm/s in 12.5 ms steps. Robots moving outside the solver meet no cap and keep step_s
  /// (tests/sim_convergence_test.cpp).
  double solved_step_s = 0.0025;
  /// Sub-steps of each Box2D step while a robot is solved: step_s / solved_step_s rounded up
  /// (a part in a million of slack for the division's rounding), at least 1.
  int solved_substeps() const {
    return std::max(1, static_cast<int>(std::ceil(step_s / solved_step_s - 1e-6)));
  }
  /// true (1 in a file): a robot that touches nothing, stays clear of every body for the whole control cycle
  /// and whose wheels' forces stay well within their caps moves outside Box2D's solver, its
  /// steps as the solver would give them with only the wheels acting
  /// (simulated_robot::plan_free_cycle; the same answer, tests/sim_convergence_test.cpp).
  /// false (0): every robot is solved by Box2D every step. A numerical choice, like step_s.
  bool robots_outside_solver = true;
  /// Box2D solver iterations per step (velocity, position).
  int velocity_iterations = 4;
  int position_iterations = 2;
  /// Gravity used to turn friction coefficients into forces, m/s^2.
  double gravity_m_s2 = 9.81;

  // --- the Khepera's tyres and servo (its body, mass and drive force: robot, above) ---
  /// Tyre-table friction coefficient: each wheel's force, along and across together, stays
  /// within this times half the robot's weight (0.17 N a wheel at 0.5). Above the motor's push
  /// (0.15 N), so a stalled robot does not skid (AS-2); and it is all a robot can push with,
  /// even as a wedge at a slant (its tyres hold sideways while its motors push), so the
  /// heavy box must take more than 2 x this to slide. 0.5: rubber O-rings on a melamine table.
  double tyre_friction = 0.5;
  /// Response time of the on-board speed PID, s: each wheel's speed follows its command as a
  /// first-order lag with this time constant (exact for any step), within the traction limit.
  /// 0.02: the PID samples every 10 ms (a speed unit is a pulse per 10 ms) and settles within a
  /// few samples. 0 = the wheels take the command at once.
  double wheel_response_time_s = 0.02;
  /// Wheel speed error, relative sd (0.05 = 5%): each wheel's servo target is the command
  /// times (1 + e), e an AR(1) drift per wheel drawn from the robot's seeded stream once a
  /// control cycle (real Kheperas: a few % from slip, tyres and servo tolerance). It bends
  /// straight lines and turns a little, so a wander does not retrace a periodic orbit.
  /// 0 = ideal wheels (exactly the noise-free simulator).
  double wheel_speed_noise_relative = 0.05;
  /// Correlation time of that drift, s: e(t + dt) = a e(t) + sqrt(1 - a^2) sd N(0,1) with
  /// a = exp(-dt / this). 2 s: about one straight leg of a wander. 0 = a fresh draw a cycle.
  double wheel_speed_noise_time_s = 2;
  double robot_restitution = 0.0;
  /// Body-to-body contact friction of the robot (vs box/wall/robot). Box2D mixes a pair as
  /// sqrt(a * b): with box_friction 0.6, robot-box is 0.77 (hard plastic on acrylic, static
  /// ~0.8), robot-wall 0.3 (wall_friction), robot-robot 1.0 (the Khepera's rim with its sensor bumps). Why so
  /// high (S1, 9 seeds x 40 trials, docs/simulator.md): a round pusher on a flat face keeps
  /// the box only while the contact angle's tangent is below this; 0.3 lost most off-centre
  /// pushes (S1 19%), 0.77 keeps them (with the box values below, ~70%).
  double robot_friction = 1.0;

  // --- boxes (axis sizes: x = along the table's length, toward the goal) ---
  double light_box_size_x_mm = 70, light_box_size_y_mm = 70;
  /// 20 g: a thin clear plastic box (paper II-A: "made of clear plastic boards"), five 70 mm
  /// faces of 0.6 mm PET. Table friction 0.08 N, a quarter of one robot's 0.30 N, so a
  /// robot still pushes it while turning (push-clockwise/counterclockwise); at 50 g turning
  /// pushes lost the box more often (S1 57% vs 63% at 30 g, 41% at 65 g).
  double light_box_mass_g = 20;
  /// 170 mm wide: two robots fit side by side. Kept: S3 (paper rules with a 20 s recognizer
  /// pause, 90 g, seeds 1-6 x 30, 1200 s): 130 mm 29.4%, 170 mm 43.8%, 210 mm 35.5%.
  double heavy_box_size_x_mm = 90, heavy_box_size_y_mm = 170;
  /// 100 g (table friction 0.4 x 100 g x g = 0.39 N): above all a lone robot can push with,
  /// even as a wedge at a slant (its tyres' 0.34 N, tyre_friction), well below two robots'
  /// 0.60 N. At 90 g a lone robot could wedge it along (docs/results.md, S4).
  double heavy_box_mass_g = 100;
  /// Box-on-table sliding friction coefficient: max friction force = mu * m * g.
  /// Light: 0.4*0.02*9.81 = 0.08 N < one robot (0.30 N). Heavy: 0.39 N, between one and two.
  /// Its torque is that force on the box's rim (sim/world.cpp): a box of boards rests on it.
  double box_table_friction = 0.4;
  /// Box contact friction (box vs robot/wall/box): 0.6, acrylic on acrylic (kinetic ~0.5,
  /// static ~0.8). With robot_friction and wall_friction see there for the pairs.
  double box_friction = 0.6;
  /// Wall contact friction (the walls' low boards; Box2D mixes a pair as sqrt(a * b)). 0.09:
  /// robot-wall 0.3, a Khepera's plastic rim on painted board. With a stronger sideways hold
  /// than the tyres' circle leaves, a robot spinning with its front against a wall at a slant
  /// wedged itself there at 0.77 (docs/simulator.md, the wall_friction sweep).
  double wall_friction = 0.09;
  /// A box is at the goal when its nearest point is within this of the goal (right) wall.
  double goal_tolerance_mm = 1.0;

  // --- proximity sensors (their response curve: robot.proximity_curve) ---
  /// Half-angle of the three rays per sensor (-a, 0, +a), deg (Enki casts 3 at 15 deg).
  double proximity_ray_half_angle_deg = 15;
  double proximity_noise_sd = 10;  ///< Gaussian noise, counts

  // --- ambient light sensors (their curve and dark reading: robot.light_curve, light_dark_reading) ---
  double light_noise_relative = 0.03;  ///< Gaussian noise sd as a share of the reading
};

/// Where the lamp stands (a point; the walls are low and do not hide it).
struct lamp_spec {
  double x_mm = 1250, y_mm = 450;  ///< default: 150 mm past the right wall, centred
  /// Lamp power, W. The light curve (physics.light_distance_mm) is docs/khepera.md's table for a
  /// 50 W lamp; another power scales its distances by sqrt(power_w / 50) (inverse square).
  double power_w = 50;
};

/// The table: a rectangle with walls; the goal is the right wall (x = width_mm).
struct arena_spec {
  double width_mm = 1100, height_mm = 900;
};

/// A robot to place. Any coordinate left out is drawn at random (seeded) with clearances.
struct robot_spec {
  std::string name;  ///< unique; default "r1", "r2", ... in file order
  /// Its robot model: a key of scenario::models, as the file wrote it (`model = "e-puck"`);
  /// empty: the scenario's own model, physics.robot.
  std::string model;
  std::optional<double> x_mm, y_mm, heading_deg;
  int line = 0;      ///< where it was declared (for messages)
  std::string file;  ///< the file that declared it (an included one's own path)
  std::string key;   ///< its table as messages name it: "robots[2]", "events[0]"
};

/// A box to place. Any coordinate left out is drawn at random (seeded) with clearances.
struct box_spec {
  std::string name;  ///< unique; default "b1", "b2", ...
  box_kind kind = box_kind::light;
  std::optional<double> x_mm, y_mm, angle_deg;
  int line = 0;
  std::string file;  ///< the file that declared it (an included one's own path)
  std::string key;   ///< its table as messages name it: "boxes[1]", "events[3]"
};

/// What a timed event does.
enum class event_action { add_robot, remove_robot, break_robot, add_box, remove_box };

/// A change of the environment at a given time. add_* carry a spec (random parts are drawn
/// when the event fires, among the bodies present then); remove/break name their target.
struct event_spec {
  double time_s = 0;
  event_action action = event_action::add_robot;
  std::string target;  ///< robot or box name (for add_*: the new body's name)
  robot_spec robot;    ///< add_robot
  box_spec box;        ///< add_box
  int line = 0;
  std::string file;    ///< the file that declared it
  std::string key;     ///< "events[2]"
};

/// Random placement rules.
struct placement_spec {
  double clearance_mm = 30;       ///< min gap between any two bodies placed at random
  double wall_clearance_mm = 40;  ///< min gap between a body and a wall
  /// Boxes are not placed closer than this to the goal wall (so a run is not won at t=0).
  double box_goal_clearance_mm = 150;
  int max_attempts = 10000;       ///< then the load fails with a message
  /// Robots are switched on one after another: each robot's controller starts at a time
  /// drawn uniformly from [0, this], s (seeded with the run); until then it stands still.
  /// Real robots are never started in the same 100 ms, and robots started together would
  /// keep their recognizer pauses in step, so that none ever sees another move. 0 = all at 0.
  double start_spread_s = 0;
  /// A box that reaches the goal is put back on the table at once, at a random pose drawn
  /// with the rules above (the experimenter keeps the task going). For the change runs: a
  /// box at the goal is no task, so without this a robot that arrives after the boxes are
  /// done can never recognize an easy task (S1, S2). Default false (a static trial ends when
  /// its boxes are at the goal).
  bool replace_boxes_at_goal = false;
};

/// When robots count as a line (paper Sec. III-D, Fig. 8: robots queued behind one pushing a
/// box): the [line] keys. Nothing here acts on the world; sim/line_watch.hpp only observes.
/// Distances are edge to edge between bodies, mm; angles deg; times simulated s.
struct line_spec {
  /// Head: a robot whose body is within this of a box's face, mm (a pushing robot touches it).
  double contact_mm = 5;
  /// Head: the box's nearest point lies within this of the robot's heading, deg (it pushes forward).
  double box_ahead_deg = 45;
  /// Queued: within this of the robot ahead of it, mm (the IR sees a robot from about 50 mm).
  double gap_mm = 50;
  /// Queued: its heading within this of the robot ahead's, deg.
  double heading_deg = 30;
  /// Queued: its centre within this of straight behind the robot ahead, deg.
  double behind_deg = 30;
  /// A line: a head and at least this many robots queued behind it.
  int min_queued = 3;
  /// A line counts as an event once it has held this long, s.
  double min_hold_s = 1;
  /// A line gone for up to this long and back is the same line, s (a queue that jiggles).
  double break_s = 0.5;
  /// A side-push follows a line when a robot that was in it selects the action named
  /// side_push_action while the line holds or up to this long after it ended, s.
  double side_push_within_s = 10;
  std::string side_push_action = "side-push";  ///< the action's name in the rules
};

/// The longest `time_limit_s` a scenario may set, simulated s (the loader's range; lab's checks
/// of result files bound times by it).
inline constexpr double max_time_limit_s = 1e9;

/// A whole scenario file.
struct scenario {
  std::string name;         ///< "name" key, default the file's stem
  std::string path;         ///< the file it came from ("" for parse_scenario text)
  std::string description;
  double time_limit_s = 600;
  std::uint64_t seed = 1;   ///< default seed when the caller does not give one
  arena_spec arena;
  lamp_spec lamp;
  physics_params physics;
  placement_spec placement;
  line_spec line;                  ///< what counts as a line of robots ([line])
  std::vector<robot_spec> robots;
  std::vector<box_spec> boxes;
  std::vector<event_spec> events;  ///< sorted by time (stable: file order within a time)
  /// The robot models robots name (robot_spec::model), loaded with the file: a name is
  /// robots/NAME.toml in the scenario's folder or the nearest folder above it that has one,
  /// else found as `--model NAME` is (sim/data_dir.hpp); a path (with '/' or ending in .toml)
  /// is relative to the scenario. A top-level `model` is the scenario's own: physics.robot
  /// and the body's [physics] keys (mass, wheel force, curves) start from it.
  std::map<std::string, robot_model> models;
  std::string model;  ///< the top-level `model` as written; empty: the Khepera defaults
  /// Every file read for it, in order: the file itself (load_scenario), its includes and the
  /// robot model files (what a tool's outputs must not overwrite).
  std::vector<std::string> files;
};

/// Reads and checks a scenario file. A key `include = "base.toml"` (path relative to the
/// file) reads that file first; this file's keys then override its keys table by table
/// (arrays of robots/boxes/events are appended). Throws scenario_error naming file, line, key.
scenario load_scenario(const std::string& path);

/// The same, from text; `name` is used as the file name in messages. `include` is resolved
/// relative to `base_dir` (default: the current directory).
scenario parse_scenario(const std::string& text, const std::string& name,
                        const std::string& base_dir = ".");

/// One `--physics KEY=VALUE`: a [physics] key set in every scenario of a run or batch.
struct physics_override {
  std::string key;    ///< a [physics] key, e.g. "step_s"
  std::string value;  ///< its value as TOML text: "0.002", "[0, 8, 10]"
};

/// Parses "KEY=VALUE"; throws scenario_error naming the flag and the key when the form is wrong
/// or the key unknown (the value is checked when applied).
physics_override parse_physics_override(const std::string& text);

/// Sets each override's key in `s.physics`, as if it were the last line of its [physics]
/// table, with the same checks (range, type, the control cycle a whole number of steps);
/// throws scenario_error naming the flag and the key.
void apply_physics_overrides(scenario& s, const std::vector<physics_override>& overrides);

/// The range a numeric [physics] key takes, in its unit (step_s: 1e-05..10 s); nullopt for a
/// key that is not one.
std::optional<std::pair<double, double>> physics_key_range(std::string_view key);

/// The x, mm, at or past which a box's rightmost point touches the goal (the right wall):
/// goal_tolerance_mm from it, less the skin Box2D keeps between bodies (0.15 mm).
double goal_line_mm(const scenario& s);

/// The bodies the scenario places itself (a fixed x_mm or y_mm, in [[robots]], [[boxes]] and
/// add events) lie wholly on the table (a box by its rotated footprint, a robot by its own
/// model's body), no two fixed ones overlap (by more than 1 mm: touching is allowed), and in a
/// static trial (no placement.replace_boxes_at_goal) no box starts at the goal. Throws
/// scenario_error naming the file, the table's line and its key ("boxes[0].x_mm"); `flags`,
/// when not empty, is added as what changed the sizes ("with --physics ..."). The lamp is a
/// point, not a body: it may stand anywhere. load_scenario and apply_physics_overrides call it.
void check_bodies(const scenario& s, const std::string& flags = "");

/// The physics in effect as a JSON object, every [physics] key with its value, keys sorted:
/// the same physics gives the same text (experiment, compare and improve record it).
std::string physics_json(const physics_params& p);
/// The [line] keys in effect as a JSON object (sorted keys), recorded beside the physics.
std::string line_json(const line_spec& l);

/// "add_robot", "heavy", ... (for traces and messages).
const char* to_string(event_action a);
const char* to_string(box_kind k);

}  // namespace sbs::sim
