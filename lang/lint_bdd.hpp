#pragma once
// A small reduced ordered BDD package for the linter: exact set algebra over at most 64 state
// variables without enumerating 2^n assignments. One manager per analysis: no globals, so
// analyses on different threads never share state, and node numbering is deterministic.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <stdexcept>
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

/// Limits of one analysis. Nodes and steps are the deterministic limits (the same file stops
/// at the same point on any machine); the deadline is a safety net against a machine far
/// slower than expected. A manager never allocates past max_nodes nodes, so its memory is
/// bounded too. All three are absolute: a manager reused for several analyses gets new limits
/// (set_limits) past what it already holds.
struct budget {
  std::size_t max_nodes = SIZE_MAX;  ///< nodes in the manager, terminals included
  /// Recursive steps of apply/intersects/meets_outside/isop (work that creates no node counts
  /// here too), counted since the manager was made.
  std::uint64_t max_steps = UINT64_MAX;
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  /// Set by another thread when the result is no longer wanted (the language server's text
  /// changed): the next check (every 4096 steps or nodes) throws `cancelled`. May be null.
  const std::atomic<bool>* cancel = nullptr;
};

/// Thrown by an operation that would pass the manager's budget. The manager stays usable for
/// what exists (count, eval, paths, sampling), and may build more once given new limits.
struct budget_exceeded : std::runtime_error {
  enum class limit { nodes, steps, time };
  limit what;
  explicit budget_exceeded(limit w)
      : std::runtime_error("lint_bdd: budget exceeded"), what(w) {}
};

/// Thrown when budget::cancel was set: the caller wants no result.
struct cancelled : std::runtime_error {
  cancelled() : std::runtime_error("lint_bdd: cancelled") {}
};

/// Owns every node of one analysis. Variables are tested in the order given (`order[0]` at the
/// root); by default by index. Cubes and assignments always speak of variables, not levels.
class manager {
 public:
  /// `vars`: number of variables, 0..64 (a .sbs file has at most 64 states). `order`: a
  /// permutation of 0..vars-1, the variable at each level, root first; empty = 0, 1, 2, ...
  explicit manager(int vars, std::vector<int> order = {}, budget limits = {});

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
  /// True when some assignment makes a and b true and c false (a and b and not c is not
  /// empty); builds nothing. The linter's question "does this behavior win somewhere": its
  /// states, outside what the behaviors ranked above it take.
  bool meets_outside(node a, node b, node c);
  /// The function of an expression whose variables are < vars().
  node from_expr(const expr& e);
  /// The function of a cube.
  node from_cube(const cube& c);

  /// Number of assignments of all vars() variables that make f true (exact, <= 2^64).
  count_t count(node f);
  /// An irredundant sum of products (Minato-Morreale) g with lower <= g <= upper, as cubes.
  /// Stops and returns false when more than `limit` cubes would be needed. Throws
  /// budget_exceeded when its memo would hold more cubes than the budget allows nodes.
  bool isop(node lower, node upper, std::size_t limit, std::vector<cube>& out);
  /// Disjoint cubes from the paths to true, depth first, at most `limit` of them.
  void paths(node f, std::size_t limit, std::vector<cube>& out);
  /// Truth of f under a full assignment (bit v = variable v).
  bool eval(node f, state_vector s) const;

  /// Replaces the limits (absolute counts, see budget); what exists stays.
  void set_limits(const budget& limits) { limits_ = limits; }
  const budget& limits() const { return limits_; }
  /// Nodes allocated so far (for benchmarks).
  std::size_t size() const { return nodes_.size(); }
  /// Recursive steps taken so far (see budget::max_steps).
  std::uint64_t steps() const { return steps_; }
  /// The variable tested at each level, root first.
  const std::vector<int>& order() const { return var_at_level_; }
  /// A uniformly random assignment among those that make f true (f != zero), drawn with
  /// `bits`, a source of 64 random bits per call. Builds nothing.
  template <class Rng>
  state_vector sample(node f, Rng& bits) {
    state_vector s = 0;
    auto free_bits = [&](std::uint32_t from, std::uint32_t to) {
      for (std::uint32_t l = from; l < to; ++l)
        if (bits() >> 63) s |= state_vector{1} << var_at_level_[l];
    };
    free_bits(0, level(f));
    while (f > 1) {
      auto e = nodes_[f];
      // Each branch weighs its satisfying assignments of the levels below this node.
      count_t lo = count_below(e.lo) << (level(e.lo) - e.var - 1);
      count_t hi = count_below(e.hi) << (level(e.hi) - e.var - 1);
      bool take_hi = below(bits, lo + hi) >= lo;
      node next = take_hi ? e.hi : e.lo;
      if (take_hi) s |= state_vector{1} << var_at_level_[e.var];
      free_bits(e.var + 1, level(next));
      f = next;
    }
    return s;
  }

 private:
  struct entry {
    std::uint32_t var;  ///< the level (index into var_at_level_); vars_ for the terminals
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
  void step();
  /// Satisfying assignments of the variables at levels level(n)..vars-1.
  count_t count_below(node n);
  void check_clock();
  /// Uniform in [0, n), n > 0, from 64-bit draws (rejection keeps it exactly uniform).
  template <class Rng>
  static count_t below(Rng& bits, count_t n) {
    if (n <= 1) return 0;
    int width = 0;
    for (count_t x = n - 1; x > 0; x >>= 1) ++width;
    while (true) {
      count_t r = (static_cast<count_t>(bits()) << 64) | bits();
      if (width < 128) r &= (static_cast<count_t>(1) << width) - 1;
      if (r < n) return r;
    }
  }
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
  std::vector<int> var_at_level_, level_of_var_;
  budget limits_;
  std::uint64_t steps_ = 0;
  std::size_t isop_cubes_ = 0;  ///< cubes held by the current isop's memo
  std::vector<entry> nodes_;
  std::vector<node> unique_;
  std::vector<memo> memo_;
  /// count() of each node, 0 = not yet known (a non-terminal node is never 0).
  std::vector<count_t> count_cache_;
};

}  // namespace sbs::lint_bdd
