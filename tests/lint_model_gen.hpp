#pragma once
// Random models for the lint tests and the benchmark: states of every percept kind, sensor
// groups, `never`s, behaviors with random IF parts, sets that extend each other.
#include <algorithm>
#include <random>
#include <string>

#include "lang/model.hpp"

namespace sbs::testing {

/// Shape of a random model.
struct gen_shape {
  int states = 8;        ///< declared states, 1..64
  int behaviors = 12;    ///< behaviors in all
  int sets = 2;          ///< sets; set k > 0 may extend set k-1
  int nevers = 1;        ///< `never` declarations
  int max_depth = 3;     ///< expression depth of an IF part
  bool kinds = true;     ///< draw light/no-light/robot kinds (built-in exclusions), else objects
  /// IF parts like the paper's: conjunctions of 1..4 literals, one in ten with an `or` of two
  /// states (B-10: left-robot or right-robot), drawn from `band` neighbouring states (a rule
  /// speaks of a few related directions). Else random nestings of not/and/or over all states.
  bool paper_like = false;
  int band = 8;  ///< paper_like: literals of one IF part come from this many consecutive states
};

inline expr paper_like_expr(std::mt19937_64& rng, int vars, int band) {
  expr e;
  band = std::max(1, std::min(band, vars));
  int first = static_cast<int>(rng() % static_cast<unsigned>(vars - band + 1));
  auto lit = [&] {
    int v = e.add_var(first + static_cast<int>(rng() % static_cast<unsigned>(band)));
    return (rng() % 3 == 0) ? e.add_not(v) : v;
  };
  int n = 1 + static_cast<int>(rng() % 4);
  int r = lit();
  if (rng() % 10 == 0) r = e.add_or(r, lit());
  for (int i = 1; i < n; ++i) r = e.add_and(r, lit());
  e.root = r;
  return e;
}

inline expr random_expr(std::mt19937_64& rng, int vars, int depth) {
  expr e;
  auto rec = [&](auto&& self, int d) -> int {
    int k = static_cast<int>(rng() % 10);
    if (d <= 0 || k < 4) {
      int v = e.add_var(static_cast<int>(rng() % static_cast<unsigned>(vars)));
      return (rng() % 3 == 0) ? e.add_not(v) : v;
    }
    if (k < 5) return e.add_not(self(self, d - 1));
    int l = self(self, d - 1), r = self(self, d - 1);
    return k < 8 ? e.add_and(l, r) : e.add_or(l, r);
  };
  e.root = rec(rec, depth);
  return e;
}

inline model random_model(std::mt19937_64& rng, const gen_shape& g) {
  model m;
  m.file = "random.sbs";
  int line = 1;
  auto pos = [&] { return source_pos{line++, 3}; };
  int ngroups = 1 + static_cast<int>(rng() % 4);
  for (int i = 0; i < ngroups; ++i) {
    sensor_group sg{"g" + std::to_string(i), {}, pos()};
    for (int x = 0; x < 8; ++x)
      if (rng() % 3 == 0) sg.sensors.push_back(x);
    if (sg.sensors.empty()) sg.sensors.push_back(i);
    m.groups.push_back(sg);
  }
  for (int i = 0; i < g.states; ++i) {
    state_def st;
    st.name = "s" + std::to_string(i);
    st.group = static_cast<int>(rng() % static_cast<unsigned>(ngroups));
    if (g.kinds) {
      static const percept_kind kinds[] = {percept_kind::object, percept_kind::light,
                                           percept_kind::no_light, percept_kind::no_rotation,
                                           percept_kind::robot, percept_kind::robot_leaving};
      st.kind = kinds[rng() % 6];
      if (st.kind == percept_kind::no_light || st.kind == percept_kind::no_rotation) st.group = -1;
    }
    st.pos = pos();
    m.states.push_back(st);
  }
  for (int i = 0; i < g.nevers; ++i) m.nevers.push_back({random_expr(rng, g.states, 1), pos()});
  int nactions = 1 + static_cast<int>(rng() % 3);
  for (int i = 0; i < nactions; ++i) m.actions.push_back({"a" + std::to_string(i), {}, pos()});
  m.default_action = 0;
  for (int s = 0; s < g.sets; ++s) {
    behavior_set bs;
    bs.name = "SBS-" + std::to_string(s + 1);
    bs.extends = (s > 0 && rng() % 2) ? s - 1 : -1;
    bs.pos = pos();
    m.sets.push_back(bs);
  }
  for (int i = 0; i < g.behaviors; ++i) {
    behavior_def b;
    b.number = i + 1;
    b.id = "B-" + std::to_string(b.number);
    b.condition = g.paper_like ? paper_like_expr(rng, g.states, g.band)
                               : random_expr(rng, g.states, 1 + static_cast<int>(rng() % static_cast<unsigned>(g.max_depth)));
    b.action = static_cast<int>(rng() % static_cast<unsigned>(nactions));
    b.declared_in = static_cast<int>(rng() % static_cast<unsigned>(g.sets));
    b.propositions = b.condition.variables();
    b.pos = pos();
    m.sets[static_cast<size_t>(b.declared_in)].own.push_back(i);
    m.behaviors.push_back(b);
  }
  for (auto& bs : m.sets) {
    if (bs.extends >= 0) bs.members = m.sets[static_cast<size_t>(bs.extends)].members;
    bs.members.insert(bs.members.end(), bs.own.begin(), bs.own.end());
  }
  return m;
}

}  // namespace sbs::testing
