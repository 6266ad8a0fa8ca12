#pragma once
// `sbs lint FILE --runs TRACES` (docs/lint.md, "Flapping"): what the robots of recorded runs
// did over time, read from `sbs run --trace` CSVs. Two findings:
// - `flapping`: a robot's situation goes A -> B -> A with the stay in B shorter than the
//   recognizer's t_M, more than N times: with the robots, their counts, which recognizer input
//   flipped at the changes (M or T), whether another robot was near, the states that held;
// - `oscillation`: a robot's behavior alternates A, B, A, B ... cycle by cycle for more than
//   k cycles (the classic oscillation of behavior-based control), with the situation and
//   states in which it happened.
#include <array>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "compile.hpp"
#include "diagnostic.hpp"

namespace sbs {

/// One robot-cycle of a trace, as the flapping analysis reads it.
struct trace_cycle {
  double time_s = 0;
  bool has_pose = false;           ///< false on a real robot's trace (no x, y)
  double x_mm = 0, y_mm = 0;       ///< the robot's centre on the table, mm
  int situation = -1;              ///< index into model::situations; -1 "?"
  int behavior = -1;               ///< index into model::behaviors; -1 default, -2 pause
  bool M = false, T = false;       ///< the recognizer's inputs
  bool inputs_known = true;        ///< false when M and T are not known (a history's situation covers several)
  state_vector states = 0;         ///< bit i = model::states[i]
  /// A history's (not a trace's): the nearest other robot, centre to centre, mm (-1 alone;
  /// NaN: not recorded, from the poses when there are any).
  double near_mm = std::numeric_limits<double>::quiet_NaN();
  int box = -1;                    ///< a history's: the box pushed, 0 none, 1 light, 2 heavy; -1 not known
};

/// One trace CSV (each robot's cycles in time order), or one trial's situation history from a
/// results JSON (`history`: one entry per change, no behaviors: no oscillation is read from it).
struct run_trace {
  std::string file;
  bool history = false;
  std::vector<std::string> robots;                ///< names, in order of first row
  std::vector<std::vector<trace_cycle>> cycles;   ///< per robot
};

/// Reads an `sbs run --trace` CSV of `rules` (runtime/trace.hpp's columns). Throws
/// coverage_error (run_coverage.hpp) with FILE:LINE on a row that is not a trace row, a
/// behavior or situation the rules lack, or a trace of other rules (a state without column).
run_trace read_run_trace(std::string_view csv, const compiled_rules& rules, const std::string& file);

/// Sets a history entry's M and T from its situation's definition (the (M, T) its condition
/// holds in; inputs_known false when it holds in several or none, or the situation is "?").
void set_inputs_from_situation(const model& m, trace_cycle& c);

/// The thresholds of the two findings.
struct flapping_options {
  /// N: a robot is reported when its situation returned (A -> B -> A, the stay in B shorter
  /// than t_M) more than this many times.
  int returns = 2;
  /// k: a robot is reported when its behavior alternated A, B, A, B ... for more than this
  /// many cycles in a row.
  int cycles = 10;
  /// Another robot's centre within this distance at a change counts as "near another robot", mm.
  double near_robot_mm = 150;
};

/// The `flapping` and `oscillation` findings of `traces` (runs of `rules`), warnings at the
/// situation's (the behavior's) declaration, in the order: flapping by returns (most first),
/// then oscillation by cycles.
diagnostics flapping_diagnostics(const compiled_rules& rules, const std::vector<run_trace>& traces,
                                 const flapping_options& options = {});

/// Whether `d`, a finding of flapping_diagnostics, is about set `set` (index into model::sets):
/// one of its two situations activates the set, or one of its two behaviors is a member.
bool concerns_set(const model& m, const diagnostic& d, int set);

}  // namespace sbs
