#pragma once
// What the page sees of the run: one immutable picture of the world taken at a cycle boundary
// by the simulation thread and handed to any number of HTTP threads (shared_ptr). Its JSON
// (docs/studio.md's /api/state shape) is made once, by the first reader that asks for it, so the
// simulation thread never pays for serializing.
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lang/compile.hpp"
#include "runtime/recognizer.hpp"
#include "runtime/robot_model.hpp"

namespace sbs::studio {

/// One robot at the boundary.
struct robot_view {
  std::string name;
  double diameter_mm = 0;  ///< its body (its robot model), mm
  double x_mm = 0, y_mm = 0, heading_deg = 0;  ///< pose after the cycle's physics
  std::string status = "active";               ///< active, broken, removed, off (not switched on yet)
  bool decided = false;      ///< its controller has run at least once (the fields below hold)
  double decided_s = 0;      ///< time of the frame it decided from, s
  int situation = -1;        ///< index into rules->model.situations
  int behavior = -1;         ///< running behavior's index, -1 the default
  int action = -1;           ///< index into rules->model.actions, -1 in a pause
  bool pause = false;        ///< the recognizer's own pause
  state_vector states = 0;   ///< the declared states that held
  std::array<int, 8> proximity{}, light{};  ///< the frame's raw readings (docs/khepera.md)
  recognizer_state recognizer;              ///< M, T and its counters after the update
  std::array<double, 2> command_mm_s{};     ///< wheel speeds sent, mm/s [left, right]
  std::shared_ptr<const compiled_rules> rules;  ///< the rules its indices refer to
  /// Its body as its panel draws it: the 8 sensors' mounts (robot frame, mm, deg) and the
  /// raw levels its states compare readings with (object, presence: proximity counts; the
  /// light reading in the dark, the largest reading).
  std::array<sensor_mount, 8> sensors{};
  double object_threshold = 0, presence_threshold = 0, light_dark = 500, reading_max = 1023;
};

/// One box at the boundary.
struct box_view {
  std::string name;
  double x_mm = 0, y_mm = 0, angle_deg = 0;
  double w_mm = 0, h_mm = 0;
  bool at_goal = false;
  double at_goal_s = -1;  ///< when it first reached the goal in this run, s (-1 not yet)
  std::string kind;  ///< light or heavy
};

/// A line of robots at the boundary (sim/line_watch.hpp): counted, and holding now.
struct line_view {
  std::string box;                  ///< the box its head pushes
  std::vector<std::string> robots;  ///< the head first, then each one queued behind
};

/// The rule file as loaded: the version in use, and what its last save said.
struct rules_status {
  std::string file;
  long version = 0;               ///< rule files loaded so far (1 = the one at start)
  nlohmann::json diagnostics = nlohmann::json::array();  ///< of the last save [{line, column, severity, code, message}]
  std::string diagnostics_text;   ///< the same, GCC style with source lines (for the page)
  bool refused = false;           ///< the last save had errors: the previous rules still run
  bool gone = false;              ///< the file is not there now: the previous rules still run
  nlohmann::json lint = nlohmann::json::object();  ///< of the rules in use: coverage per set, dead rules
};

/// The table (static for a run).
struct arena_view {
  double w_mm = 0, h_mm = 0, lamp_x_mm = 0, lamp_y_mm = 0, robot_d_mm = 0, cycle_s = 0.1;
  double time_limit_s = 0;
};

struct snapshot_data {
  std::uint64_t seq = 0;     ///< publication number: every new snapshot has a larger one
  long run = 0;              ///< restarts so far (0 = the first run)
  long cycle = 0;            ///< cycles done in this run
  double time_s = 0;         ///< simulated time, s
  bool running = true;       ///< not paused and not at the time limit
  bool finished = false;     ///< the run reached its time limit
  bool loading = false;      ///< a restart's world is being built: no robots or boxes yet
  bool waiting_for_page = false;  ///< at 0 s until a page opens (session_options::wait_for_page)
  std::string error;         ///< why the run could not start or go on ("" when it runs)
  double speed = 1;          ///< simulated s per wall s; 0 = as fast as possible
  std::string scenario;      ///< its name among /api/scenarios
  std::uint64_t seed = 0;
  arena_view arena;
  std::vector<std::string> situations, sets;  ///< names, of the rules in use
  std::vector<robot_view> robots;
  std::vector<box_view> boxes;
  std::vector<line_view> lines;  ///< the lines that hold (held the scenario's line.min_hold_s)
  std::shared_ptr<const rules_status> rules;
};

class snapshot {
 public:
  explicit snapshot(snapshot_data d) : d_(std::move(d)) {}
  const snapshot_data& data() const { return d_; }
  /// docs/studio.md's /api/state JSON (the keys it lists).
  const std::string& json() const;
  /// The `rules` event's JSON: file, version, refused, diagnostics, diagnostics_text, lint.
  static nlohmann::json rules_json(const rules_status& r);

 private:
  snapshot_data d_;
  mutable std::once_flag once_;
  mutable std::string json_;
};

/// The JSON of `sbs explain` for robot `name`'s present set and states, with the robot's
/// name and situation; null when there is no such robot or it has not decided yet.
nlohmann::json explain_robot(const snapshot& s, const std::string& name);

}  // namespace sbs::studio
