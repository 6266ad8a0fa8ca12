#pragma once
// The paper's experiments (section IV) as a batch: N random initial positions per static
// situation (S1..S4) and the 12 ordered situation changes, each one full simulated run.
// The batch is a flat list of tasks; a task's seed derives from (base seed, its name, its
// index) only, so any split of the list (threads, --shard K/N over a cluster) runs the same
// trials and gives the same numbers. Raw per-trial results are kept so that shards can be
// merged and the statistics recomputed exactly (lab/experiment_report.hpp).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lang/compile.hpp"
#include "lang/run_coverage.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {

/// One robot's situation change in a static trial (the results JSON's `changes`).
struct trial_change {
  double time_s = 0;    ///< the cycle it happened in, simulated s
  std::string to;       ///< the situation entered (the rule file's name; "?" for none)
  /// The nearest other robot on the table then, centre to centre, whole mm; -1 when alone.
  double near_mm = -1;
  /// The box within the robot's sensing reach of its body then (the nearest; robot_model::
  /// proximity_reach_mm, edge to edge): 0 none, 1 light, 2 heavy.
  int box = 0;
  bool operator==(const trial_change&) const = default;
};

/// One static trial: one random initial placement of one situation's scenario.
struct trial_result {
  std::string situation;     ///< "S1".."S4": the scenario and the true situation
  int index = 0;             ///< trial number within its situation, 0-based
  std::uint64_t seed = 0;    ///< the world's seed (derive_seed(base, situation, index))
  bool success = false;      ///< every box touched the goal within the time limit
  double success_s = -1;     ///< when, simulated s; -1 without success
  double end_s = 0;          ///< simulated s when the run ended
  double robot_s = 0;        ///< robot-time: sum over robots of their active time, s
  double true_s = 0;         ///< of that, time spent recognizing the true situation, s
  std::map<std::string, long> fired;  ///< selections per behavior ID ("default" too)
  /// Lines of robots (sim/line_watch.hpp, the scenario's [line] keys): line events, how many a
  /// side-push followed, and the time the lines held, simulated s (summed over lines).
  long line_events = 0, line_side_push = 0;
  double line_s = 0;
  /// Fingerprint of the world at its start (every robot's and box's pose, every box's size):
  /// the same for any rules on the same trial (`sbs compare` checks it).
  std::uint64_t world = 0;
  /// Per robot name, its situation changes in order, the first at its first cycle (recorded by
  /// run_trial with `history`; empty in results written before they were).
  std::map<std::string, std::vector<trial_change>> changes;
  /// Robot-cycles per set and state (experiment_config::coverage; summed into
  /// experiment_data::coverage and not kept per trial in the JSON).
  run_coverage coverage;
};

/// One ordered situation change (paper IV-B), run once from its own seed.
struct transition_result {
  std::string from, to;      ///< "S1" -> "S3"
  std::string scenario;      ///< scenario file stem, "s1-to-s3"
  std::uint64_t seed = 0;
  double change_s = 0;       ///< simulated time of the change (the scenario's first event), s
  /// Every robot on the table after the change came to recognize `to`.
  bool recognized = false;
  /// Slowest robot's delay from the change to its first cycle in `to`, s; -1 if not recognized.
  double seconds = -1;
  /// Per robot present after the change: its delay, s, or -1 if it never recognized `to`.
  std::map<std::string, double> robot_seconds;
  /// Robots already in `to` at their first cycle after the change (never left it, or had
  /// recognized it before): their delay is 0 but says nothing about adapting.
  std::vector<std::string> already;
  std::uint64_t world = 0;  ///< fingerprint of the world's start (trial_result::world)
};

/// Where a behavior is written, for "never fired" reports.
struct behavior_ref {
  std::string id;   ///< "B-12"
  int line = 0;     ///< line in the .sbs file
  bool operator==(const behavior_ref&) const = default;
};

/// What a batch is. Same config => same tasks and seeds.
struct experiment_config {
  std::string rules_file;                 ///< the .sbs file, as given (for names in reports)
  /// rules_hash() of the text that ran: parts of one batch are matched by it, not by the
  /// path ("" in results written before it was recorded).
  std::string rules_hash;
  std::uint64_t seed = 1;                 ///< base seed (--seed)
  int trials = 30;                        ///< trials per situation (paper: 30)
  std::vector<std::string> situations{"S1", "S2", "S3", "S4"};  ///< static situations to run
  bool transitions = true;                ///< also the 12 changes
  /// Simulated time limit per static trial, s; 0 = the scenario's (base.toml: 600 s).
  double time_limit_s = 0;
  std::string scenario_dir;               ///< folder with s1.toml .. s4-to-s3.toml
  int shard_index = 0, shard_count = 1;   ///< run tasks j with j % count == index
  /// Count robot-cycles per set and state in the static trials (docs/evidence.md, runtime coverage).
  bool coverage = true;
  /// --physics KEY=VALUE: set in every scenario of the batch, after its file (sim/scenario.hpp).
  std::vector<physics_override> physics_overrides;
  /// Static situations' scenarios already loaded (overrides applied), used instead of reading
  /// scenario_dir again (`sbs improve`'s held-out test runs on what its search ran on). Null:
  /// load them. Not written to results.
  std::shared_ptr<const std::map<std::string, scenario>> loaded;
};

/// A batch's results (one shard's, or merged). Tasks are kept in task order.
struct experiment_data {
  experiment_config config;
  /// Per situation name, the behaviors of the set it activates (for never-fired reports).
  std::map<std::string, std::vector<behavior_ref>> set_behaviors;
  std::vector<trial_result> trials;
  /// The trials carry line counts (trial_result::line_events ...); false for results written
  /// before they were counted (their JSON has no `lines_counted`).
  bool lines_counted = true;
  std::vector<transition_result> transitions;
  /// Shards this data holds (sorted); {0..count-1} or empty when complete.
  std::vector<int> shards;
  /// Robot-cycles per set and state over the static trials (empty without config.coverage).
  run_coverage coverage;
  /// The physics in effect, a JSON object (sim::physics_json of the batch's scenarios, which
  /// must agree); "" for results written before it was recorded.
  std::string physics;
  /// The [line] keys the line counts used, a JSON object (sim::line_json); "" when not recorded.
  std::string line;
  /// Per static situation, the time limit its trials ran with, simulated s: --time, else its
  /// scenario's time_limit_s (empty in results written before it was recorded).
  std::map<std::string, double> time_limits_s;
  /// Per static situation that no run can succeed in, why (lab/scenario_bounds.hpp).
  std::map<std::string, std::string> notes;
};

/// The first [physics] key whose values differ between two physics JSON objects (text), as
/// "key 'step_s': 0.01 vs 0.002"; "" when they agree. A missing record counts as a difference.
std::string first_physics_difference(const std::string& a, const std::string& b);

/// A batch's scenario for a situation (or the change `from` -> `to`) in `dir`, with the
/// batch's --physics set: experiment, improve and improve's shards all load them here.
scenario load_task_scenario(const std::string& dir, const std::vector<physics_override>& physics,
                            const std::string& situation, const std::string& from = "", const std::string& to = "");

/// The 12 ordered changes, in the order reported: S1->S2, S1->S3, S1->S4, S2->S1, ...
std::vector<std::pair<std::string, std::string>> all_transitions();

/// The rules' provenance: FNV-1a 64 of the file's bytes as 16 hex digits, so an edit to the
/// same path gives another hash and the same text at another path the same one.
std::string rules_hash(std::string_view text);

/// Trial seed from (base, name, index) only: SplitMix64 of the base, mixed with an FNV-1a
/// hash of the name, mixed again after adding the index. Independent of thread count and
/// shard; distinct bases give distinct trial worlds (no base/index symmetry).
std::uint64_t derive_seed(std::uint64_t base, const std::string& name, int index);

/// Wilson score interval for `k` successes out of `n` at 95% (z = 1.96); {0, 1} for n = 0.
std::pair<double, double> wilson_interval(int k, int n);

/// One task of a batch: a static trial or a change.
struct experiment_task {
  bool is_transition = false;
  std::string situation;   ///< static: "S1"; change: "S1-to-S3" as a name for the seed
  std::string from, to;    ///< change only
  int index = 0;           ///< static: trial number; change: 0
  std::size_t global = 0;  ///< position in the whole batch's task list (shard key)
};

/// The whole batch's task list (every shard's), in order: situations' trials, then changes.
std::vector<experiment_task> batch_tasks(const experiment_config& c);
/// The tasks of the config's shard.
std::vector<experiment_task> shard_tasks(const experiment_config& c);

/// Runs `count` jobs on `threads` workers (0 = hardware concurrency). job(i) must write only
/// its own result slot. `progress(done, count)` is called (serialized) after each job. The
/// first exception thrown by a job is rethrown after every worker stopped. A raised stop flag
/// (lab/batch_stop.hpp) starts no further job and throws batch_interrupted.
void parallel_for(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& job,
                  const std::function<void(std::size_t, std::size_t)>& progress = {});

/// Runs one static trial (scenario of its situation) and condenses the run; with `history`
/// it keeps each robot's situation changes (trial_result::changes).
trial_result run_trial(const compiled_rules& rules, const scenario& scen,
                       const std::string& situation, int index, std::uint64_t base_seed,
                       double time_limit_s, const run_options& extra = {},
                       bool coverage = false, bool history = false);

/// Fingerprint of a world's start: robot and box poses and box sizes (FNV-1a of their bits).
std::uint64_t world_fingerprint(const world& w);

/// Runs one change scenario; the run ends once every robot present after the change
/// recognized `to`, or at the scenario's time limit.
transition_result run_transition(const compiled_rules& rules, const scenario& scen,
                                 const std::string& from, const std::string& to,
                                 std::uint64_t base_seed);

/// Condenses a finished run into a trial result (true situation = `situation`, which the
/// rule file calls `rule_situation`; "" = the same name).
trial_result summarize_trial(const run_result& r, const std::string& situation, int index,
                             std::uint64_t seed, const std::string& rule_situation = "");

/// The rule file's name for one of the paper's global situations: "S1" (not M, T), "S2" (M, T),
/// "S3" (M, not T), "S4" (not M, not T) name the file's situation that covers the same (M, T),
/// so a file calling them `alone-easy`, ... runs the paper's batch. Other names are kept.
std::string rule_situation(const model& m, const std::string& paper_situation);

/// Scenario file of a static situation ("S1" -> DIR/s1.toml) and of a change.
std::string situation_scenario_path(const std::string& dir, const std::string& situation);
std::string transition_scenario_path(const std::string& dir, const std::string& from,
                                     const std::string& to);

/// Runs the config's shard of the batch on `threads` workers with `progress` as above.
/// Throws scenario_error for a missing or bad scenario file.
experiment_data run_experiment(std::shared_ptr<const compiled_rules> rules,
                               const experiment_config& c, unsigned threads,
                               const std::function<void(std::size_t, std::size_t)>& progress = {});

/// Per situation, the behaviors of its set with their lines (from the compiled model).
std::map<std::string, std::vector<behavior_ref>> behaviors_by_situation(const compiled_rules& r);

}  // namespace sbs::sim
