#pragma once
// Runtime coverage (docs/evidence.md): how many robot-cycles the robots spent in each set and
// state, and which behavior the set's decision table picks there (or the default). Counted by
// `sbs experiment` (lab/experiment.cpp) and from an `sbs run --trace` CSV; read by
// `sbs lint --runs` (lint_runs.hpp). Keyed by names, not indices, so that counts from
// different processes and shards add up.
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "compile.hpp"

namespace sbs {

/// Robot-cycles of one set in one state vector.
struct coverage_cell {
  long cycles = 0;     ///< robot-cycles spent there (one per robot per control cycle)
  std::string winner;  ///< the table's winner there (behavior ID); "" = the default
  bool operator==(const coverage_cell&) const = default;
};

/// Robot-cycles per set and state, summed over robots, cycles and runs.
struct run_coverage {
  /// set name -> (names of the true states, in the model's order) -> cycles and winner.
  std::map<std::string, std::map<std::vector<std::string>, coverage_cell>> sets;
  /// set name -> its members' IDs, so that a member that never won shows with 0 cycles.
  std::map<std::string, std::vector<std::string>> members;

  /// Adds `o`'s counts (winners and members are the same for the same rules).
  void add(const run_coverage& o);
  /// All robot-cycles of `set` (0 if the runs never were in it).
  long set_cycles(const std::string& set) const;
  /// Robot-cycles in which behavior `id` was the winner in `set`.
  long behavior_cycles(const std::string& set, const std::string& id) const;
  bool empty() const { return sets.empty(); }
  bool operator==(const run_coverage&) const = default;
};

/// Cheap per-run counter: indices, no strings, one hash-map increment per robot-cycle.
class coverage_counter {
 public:
  /// One robot-cycle in situation `situation` (index into model::situations, -1 = none) and
  /// state vector `s`.
  void count(int situation, state_vector s);
  /// The counts by name, with each state's winner from `rules`' tables.
  run_coverage named(const compiled_rules& rules) const;

 private:
  std::map<std::pair<int, state_vector>, long> cells_;
  std::pair<int, state_vector> last_key_{-2, 0};
  long* last_ = nullptr;  ///< robots stay in one state for many cycles: skip the lookup then
};

/// A JSON document or trace that cannot be read as coverage; what() names the file and place.
class coverage_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// docs/evidence.md's shape: [{"set", "cycles", "states": [{"true", "cycles", "winner"}],
/// "behaviors": [{"id", "cycles"}]}], sets by name, states by cycles (most first).
nlohmann::json coverage_to_json(const run_coverage& c);
/// Reads coverage_to_json's shape; `file` names it in errors.
run_coverage coverage_from_json(const nlohmann::json& j, const std::string& file);

/// Counts a trace CSV written by `sbs run --trace` (runtime/trace.hpp's columns) with the
/// winners of `rules` (the rules the run used). Rows in situation "?" are skipped.
run_coverage coverage_from_trace(std::string_view csv, const compiled_rules& rules,
                                 const std::string& file);

}  // namespace sbs
