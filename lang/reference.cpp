#include "reference.hpp"

#include <algorithm>

namespace sbs {

std::vector<int> reference_applicable(const model& m, int set, state_vector s) {
  std::vector<int> hits;
  for (int b : m.sets[static_cast<size_t>(set)].members)
    if (m.behaviors[static_cast<size_t>(b)].condition.eval(s)) hits.push_back(b);
  std::sort(hits.begin(), hits.end(), [&](int a, int b) {
    auto& x = m.behaviors[static_cast<size_t>(a)];
    auto& y = m.behaviors[static_cast<size_t>(b)];
    if (x.propositions.size() != y.propositions.size())
      return x.propositions.size() > y.propositions.size();
    return x.number < y.number;
  });
  return hits;
}

int reference_decide(const model& m, int set, state_vector s) {
  auto hits = reference_applicable(m, set, s);
  return hits.empty() ? -1 : hits.front();
}

bool reference_feasible(const model& m, state_vector s) {
  auto on = [&](size_t i) { return ((s >> i) & 1u) != 0; };
  // At most one of the light(.) states and no-light; exactly one when the light groups cover
  // every sensor (all eight of a Khepera: the brightest reading can lie on a sensor that is in
  // no group, and then neither a light state nor no-light holds) and no-light is declared.
  int lights = 0;
  bool has_no_light = false;
  std::vector<bool> covered(64, false);
  std::vector<bool> used(64, false);
  for (size_t x = 0; x < 8; ++x) used[x] = true;  // sensors 0..7
  for (size_t i = 0; i < m.states.size(); ++i) {
    auto& st = m.states[i];
    if (st.kind == percept_kind::light || st.kind == percept_kind::no_light) lights += on(i);
    if (st.kind == percept_kind::no_light) has_no_light = true;
    if (st.kind == percept_kind::light && st.group >= 0)
      for (int x : m.groups[static_cast<size_t>(st.group)].sensors) covered[static_cast<size_t>(x)] = true;
  }
  if (lights > 1) return false;
  bool all_covered = true;
  for (size_t x = 0; x < 64; ++x)
    if (used[x] && !covered[x]) all_covered = false;
  if (has_no_light && all_covered && lights != 1) return false;
  // robot(g) and robot-leaving(g) exclude each other.
  for (size_t i = 0; i < m.states.size(); ++i)
    for (size_t j = 0; j < m.states.size(); ++j)
      if (on(i) && on(j) && m.states[i].kind == percept_kind::robot &&
          m.states[j].kind == percept_kind::robot_leaving && m.states[i].group == m.states[j].group)
        return false;
  for (auto& n : m.nevers)
    if (n.condition.eval(s)) return false;
  return true;
}

}  // namespace sbs
