#pragma once
// The studio's run: the rules on a scenario, on a thread of its own that never waits for a
// client. At cycle boundaries it publishes snapshots (at most `publish_hz` a second of wall
// time, and at every pause, step, reload and restart), polls the rule file (hot reload: a
// good save goes into every robot at the next boundary, a broken one is kept as diagnostics
// while the old rules run) and obeys the controls (pause, step, speed, restart).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"
#include "studio/snapshot.hpp"

namespace sbs::studio {

/// A session that cannot start (rules with errors, a bad scenario): the message says why.
class session_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A scenario the run can restart with: its name (path under the directory, no .toml) and file.
struct scenario_entry {
  std::string name, path;
};

struct session_options {
  std::string rules_file;               ///< FILE, watched
  std::string scenario;                 ///< the first run's scenario file
  std::vector<scenario_entry> scenarios;  ///< what restart may choose (the first one added if missing)
  std::optional<std::uint64_t> seed;    ///< default: the scenario's
  double speed = 1;                     ///< simulated s per wall s; 0 = as fast as possible
  double reload_poll_s = 0.2;           ///< wall s between looks at the rule file
  double reload_quiet_s = 1.0;          ///< a save is taken once unchanged this long (wall s)
  double publish_hz = 30;               ///< most snapshots a wall second while running
  std::vector<sim::physics_override> physics;  ///< --physics KEY=VALUE, set in every scenario run
  /// The first run waits at 0 s until page_seen() (sbs studio: a page opened late still sees
  /// the start); false: it runs at once.
  bool wait_for_page = false;
  /// Where the session says what it did (reloads, refused saves); may be empty.
  std::function<void(const std::string&)> log;
};

/// The speeds a run goes at, in simulated seconds per wall second: 0 (as fast as it goes)
/// or from min_speed to max_speed. Slower would freeze the run between two cycles.
inline constexpr double min_speed = 0.1, max_speed = 1000;
/// Whether `v` is one of them.
bool speed_allowed(double v);
/// The rule in words: "0 (as fast as it goes) or from 0.1 to 1000".
std::string speed_range_text();

/// What a control request did.
struct control_result {
  int status = 200;                       ///< HTTP status: 200, or 400 with `error`
  std::string error;
  std::shared_ptr<const snapshot> state;  ///< the state after the command
};

/// The shipped scenarios under `dir` (recursively, every *.toml that loads and has robots),
/// sorted by name ("eight-robots/s2", "s1", ...).
std::vector<scenario_entry> list_scenarios(const std::string& dir);

class session {
 public:
  /// Compiles the rules and loads the scenario (throws session_error with the diagnostics or
  /// the scenario's message); the run starts with start().
  explicit session(session_options o);
  ~session();
  session(const session&) = delete;
  session& operator=(const session&) = delete;

  void start();
  /// Ends the run and joins its thread; wakes every waiting reader.
  void stop();

  /// The latest snapshot (never null once constructed).
  std::shared_ptr<const snapshot> latest() const;
  /// Waits up to `timeout` for a snapshot with seq > `seq` (or stop()); returns the latest.
  std::shared_ptr<const snapshot> wait_newer(std::uint64_t seq, std::chrono::milliseconds timeout) const;
  /// Counts rule loads and refused saves (the `rules` event is sent when it changes).
  std::uint64_t rules_events() const { return rules_events_.load(); }
  bool stopped() const { return quit_.load(); }

  /// POST /api/control's body. Waits (bounded) for the state the command leads to; a restart
  /// answers at once with the new run's loading picture (its world is built on the run thread).
  control_result control(const nlohmann::json& body);
  const std::vector<scenario_entry>& scenarios() const { return o_.scenarios; }
  /// A page opened (GET / or /api/events) or a control came: a run waiting for one starts.
  void page_seen();

  /// The rules in use (or about to be): what the last save that compiled holds.
  std::shared_ptr<const compiled_rules> rules() const;

  /// Cycles run so far in this session, all runs together (for tests and benchmarks).
  long total_cycles() const { return total_cycles_.load(); }

 private:
  void thread_main();
  void run_once(const std::string& scenario_path, const std::string& scenario_name, std::uint64_t seed, long run);
  bool poll_rules(bool force);  // true when the status changed
  /// Makes `d` the latest snapshot (numbered, with the controls and rules of now), unless it
  /// is of a run a restart has ended.
  void publish(snapshot_data d);
  void publish_locked(snapshot_data d);  // m_ held
  std::shared_ptr<const snapshot> wait_for(std::uint64_t after_seq, const std::function<bool(const snapshot&)>& done);

  session_options o_;
  std::thread thread_;
  std::atomic<bool> quit_{false};
  std::atomic<bool> end_run_{false};     ///< end the present run (restart or stop)
  std::atomic<long> total_cycles_{0};
  std::atomic<std::uint64_t> rules_events_{0};

  // Guarded by m_: controls, the latest snapshot, the rules.
  mutable std::mutex m_;
  mutable std::condition_variable published_;  ///< a new snapshot
  std::condition_variable wake_;               ///< a control for the run thread
  std::shared_ptr<const snapshot> latest_;
  bool paused_ = false;
  bool page_seen_ = false;     ///< see session_options::wait_for_page
  long steps_ = 0;             ///< single steps asked for while paused
  double speed_ = 1;
  bool speed_changed_ = false;
  std::optional<std::pair<std::string, std::uint64_t>> restart_;  ///< scenario name, seed
  std::shared_ptr<const compiled_rules> rules_;    ///< the rules in use (or about to be)
  std::shared_ptr<const compiled_rules> pending_;  ///< loaded, not yet in the robots
  std::shared_ptr<const rules_status> status_;
  std::uint64_t seq_ = 0;
  long run_ = 0;  ///< the present run's number: restarts asked for so far
  std::chrono::steady_clock::time_point last_poll_{};
  std::unique_ptr<class save_watcher> watch_;
};

}  // namespace sbs::studio
