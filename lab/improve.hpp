#pragma once
// `sbs improve` (docs/evidence.md): a search for a better rule file in the spirit of automatic
// design for robot swarms (AutoMoDe with irace). Candidates are edits of FILE (a number of an
// action or of the recognizer, a behavior's action, a behavior added for a coverage gap the
// runs spend time in); each round races the incumbent and its mutants on the same trial
// seeds, block after block, dropping a candidate that is worse than the best with
// significance (exact McNemar on the paired trials, 5%); the best of a round becomes the
// incumbent. The budget counts simulated runs. The winner is then compared with FILE
// (lab/compare.hpp) on held-out seeds that the search never used.
//
// Every run of a round is one task of a batch (lab/improve_batch.hpp): a batch runs on local
// threads or is dispatched to other machines, and its outcomes come back in task order, so
// the search is the same for any --jobs and any split of its batches.
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lang/rule_edit.hpp"
#include "runtime/robot_model.hpp"
#include "lab/compare.hpp"
#include "lab/improve_batch.hpp"

namespace sbs::sim {

/// What the search is.
struct improve_config {
  std::string rules_file;  ///< FILE, as given (for names in reports)
  std::string text;        ///< FILE's text
  std::vector<std::string> situations{"S1"};  ///< the paper's static situations it is judged on
  long budget = 2000;      ///< simulated runs the search may use (the held-out test comes on top)
  std::uint64_t seed = 1;  ///< everything derives from it: trial seeds, mutations
  bool keep_conditions = false;  ///< numbers only: the file's IF parts and actions stay
  /// Situation-specific edits only: behaviors added to, or actions changed in, the set each
  /// searched situation activates (its own members), no numbers (actions and the recognizer
  /// are shared by every set). Asks whether per-situation sets beat a shared one.
  bool own_set = false;
  int held_out_trials = 100;     ///< trials per situation of the held-out comparison
  double time_limit_s = 0;       ///< per trial, simulated s; 0 = the scenario's
  std::string scenario_dir;      ///< folder of s1.toml .. (sim/scenarios)
  std::vector<physics_override> physics_overrides;  ///< --physics, set in every scenario
  /// Trials per situation per racing step (a block), and candidates per round (incumbent
  /// included); 0 = from the budget (improve_plan).
  int block = 0;
  int candidates = 0;
  int max_blocks = 10;  ///< racing steps a round may take at most
  /// A round starts only with budget for this many racing steps of all its candidates (fewer
  /// candidates when short): a mutant never replaces the incumbent on one block's evidence.
  int min_blocks = 3;
  double alpha = 0.05;  ///< significance of a drop (exact McNemar, two-sided)
};

/// Bad configuration (a budget too small for one round, a situation FILE lacks, ...).
class improve_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The block size and candidates per round the search uses for `c` (its own values when set).
struct improve_plan {
  int block = 0, candidates = 0;
  long smallest_budget = 0;  ///< runs for a baseline block and one round of two candidates
};
improve_plan plan_search(const improve_config& c);

/// One round of the race.
struct improve_round {
  int index = 0;        ///< 1-based
  int candidates = 0;   ///< raced, incumbent included
  int blocks = 0;       ///< racing steps taken
  long runs = 0;        ///< simulated runs used
  int trials = 0;       ///< paired trials (all situations) the survivors ran
  int left = 0;         ///< candidates not dropped at the end
  int best_successes = 0;       ///< the round's best candidate, on `trials`
  int incumbent_successes = 0;  ///< the round's incumbent, on the trials it ran
  int incumbent_trials = 0;
  bool improved = false;        ///< a mutant won the round and is the new incumbent
  std::vector<rule_edit> tried; ///< the mutants' new edits, in candidate order
};

/// What the search found and how it did on held-out seeds.
struct improve_result {
  improve_config config;
  improve_plan plan;
  std::vector<rule_edit> edits;  ///< the winner's edits of FILE that its text has (net_edits), in the order found
  int edits_found = 0;           ///< the edits the winner was made of, in turn (a number may change twice)
  std::vector<std::string> edit_text;  ///< each in words (describe_edit)
  /// NEW.sbs: FILE with the winner's edits marked, formatted like `sbs fmt`, when it is kept;
  /// else FILE formatted, unedited.
  std::string winner_text;
  std::string best_text;         ///< FILE with the winner's edits, kept or not
  long runs = 0;                 ///< simulated runs the search used (<= budget)
  std::vector<improve_round> rounds;
  comparison held_out;           ///< A = FILE, B = the winner, on held-out seeds
  long held_out_runs = 0;
  std::uint64_t search_seed = 0, held_out_seed = 0;  ///< base seeds of the two trial families
  int held_out_seed_collisions = 0;  ///< held-out trial seeds the search also ran (checked: 0)
  bool kept = false;  ///< the winner beats FILE on the held-out seeds (pooled McNemar, 5%) and
                      ///< is worse in no situation
};

/// Progress: round, candidates left, best successes / trials of the round, runs used.
struct improve_progress {
  int round = 0, left = 0, best_successes = 0, trials = 0;
  long runs = 0, budget = 0;
};

/// Runs the search; `run` executes each batch (local threads: run_batch_local). `held_out`
/// runs a whole experiment (the comparison's two sides). Throws improve_error for a bad
/// config, experiment_error / scenario_error from the runs.
improve_result run_improve(const improve_config& c, const batch_runner& run, unsigned held_out_jobs,
                           const std::function<void(const improve_progress&)>& progress = {});

/// The Khepera's limits on a number (runtime/robot_model.hpp): wheel speeds within
/// +-max_wheel_speed_mm_s in whole speed steps, turning speeds above 0, durations in whole
/// control cycles, angles within +-180 deg (sign kept), raw readings within the IR range,
/// lengths in whole encoder pulses. Returns the value as the robot would run it, in the
/// site's unit.
double clamp_to_robot(const number_site& n, double value, const robot_model& robot);

/// The text report (stdout of `sbs improve`) and the JSON report (--json).
std::string format_improve(const improve_result& r);
std::string improve_json(const improve_result& r);

}  // namespace sbs::sim
