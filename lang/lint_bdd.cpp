#include "lint_bdd.hpp"

#include <algorithm>
#include <stdexcept>

namespace sbs::lint_bdd {

namespace {
std::uint64_t pair_key(node a, node b) { return (static_cast<std::uint64_t>(a) << 32) | b; }
}  // namespace

manager::manager(int vars, std::vector<int> order, budget limits)
    : vars_(vars), var_at_level_(std::move(order)), limits_(limits) {
  if (vars < 0 || vars > 64) throw std::invalid_argument("lint_bdd: 0..64 variables");
  if (var_at_level_.empty())
    for (int v = 0; v < vars; ++v) var_at_level_.push_back(v);
  level_of_var_.assign(static_cast<std::size_t>(vars), -1);
  if (var_at_level_.size() != static_cast<std::size_t>(vars))
    throw std::invalid_argument("lint_bdd: the order must name every variable once");
  for (int l = 0; l < vars; ++l) {
    int v = var_at_level_[static_cast<std::size_t>(l)];
    if (v < 0 || v >= vars || level_of_var_[static_cast<std::size_t>(v)] >= 0)
      throw std::invalid_argument("lint_bdd: the order must name every variable once");
    level_of_var_[static_cast<std::size_t>(v)] = l;
  }
  auto term = static_cast<std::uint32_t>(vars);
  nodes_.push_back({term, 0, 0});
  nodes_.push_back({term, 1, 1});
  unique_.assign(1u << 12, 0);
  memo_.resize(1u << 14);
}

// The clock is read every 4096 steps or nodes: cheap, and a step is well under a microsecond.
void manager::check_clock() {
  if (limits_.cancel && limits_.cancel->load(std::memory_order_relaxed)) throw cancelled();
  if (limits_.deadline != std::chrono::steady_clock::time_point::max() &&
      std::chrono::steady_clock::now() > limits_.deadline)
    throw budget_exceeded(budget_exceeded::limit::time);
}

void manager::step() {
  if (++steps_ > limits_.max_steps) throw budget_exceeded(budget_exceeded::limit::steps);
  if ((steps_ & 4095u) == 0) check_clock();
}

namespace {
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 31;
  x *= 0x7fb5d329728ea185ull;
  x ^= x >> 27;
  x *= 0x81dadef4bc2dd44dull;
  return x ^ (x >> 33);
}
enum memo_op : std::uint32_t {
  op_and = 1, op_or, op_not, op_meet_true, op_meet_false, op_diff, op_outside_true, op_outside_false
};
}  // namespace

node* manager::find_slot(std::uint32_t v, node lo, node hi) {
  std::size_t mask = unique_.size() - 1;
  std::size_t i = mix(pair_key(lo, hi) ^ (static_cast<std::uint64_t>(v) << 58) ^ v) & mask;
  while (true) {
    node n = unique_[i];
    if (n == 0) return &unique_[i];
    auto& e = nodes_[n];
    if (e.var == v && e.lo == lo && e.hi == hi) return &unique_[i];
    i = (i + 1) & mask;
  }
}

void manager::grow_unique() {
  std::vector<node> old(unique_.size() * 2, 0);
  old.swap(unique_);
  for (node n : old)
    if (n != 0) *find_slot(nodes_[n].var, nodes_[n].lo, nodes_[n].hi) = n;
  // A bigger diagram deserves a bigger computed table. Entries keep their full key, so the
  // old ones stay valid wherever they now sit (a misplaced one is only a miss).
  if (memo_.size() < unique_.size() && memo_.size() < (1u << 20)) memo_.resize(unique_.size());
}

manager::memo& manager::memo_slot(std::uint32_t op, std::uint64_t key) {
  return memo_[mix(key * 8 + op) & (memo_.size() - 1)];
}

node manager::make(std::uint32_t v, node lo, node hi) {
  if (lo == hi) return lo;
  node* slot = find_slot(v, lo, hi);
  if (*slot != 0) return *slot;
  if (nodes_.size() >= limits_.max_nodes) throw budget_exceeded(budget_exceeded::limit::nodes);
  if ((nodes_.size() & 4095u) == 0) check_clock();
  node n = static_cast<node>(nodes_.size());
  nodes_.push_back({v, lo, hi});
  *slot = n;
  if (nodes_.size() * 2 > unique_.size()) grow_unique();
  return n;
}

node manager::var(int v) {
  if (v < 0 || v >= vars_) throw std::out_of_range("lint_bdd: variable out of range");
  return make(static_cast<std::uint32_t>(level_of_var_[static_cast<std::size_t>(v)]), zero, one);
}

node manager::lnot(node a) {
  if (a <= 1) return a ^ 1u;
  if (auto& m = memo_slot(op_not, a); m.op == op_not && m.key == a) return m.result;
  step();
  auto e = nodes_[a];
  node lo = lnot(e.lo);
  node hi = lnot(e.hi);
  node r = make(e.var, lo, hi);
  auto& m = memo_slot(op_not, a);
  m = {a, op_not, r};
  return r;
}

// op 0 = and, 1 = or, 2 = and-not. The commutative ones order their operands so that the
// cache sees each pair once; and-not never builds the complement of b (often large).
node manager::apply(int op, node a, node b) {
  if (op == 2) {
    if (a == zero || b == one || a == b) return zero;
    if (b == zero) return a;
    if (a == one) return lnot(b);
  } else if (op == 0) {
    if (a == zero || b == zero) return zero;
    if (a == one) return b;
    if (b == one || a == b) return a;
  } else {
    if (a == one || b == one) return one;
    if (a == zero) return b;
    if (b == zero || a == b) return a;
  }
  if (op != 2 && a > b) std::swap(a, b);
  std::uint32_t code = op == 0 ? op_and : op == 1 ? op_or : op_diff;
  auto k = pair_key(a, b);
  if (auto& m = memo_slot(code, k); m.op == code && m.key == k) return m.result;
  step();
  auto ea = nodes_[a], eb = nodes_[b];
  std::uint32_t v = std::min(ea.var, eb.var);
  node a0 = ea.var == v ? ea.lo : a, a1 = ea.var == v ? ea.hi : a;
  node b0 = eb.var == v ? eb.lo : b, b1 = eb.var == v ? eb.hi : b;
  node lo = apply(op, a0, b0);
  node hi = apply(op, a1, b1);
  node r = make(v, lo, hi);
  memo_slot(code, k) = {k, code, r};
  return r;
}

node manager::land(node a, node b) { return apply(0, a, b); }
node manager::lor(node a, node b) { return apply(1, a, b); }
node manager::diff(node a, node b) { return apply(2, a, b); }

bool manager::intersects(node a, node b) {
  if (a == zero || b == zero) return false;
  if (a == one || b == one || a == b) return true;
  if (a > b) std::swap(a, b);
  auto k = pair_key(a, b);
  // One slot for the pair; the answer is in the op ("meets" or "does not").
  if (auto& m = memo_slot(op_meet_true, k); m.key == k && (m.op == op_meet_true || m.op == op_meet_false))
    return m.op == op_meet_true;
  step();
  auto ea = nodes_[a], eb = nodes_[b];
  std::uint32_t v = std::min(ea.var, eb.var);
  node a0 = ea.var == v ? ea.lo : a, a1 = ea.var == v ? ea.hi : a;
  node b0 = eb.var == v ? eb.lo : b, b1 = eb.var == v ? eb.hi : b;
  bool r = intersects(a0, b0) || intersects(a1, b1);
  std::uint32_t code = r ? op_meet_true : op_meet_false;
  memo_slot(op_meet_true, k) = {k, code, 0};
  return r;
}

bool manager::meets_outside(node a, node b, node c) {
  if (a == zero || b == zero || c == one) return false;
  if (c == zero) return intersects(a, b);
  if (a == c || b == c) return false;
  if (a > b) std::swap(a, b);
  if (a == one && b == one) return true;  // c is not the constant true
  auto k = pair_key(a, b);
  // One slot for the triple; the third operand is kept in the result field, the answer in the op.
  auto slot_key = k ^ (static_cast<std::uint64_t>(c) * 0x9E3779B97F4A7C15ull);
  if (auto& m = memo_slot(op_outside_true, slot_key);
      m.key == k && m.result == c && (m.op == op_outside_true || m.op == op_outside_false))
    return m.op == op_outside_true;
  step();
  auto ea = nodes_[a], eb = nodes_[b], ec = nodes_[c];
  std::uint32_t v = std::min({ea.var, eb.var, ec.var});
  auto lo = [&](node n, const entry& e) { return e.var == v ? e.lo : n; };
  auto hi = [&](node n, const entry& e) { return e.var == v ? e.hi : n; };
  bool r = meets_outside(lo(a, ea), lo(b, eb), lo(c, ec)) || meets_outside(hi(a, ea), hi(b, eb), hi(c, ec));
  std::uint32_t code = r ? op_outside_true : op_outside_false;
  memo_slot(op_outside_true, slot_key) = {k, code, c};
  return r;
}

node manager::from_expr(const expr& e) {
  if (e.root < 0) return zero;
  std::vector<node> val(e.nodes.size(), zero);
  // Children come before parents in the node array (expr.hpp), so one forward pass will do;
  // fall back to recursion order anyway by evaluating only what the root reaches.
  std::vector<char> done(e.nodes.size(), 0);
  auto rec = [&](auto&& self, int i) -> node {
    auto ui = static_cast<std::size_t>(i);
    if (done[ui]) return val[ui];
    const auto& n = e.nodes[ui];
    node r = zero;
    switch (n.kind) {
      case expr::op::var:
        if (n.var < 0 || n.var >= vars_) throw std::out_of_range("lint_bdd: variable out of range");
        r = var(n.var);
        break;
      case expr::op::not_: r = lnot(self(self, n.lhs)); break;
      case expr::op::and_: r = land(self(self, n.lhs), self(self, n.rhs)); break;
      case expr::op::or_: r = lor(self(self, n.lhs), self(self, n.rhs)); break;
    }
    done[ui] = 1;
    return val[ui] = r;
  };
  return rec(rec, e.root);
}

node manager::from_cube(const cube& c) {
  node r = one;
  for (int l = vars_ - 1; l >= 0; --l) {
    int v = var_at_level_[static_cast<std::size_t>(l)];
    if ((c.care >> v) & 1u) {
      auto ul = static_cast<std::uint32_t>(l);
      r = ((c.value >> v) & 1u) ? make(ul, zero, r) : make(ul, r, zero);
    }
  }
  return r;
}

count_t manager::count_below(node n) {
  if (n == zero) return 0;
  if (n == one) return 1;
  if (count_cache_.size() < nodes_.size()) count_cache_.resize(nodes_.size(), 0);
  if (count_t c = count_cache_[n]; c != 0) return c;
  auto e = nodes_[n];
  count_t lo = count_below(e.lo) << (level(e.lo) - e.var - 1);
  count_t hi = count_below(e.hi) << (level(e.hi) - e.var - 1);
  return count_cache_[n] = lo + hi;
}

count_t manager::count(node f) { return count_below(f) << level(f); }

bool manager::eval(node f, state_vector s) const {
  while (f > 1) {
    auto& e = nodes_[f];
    f = ((s >> var_at_level_[e.var]) & 1u) ? e.hi : e.lo;
  }
  return f == one;
}

manager::isop_result manager::isop_rec(
    node lower, node upper, std::size_t limit, bool& ok,
    std::unordered_map<std::uint64_t, isop_result, key_hash>& memo) {
  if (!ok || lower == zero) return {zero, {}};
  if (upper == one) return {one, {cube{}}};
  auto k = pair_key(lower, upper);
  if (auto it = memo.find(k); it != memo.end()) return it->second;
  step();
  std::uint32_t v = std::min(level(lower), level(upper));
  auto cof = [&](node n, bool hi) { return level(n) == v ? (hi ? nodes_[n].hi : nodes_[n].lo) : n; };
  node l0 = cof(lower, false), l1 = cof(lower, true);
  node u0 = cof(upper, false), u1 = cof(upper, true);
  auto r0 = isop_rec(diff(l0, u1), u0, limit, ok, memo);
  auto r1 = isop_rec(diff(l1, u0), u1, limit, ok, memo);
  node rest = lor(diff(l0, r0.f), diff(l1, r1.f));
  auto rs = isop_rec(rest, land(u0, u1), limit, ok, memo);
  isop_result r;
  if (!ok) return r;
  std::uint64_t bit = std::uint64_t{1} << var_at_level_[v];
  for (auto c : r0.cubes) r.cubes.push_back({c.care | bit, c.value});
  for (auto c : r1.cubes) r.cubes.push_back({c.care | bit, c.value | bit});
  for (auto c : rs.cubes) r.cubes.push_back(c);
  if (r.cubes.size() > limit) {
    ok = false;
    return {};
  }
  r.f = lor(lor(make(v, r0.f, zero), make(v, zero, r1.f)), rs.f);
  // The memo's cubes are memory too: nodes and cubes together stay within the node budget.
  isop_cubes_ += r.cubes.size();
  if (isop_cubes_ + nodes_.size() > limits_.max_nodes) throw budget_exceeded(budget_exceeded::limit::nodes);
  memo.emplace(k, r);
  return r;
}

bool manager::isop(node lower, node upper, std::size_t limit, std::vector<cube>& out) {
  std::unordered_map<std::uint64_t, isop_result, key_hash> memo;
  isop_cubes_ = 0;
  bool ok = true;
  auto r = isop_rec(lower, upper, limit, ok, memo);
  if (ok) out = std::move(r.cubes);
  return ok;
}

void manager::paths(node f, std::size_t limit, std::vector<cube>& out) {
  auto rec = [&](auto&& self, node n, cube c) -> void {
    if (out.size() >= limit || n == zero) return;
    if (n == one) {
      out.push_back(c);
      return;
    }
    auto e = nodes_[n];
    std::uint64_t bit = std::uint64_t{1} << var_at_level_[e.var];
    self(self, e.lo, cube{c.care | bit, c.value});
    self(self, e.hi, cube{c.care | bit, c.value | bit});
  };
  rec(rec, f, cube{});
}

}  // namespace sbs::lint_bdd
