#include "lint_feasible.hpp"

namespace sbs {

lint_bdd::node lint_feasible(const model& m, lint_bdd::manager& mgr) {
  using lint_bdd::manager;
  using lint_bdd::node;
  node f = manager::one;
  std::vector<int> lights;
  bool has_no_light = false;
  std::vector<bool> covered(64, false), used(64, false);
  // "Every sensor" is all eight of a Khepera (reference.cpp): the brightest reading can lie
  // on a sensor in no group, and then neither a light state nor no-light holds.
  for (std::size_t x = 0; x < 8; ++x) used[x] = true;
  for (std::size_t i = 0; i < m.states.size(); ++i) {
    auto& st = m.states[i];
    if (st.kind == percept_kind::light || st.kind == percept_kind::no_light)
      lights.push_back(static_cast<int>(i));
    if (st.kind == percept_kind::no_light) has_no_light = true;
    if (st.kind == percept_kind::light && st.group >= 0)
      for (int x : m.groups[static_cast<std::size_t>(st.group)].sensors)
        if (x >= 0 && x < 64) covered[static_cast<std::size_t>(x)] = true;
  }
  // At most one light: built from the last variable up, "none of the later ones" and
  // "exactly one of the later ones" side by side, so the BDD stays linear in size.
  node none = manager::one, exactly = manager::zero;
  for (auto it = lights.rbegin(); it != lights.rend(); ++it) {
    node x = mgr.var(*it);
    node nx = mgr.lnot(x);
    exactly = mgr.lor(mgr.land(x, none), mgr.land(nx, exactly));
    none = mgr.land(nx, none);
  }
  bool all_covered = true;
  for (std::size_t x = 0; x < 64; ++x)
    if (used[x] && !covered[x]) all_covered = false;
  f = mgr.land(f, has_no_light && all_covered ? exactly : mgr.lor(none, exactly));
  for (std::size_t i = 0; i < m.states.size(); ++i)
    for (std::size_t j = 0; j < m.states.size(); ++j)
      if (m.states[i].kind == percept_kind::robot && m.states[j].kind == percept_kind::robot_leaving &&
          m.states[i].group == m.states[j].group)
        f = mgr.diff(f, mgr.land(mgr.var(static_cast<int>(i)), mgr.var(static_cast<int>(j))));
  for (auto& n : m.nevers) f = mgr.diff(f, mgr.from_expr(n.condition));
  return f;
}

}  // namespace sbs
