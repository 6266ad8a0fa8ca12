#pragma once
// How each behavior of a set fared in runs (`sbs explain FILE --set NAME --runs RESULTS`): the
// robot-cycles in which its IF part held, how many of them it won under the conflict rule, and
// which behaviors won the rest. Read from the runs' coverage (run_coverage.hpp), so it answers
// "why does this behavior never act": its IF part never holds, or something always beats it.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "compile.hpp"
#include "run_coverage.hpp"

namespace sbs {

/// One member of the set.
struct behavior_in_runs {
  int behavior = -1;          ///< index into model::behaviors
  long held = 0;              ///< robot-cycles with the set active in which its IF part held
  long won = 0;               ///< of those, the cycles it was the winner
  long held_any_set = 0;      ///< robot-cycles in any set of the runs in which its IF part held
  std::map<std::string, long> beaten_by;  ///< winner's ID -> cycles it held and that one won
  double won_share() const { return held > 0 ? double(won) / held : 0.0; }
  /// beaten_by, most cycles first (ties by ID).
  std::vector<std::pair<std::string, long>> beaten_by_most() const;
};

/// The set in the runs.
struct set_in_runs {
  int set = -1;            ///< index into model::sets
  long set_cycles = 0;     ///< robot-cycles with the set active
  long all_cycles = 0;     ///< robot-cycles of the runs, all sets
  long default_cycles = 0; ///< cycles of the set in which no behavior held: the default ran
  std::vector<behavior_in_runs> members;  ///< in the set's precedence order
};

/// Counts `set`'s members (an index of rules.model.sets) over `runs`. States the file does not
/// declare (runs of another version) are a coverage_error naming the state.
set_in_runs behaviors_in_runs(const compiled_rules& rules, int set, const run_coverage& runs);

/// {"set", "set_cycles", "all_cycles", "default_cycles", "behaviors": [{"id", "action",
/// "held", "won", "won_share", "held_any_set", "beaten_by": [{"id", "cycles"}]}]}.
nlohmann::json behaviors_in_runs_json(const compiled_rules& rules, const set_in_runs& r);

}  // namespace sbs
