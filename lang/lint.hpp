#pragma once
// `sbs lint`'s analyses on a checked model (docs/language.md, "What sbs lint finds"): unsatisfiable
// IF parts, dead rules (also dead by union), coverage gaps as cubes, unused declarations, ties.
// Exact: all reasoning is on BDDs over the declared states (lint_bdd.hpp), never on 2^n states.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "diagnostic.hpp"
#include "lint_bdd.hpp"
#include "model.hpp"

namespace sbs {

/// Work a second of `lint_options::budget_seconds` allows: BDD steps (recursive calls of the
/// operations, lint_bdd::budget) and nodes. The steps are what bounds the time: 1.5M take
/// about 0.3 s of one core of the shared 2-core machine of docs/lint.md (measured on issue
/// 14's unstructured file), so the default budget is about 2.5 s of CPU, and the wall-clock
/// safety limit (4 × budget + 2 s) leaves room for a machine ten times slower or as loaded.
inline constexpr double lint_steps_per_second = 1.5e6;
inline constexpr double lint_nodes_per_second = 5e5;  ///< about 40 MB of diagrams a second

/// Knobs of the analyses.
struct lint_options {
  /// Most cubes listed per set in a coverage report (docs/commands.md: default 1000); counts stay exact.
  std::size_t max_cubes = 1000;
  /// Most cubes quoted in a coverage-gap message (the rest are in the JSON report).
  std::size_t message_cubes = 3;
  /// The work all analyses of one file may do (`sbs lint --budget SECONDS`), in seconds of
  /// the reference machine: lint_steps_per_second steps and lint_nodes_per_second nodes each
  /// (nodes at most 8M, about 600 MB). Each set gets an equal share of what is left. These are
  /// counts, not clock readings: the same file stops at the same place on every machine, so
  /// its output never depends on the machine's speed or load.
  double budget_seconds = 8;
  /// Overrides of the file's node and step budgets (0 = from budget_seconds).
  std::size_t max_nodes = 0;
  std::uint64_t max_steps = 0;
  /// Wall-clock seconds after which an analysis stops whatever its counts say: a last-resort
  /// safety for a machine far slower than the reference (0 = 4 × budget_seconds + 2 s). An
  /// output stopped by it says so, and is the only one that depends on the machine.
  double wall_limit_seconds = 0;
  /// Nodes the first attempt in the declaration order may build before the chosen order
  /// (lint_order.hpp) is tried: small files keep today's cubes.
  std::size_t declared_order_nodes = 1u << 16;
  /// Uniform samples of feasible states behind an estimate, and the seed they are drawn with
  /// (the same file gives the same estimate).
  std::size_t samples = 10000;
  std::uint64_t seed = 14;
  /// Every tie pair and every set's dead rules (true), or only the first finding of each
  /// behavior: its first tie (with the highest-ranked partner, in the first set that has
  /// one) and its dead-rule finding in the first set where it is dead. lint_source keeps
  /// one finding per code and place, so it asks for the first only and is spared the rest.
  bool every_tie = true;
  /// When set (by another thread), lint_model stops as soon as it can and throws
  /// lint_bdd::cancelled: the language server drops the analysis of a text that changed.
  const std::atomic<bool>* cancel = nullptr;
  /// More checks of the checked model, run by lint_source on a file without errors; their
  /// findings join the others in file order. `sbs lint --model` checks the robot's speed limit
  /// and proximity curve here (runtime/robot_fit.hpp: lang knows no robot).
  std::function<diagnostics(const model&)> extra_checks;
};

/// The budgets of one file's analyses under some options (see lint_options).
struct lint_work {
  std::size_t nodes = 0;     ///< BDD nodes, all sets together
  std::uint64_t steps = 0;   ///< BDD steps, all sets together
  double wall_seconds = 0;   ///< the safety limit, seconds
};
lint_work lint_work_budget(const lint_options& options);

/// The uncovered feasible states of one set: where no behavior applies and the default runs.
struct coverage_report {
  std::string set;
  /// Feasible states of the set (assignments of all declared states respecting the built-in
  /// exclusions and every `never`); exact, up to 2^64 (64 states, nothing excluded).
  lint_bdd::count_t feasible = 0;
  lint_bdd::count_t uncovered = 0;  ///< of those, states where no behavior applies
  /// Conjunctions whose feasible states together are exactly the uncovered ones, most states
  /// first. Each literal is a state name, or "not " + name.
  std::vector<std::vector<std::string>> cubes;
  std::vector<lint_bdd::count_t> cube_states;  ///< uncovered feasible states in each cube
  bool truncated = false;  ///< more than lint_options::max_cubes cubes were needed
  /// False when the analysis gave up (budget): then `uncovered` and `cubes` are empty/0,
  /// `estimate` holds the sampled share, and `feasible` is exact only if feasible_exact.
  bool exact = true;
  bool feasible_exact = true;
  std::optional<diagnostic_estimate> estimate;
  std::string gave_up;  ///< why, in words ("after 4000000 BDD nodes"), when not exact
};

/// Everything lint found in one file.
struct lint_result {
  sbs::diagnostics diagnostics;
  std::vector<coverage_report> coverage;  ///< one per set, in file order; empty on errors
};

/// Runs the analyses on a model the checker accepted. Diagnostics are in file order. Bounded:
/// the analyses have the node and step budget of `options`, shared out among the sets; past
/// it, findings say so (not exact, dead-rule checks not decided, coverage estimated by
/// sampling). Safe to call from any thread (no shared state); the same model and options give
/// the same result on any machine unless the wall-clock safety limit stopped an analysis
/// (its findings say so). Throws lint_bdd::cancelled when options.cancel is set.
lint_result lint_model(const model& m, const lint_options& options = {});

/// check + lint: compiles `text` (compile.hpp) and, when it has no errors, runs lint_model.
/// The checker's diagnostics come first.
lint_result lint_source(std::string_view text, const std::string& file_name,
                        const lint_options& options = {});

/// A finding of lint (or of lint --runs) about `m`'s file at `pos`: its severity, its code
/// (docs/lint.md), its message and its subject (the behavior ID or name it is about).
diagnostic lint_diag(const model& m, source_pos pos, severity sev, std::string code, std::string message,
                     std::string subject);

/// Decimal digits of an exact count (counts reach 2^64, one past uint64).
std::string count_to_string(lint_bdd::count_t n);

/// The members of `set` in precedence order: more distinct propositions first, then the
/// smaller number (the paper's conflict resolution; ties kept in file order).
std::vector<int> ranked_members(const model& m, int set);

}  // namespace sbs
