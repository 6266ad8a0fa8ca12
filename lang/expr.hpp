#pragma once
// Boolean expressions over numbered variables: the IF parts, the `never` declarations, and
// the situations' conditions over M and T.
#include <cstdint>
#include <vector>

#include "source.hpp"

namespace sbs {

/// The truth of every declared state in one cycle: bit i is state i (at most 64 states).
using state_vector = std::uint64_t;

/// A boolean expression, stored as a node array (children before parents). Variables are
/// indices: into model::states for IF parts and `never`, or situation_var for situations.
struct expr {
  enum class op : std::uint8_t { var, not_, and_, or_ };
  struct node {
    op kind = op::var;
    int var = -1;  ///< variable index, for op::var
    int lhs = -1;  ///< operand (not_) or left operand (and_, or_): index into nodes
    int rhs = -1;  ///< right operand (and_, or_)
    source_pos pos;
  };
  std::vector<node> nodes;
  int root = -1;  ///< index of the root node; -1 = empty expression

  /// Truth under an assignment: bit i of `vars` is variable i.
  bool eval(state_vector vars) const;
  /// The distinct variables the expression mentions, ascending. Their count is what the
  /// conflict rule calls "the number of propositions in the IF part".
  std::vector<int> variables() const;

  // Builders, used by the parser and by tests that make models by hand.
  int add_var(int v, source_pos p = {});
  int add_not(int operand, source_pos p = {});
  int add_and(int lhs, int rhs, source_pos p = {});
  int add_or(int lhs, int rhs, source_pos p = {});
};

/// Variables of a situation's condition.
enum situation_var : int { var_M = 0, var_T = 1 };

}  // namespace sbs
