#pragma once
// `sbs lint FILE --runs RESULTS...` (docs/evidence.md): the static coverage gaps ranked by the
// robot-time the runs spent in them, and `never-fired` notes for behaviors that never won a
// cycle. Works on lint's result after the fact, so the analyses stay as they are.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compile.hpp"
#include "lint.hpp"
#include "run_coverage.hpp"

namespace sbs {

/// The robot-time one set's uncovered states took.
struct gap_time {
  std::string set;
  long cycles = 0;      ///< robot-cycles in the set's uncovered states (the default ran)
  long set_cycles = 0;  ///< all robot-cycles in the set
  /// Per cube of the (reordered) coverage report, its robot-cycles.
  std::vector<long> cube_cycles;
  long other_cycles = 0;  ///< in uncovered states of no listed cube (a truncated list)
  double share() const { return set_cycles > 0 ? double(cycles) / set_cycles : 0.0; }
};

/// Ranks `r`'s coverage reports and their cubes by the robot-cycles `runs` spent in them
/// (most first), adds the cycles to the coverage-gap messages with the costliest cubes as
/// notes (those findings reordered likewise), and appends a `never-fired` note at the line of
/// every behavior that is a member of a set the runs visited and never won a cycle there.
/// `rules` is the file lint checked. Returns the time per set, in the new report order.
std::vector<gap_time> rank_by_runs(lint_result& r, const compiled_rules& rules,
                                   const run_coverage& runs);

/// Adds "cycles", "share", "set_cycles", "cube_cycles" (and "other_cycles") to the coverage
/// entries of `file` in lint's JSON `coverage` array (append_lint_json's).
void add_runs_json(nlohmann::json& coverage, const std::string& file,
                   const std::vector<gap_time>& times);

}  // namespace sbs
