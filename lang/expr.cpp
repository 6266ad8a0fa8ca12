#include "expr.hpp"

#include <algorithm>

namespace sbs {

namespace {
bool eval_node(const expr& e, int i, state_vector v) {
  const auto& n = e.nodes[static_cast<size_t>(i)];
  switch (n.kind) {
    case expr::op::var: return (v >> n.var) & 1u;
    case expr::op::not_: return !eval_node(e, n.lhs, v);
    case expr::op::and_: return eval_node(e, n.lhs, v) && eval_node(e, n.rhs, v);
    case expr::op::or_: return eval_node(e, n.lhs, v) || eval_node(e, n.rhs, v);
  }
  return false;
}
}  // namespace

bool expr::eval(state_vector vars) const { return root >= 0 && eval_node(*this, root, vars); }

std::vector<int> expr::variables() const {
  std::vector<int> vs;
  for (auto& n : nodes)
    if (n.kind == op::var) vs.push_back(n.var);
  std::sort(vs.begin(), vs.end());
  vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
  return vs;
}

int expr::add_var(int v, source_pos p) {
  nodes.push_back({op::var, v, -1, -1, p});
  return root = static_cast<int>(nodes.size()) - 1;
}
int expr::add_not(int operand, source_pos p) {
  nodes.push_back({op::not_, -1, operand, -1, p});
  return root = static_cast<int>(nodes.size()) - 1;
}
int expr::add_and(int l, int r, source_pos p) {
  nodes.push_back({op::and_, -1, l, r, p});
  return root = static_cast<int>(nodes.size()) - 1;
}
int expr::add_or(int l, int r, source_pos p) {
  nodes.push_back({op::or_, -1, l, r, p});
  return root = static_cast<int>(nodes.size()) - 1;
}

}  // namespace sbs
