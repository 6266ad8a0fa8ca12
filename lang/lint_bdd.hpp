#pragma once
// A small reduced ordered BDD package for the linter: exact set algebra over at most 64 state
// variables without enumerating 2^n assignments. One manager per analysis: no globals, so
// analyses on different threads never share state, and node numbering is deterministic.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "expr.hpp"

namespace sbs::lint_bdd {

/// A node handle: 0 is the constant false, 1 the constant true.
using node = std::uint32_t;

/// Exact counts of assignments: up to 2^64, so 128 bits.
__extension__ typedef unsigned __int128 count_t;

/// A conjunction of literals: bit v of `care` says variable v appears; bit v of `value` says
/// it appears positive. An empty cube (care = 0) is the constant true.
struct cube {
  std::uint64_t care = 0;
  std::uint64_t value = 0;
  /// Number of literals: the fewer, the more states the cube holds.
  int literals() const { return __builtin_popcountll(care); }
  bool operator==(const cube&) const = default;
};

/// Owns every node of one analysis. Variables are ordered by index (0 at the root).
class manager {
 public:
  /// `vars`: number of variables, 0..64 (a .sbs file has at most 64 states).
  explicit manager(int vars);

  int vars() const { return vars_; }
  static constexpr node zero = 0;
  static constexpr node one = 1;

  /// The function "variable v is true".
  node var(int v);
  node land(node a, node b);
  node lor(node a, node b);
  node lnot(node a);
  /// a and not b.
  node diff(node a, node b);
  /// True when a and b share an assignment; builds nothing.
  bool intersects(node a, node b);
  /// The function of an expression whose variables are < vars().
  node from_expr(const expr& e);
  /// The function of a cube.
  node from_cube(const cube& c);

  /// Number of assignments of all vars() variables that make f true (exact, <= 2^64).
  count_t count(node f);
  /// An irredundant sum of products (Minato-Morreale) g with lower <= g <= upper, as cubes.
  /// Stops and returns false when more than `limit` cubes would be needed.
  bool isop(node lower, node upper, std::size_t limit, std::vector<cube>& out);
  /// Disjoint cubes from the paths to true, depth first, at most `limit` of them.
  void paths(node f, std::size_t limit, std::vector<cube>& out);
  /// Truth of f under a full assignment (bit v = variable v).
  bool eval(node f, state_vector s) const;

  /// Nodes allocated so far (for benchmarks).
  std::size_t size() const { return nodes_.size(); }

 private:
  struct entry {
    std::uint32_t var;  ///< vars_ for the terminals
    node lo, hi;
  };
  struct key_hash {
    std::size_t operator()(std::uint64_t k) const noexcept { return k * 0x9E3779B97F4A7C15ull >> 7; }
  };
  struct isop_result {
    node f = 0;
    std::vector<cube> cubes;
  };
  node make(std::uint32_t v, node lo, node hi);
  std::uint32_t level(node n) const { return nodes_[n].var; }
  node apply(int op, node a, node b);
  isop_result isop_rec(node lower, node upper, std::size_t limit, bool& ok,
                       std::unordered_map<std::uint64_t, isop_result, key_hash>& memo);

  // Unique table: open addressing over node indices (0 = empty slot), grown at half load.
  node* find_slot(std::uint32_t v, node lo, node hi);
  void grow_unique();
  // Computed table: direct mapped and lossy, like CUDD's: a miss only costs a recomputation.
  struct memo {
    std::uint64_t key = ~std::uint64_t{0};
    std::uint32_t op = 0;
    node result = 0;
  };
  memo& memo_slot(std::uint32_t op, std::uint64_t key);

  int vars_;
  std::vector<entry> nodes_;
  std::vector<node> unique_;
  std::vector<memo> memo_;
  std::unordered_map<node, count_t> count_cache_;
};

}  // namespace sbs::lint_bdd
