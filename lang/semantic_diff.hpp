#pragma once
// `sbs diff OLD NEW`: what the robot would do differently, not what the text says differently.
// For each set present in both files (matched by name), the feasible states in which the
// winning behavior or its action changes, as cubes with the before and after decisions.
// Exact, on BDDs (lint_bdd.hpp) over the union of both files' states (matched by name).
#include <optional>
#include <string>
#include <vector>

#include "lint_bdd.hpp"
#include "model.hpp"

namespace sbs {

/// One decision: a behavior and its action, or the default action (behavior empty).
struct decision_ref {
  std::string behavior;  ///< behavior ID, "" = none applies (the default runs)
  std::string action;    ///< action name
  bool operator==(const decision_ref&) const = default;
};

/// A cube of states that all went from `before` to `after`.
struct decision_change {
  std::vector<std::string> cube;  ///< literals: "name" or "not name"; cubes may overlap
                                  ///< only on states that are infeasible in either file
  lint_bdd::count_t states = 0;   ///< states of the union that are feasible in both, in the cube
  decision_ref before, after;
};

/// The changes of one set.
struct set_diff {
  std::string set;
  lint_bdd::count_t feasible = 0;  ///< states feasible in both files (over the union)
  lint_bdd::count_t changed = 0;   ///< of those, states whose decision changed
  std::vector<decision_change> changes;  ///< most states first
  bool truncated = false;                ///< more than max_cubes cubes were needed
};

/// A definition that differs (docs/language.md's sections other than the sets' behaviors): an
/// action's steps, a state's percept, a sensor group, a recognizer parameter, a `never`, a
/// situation, `initial` or `default`. Each text is the definition as a file would write it.
struct definition_change {
  std::string kind;    ///< "action", "state", "group", "parameter", "never", "situation",
                       ///< "initial", "default"
  std::string name;    ///< what is defined ("side-push", "t_M"); "" for initial and default
  std::optional<std::string> before;  ///< nullopt: added in NEW
  std::optional<std::string> after;   ///< nullopt: removed in NEW
};

/// The whole diff.
struct semantic_diff_result {
  std::vector<set_diff> sets;           ///< sets in both files, in OLD's order (even if unchanged)
  std::vector<std::string> added_sets;  ///< only in NEW
  std::vector<std::string> removed_sets;  ///< only in OLD
  std::vector<std::string> states;      ///< the union of states: OLD's then NEW's new ones
  std::vector<definition_change> definitions;  ///< in file order: groups, states, actions, ...
  /// Something differs: a definition, a set's decisions, or sets were added or removed.
  bool changed() const;
};

/// The definitions that differ between two models (matched by name). Independent of the sets.
std::vector<definition_change> definition_changes(const model& before, const model& after);

/// One step as a file writes it: "drive(60 mm/s, 60 mm/s) for 1 s", "turn(-90 deg)".
std::string step_text(const motor_step& s);

/// Compares two checked models (decisions and definitions). `only_set`: restrict to that set name. Throws
/// std::invalid_argument when the union has more than 64 states.
semantic_diff_result semantic_diff(const model& before, const model& after,
                                   const std::optional<std::string>& only_set = {},
                                   std::size_t max_cubes = 1000);

}  // namespace sbs
