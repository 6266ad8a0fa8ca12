#pragma once
// What an editor shows when the cursor rests on a name (docs/lsp.md, hover): a state's percept and
// threshold, a behavior's sets, rank and the feasible states it wins, an action's steps, a
// situation's condition and set, a recognizer parameter's value, unit, default and meaning.
#include <string>
#include <vector>

#include "ast.hpp"
#include "lint_bdd.hpp"
#include "model.hpp"
#include "name_index.hpp"

namespace sbs {

/// How one behavior stands in one set that holds it.
struct behavior_standing {
  int set = -1;                    ///< index into model::sets
  int rank = 0;                    ///< 1 = first in precedence order
  int members = 0;                 ///< behaviors in the set
  lint_bdd::count_t wins = 0;      ///< feasible states in which it is the one that runs
  lint_bdd::count_t feasible = 0;  ///< feasible states of the file
  bool satisfiable = true;         ///< its IF part holds in some feasible state
  /// False when working out `wins` (or `satisfiable`) passed the hover's budget: a hover must
  /// answer at once on any file, and `sbs lint` decides it.
  bool known = true;
};

/// The standing of behavior `b` in every set that holds it, in set order. Exact (BDDs) within
/// a fixed budget of work (counted, so the same file always gets the same answer).
std::vector<behavior_standing> standing_of(const model& m, int b);

/// An expression as text, with the parentheses the author wrote.
std::string expression_text(const ast::expression& e);

/// Markdown for the name at `o`. `m` is the checked model; `checked` says the checker found no
/// error (ranks and wins are given only then). "" when there is nothing to say.
std::string hover_text(const ast::file& file, const model& m, bool checked,
                       const name_occurrence& o);

}  // namespace sbs
