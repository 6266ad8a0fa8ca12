#pragma once
// Reading a compiled set back as text: conditions printed, feasibility explained, and each
// behavior's winning region as cubes ("conditions -> behavior -> action" rows). Used by
// `sbs table` and `sbs explain`; exact (cube algebra, no enumeration of 2^n states).
#include <cstdint>
#include <string>
#include <vector>

#include "cubes.hpp"
#include "model.hpp"

namespace sbs {

/// The expression as a .sbs condition with the fewest parentheses: "a and (b or not c)".
/// `names[i]` is variable i's name.
std::string expr_text(const expr& e, const std::vector<std::string>& names);

/// The state names of a model, by index.
std::vector<std::string> state_names(const model& m);

/// A cube as literals: {"forward-object", "not no-rotation"}.
std::vector<std::string> cube_literals(const cube& c, const std::vector<std::string>& names);

/// The infeasible states (built-in exclusions and every `never`) as a union of cubes; a state
/// is feasible (reference_feasible) exactly when it is in none of them. nullopt when a
/// `never` is too large to put in normal form.
std::optional<std::vector<cube>> infeasible_cubes(const model& m);

/// Why a state is infeasible, one reason a line; empty when it is feasible.
std::vector<std::string> infeasibility_reasons(const model& m, state_vector s);

/// Where one behavior (or the default, behavior = -1) wins: disjoint cubes over the set's
/// own states, each with the number of feasible states in it (cubes holding none are left
/// out, so the rows stay readable and every row can really occur).
struct region {
  int behavior = -1;             ///< index into model::behaviors; -1 = the default action
  std::vector<cube> cubes;       ///< disjoint
  std::vector<double> feasible;  ///< per cube: how many feasible state vectors (of 2^n) it holds
  double states = 0;             ///< their sum
};

/// Each member's winning region in precedence order, then the default's; together they hold
/// every feasible state exactly once. `truncated` is set when more than `max_cubes` cubes
/// would be needed (the rows are then incomplete; the table itself is not affected).
std::vector<region> winning_regions(const model& m, int set, bool& truncated,
                                    std::size_t max_cubes = 20000);

}  // namespace sbs
