#include "disassembly.hpp"

#include <bit>
#include <cmath>

#include <fmt/core.h>
#include <fmt/ranges.h>

namespace sbs {

namespace {
// Precedence: or 1, and 2, not/var 3.
int prec(const expr::node& n) {
  switch (n.kind) {
    case expr::op::or_: return 1;
    case expr::op::and_: return 2;
    default: return 3;
  }
}
std::string text_of(const expr& e, int i, const std::vector<std::string>& names) {
  auto& n = e.nodes[static_cast<size_t>(i)];
  auto sub = [&](int c, int need) {
    auto t = text_of(e, c, names);
    return prec(e.nodes[static_cast<size_t>(c)]) < need ? "(" + t + ")" : t;
  };
  switch (n.kind) {
    case expr::op::var:
      return n.var >= 0 && static_cast<size_t>(n.var) < names.size() ? names[static_cast<size_t>(n.var)]
                                                                   : fmt::format("#{}", n.var);
    case expr::op::not_: return "not " + sub(n.lhs, 3);
    case expr::op::and_: return sub(n.lhs, 2) + " and " + sub(n.rhs, 2);
    case expr::op::or_: return sub(n.lhs, 1) + " or " + sub(n.rhs, 1);
  }
  return "";
}
state_vector bit(size_t i) { return state_vector{1} << i; }
}  // namespace

std::string expr_text(const expr& e, const std::vector<std::string>& names) {
  return e.root < 0 ? std::string() : text_of(e, e.root, names);
}

std::vector<std::string> state_names(const model& m) {
  std::vector<std::string> r;
  for (auto& s : m.states) r.push_back(s.name);
  return r;
}

std::vector<std::string> cube_literals(const cube& c, const std::vector<std::string>& names) {
  std::vector<std::string> r;
  for (size_t i = 0; i < names.size() && i < 64; ++i)
    if (c.mask & bit(i)) r.push_back((c.value & bit(i) ? "" : "not ") + names[i]);
  return r;
}

namespace {
// The light states (incl. no-light), and whether exactly one of them must hold.
std::vector<size_t> light_states(const model& m, bool& exactly_one) {
  std::vector<size_t> lights;
  bool has_no_light = false;
  std::vector<bool> covered(64, false), used(64, false);
  for (size_t x = 0; x < 8; ++x) used[x] = true;  // all eight sensors (reference.cpp)
  for (size_t i = 0; i < m.states.size(); ++i) {
    auto& st = m.states[i];
    if (st.kind == percept_kind::light || st.kind == percept_kind::no_light) lights.push_back(i);
    if (st.kind == percept_kind::no_light) has_no_light = true;
    if (st.kind == percept_kind::light && st.group >= 0)
      for (int x : m.groups[static_cast<size_t>(st.group)].sensors) covered[static_cast<size_t>(x)] = true;
  }
  bool all = true;
  for (size_t x = 0; x < 64; ++x)
    if (used[x] && !covered[x]) all = false;
  exactly_one = has_no_light && all;
  return lights;
}
}  // namespace

std::optional<std::vector<cube>> infeasible_cubes(const model& m) {
  std::vector<cube> r;
  bool exactly_one = false;
  auto lights = light_states(m, exactly_one);
  for (size_t a = 0; a < lights.size(); ++a)
    for (size_t b = a + 1; b < lights.size(); ++b) {
      state_vector both = bit(lights[a]) | bit(lights[b]);
      r.push_back({both, both});
    }
  if (exactly_one) {
    state_vector all = 0;
    for (size_t l : lights) all |= bit(l);
    r.push_back({all, 0});
  }
  for (size_t i = 0; i < m.states.size(); ++i)
    for (size_t j = 0; j < m.states.size(); ++j)
      if (m.states[i].kind == percept_kind::robot &&
          m.states[j].kind == percept_kind::robot_leaving && m.states[i].group == m.states[j].group) {
        state_vector both = bit(i) | bit(j);
        r.push_back({both, both});
      }
  for (auto& n : m.nevers) {
    auto c = to_cubes(n.condition, 4096);
    if (!c) return std::nullopt;
    r.insert(r.end(), c->begin(), c->end());
  }
  return r;
}

std::vector<std::string> infeasibility_reasons(const model& m, state_vector s) {
  std::vector<std::string> r;
  auto names = state_names(m);
  bool exactly_one = false;
  auto lights = light_states(m, exactly_one);
  std::vector<std::string> on;
  for (size_t l : lights)
    if (s & bit(l)) on.push_back(names[l]);
  if (on.size() > 1)
    r.push_back(fmt::format("at most one of the light states and no-light holds, but {} are true",
                            fmt::format("{}", fmt::join(on, ", "))));
  if (exactly_one && on.empty())
    r.push_back("one of the light states or no-light always holds (the light groups cover "
                "every sensor), but none is true");
  for (size_t i = 0; i < m.states.size(); ++i)
    for (size_t j = 0; j < m.states.size(); ++j)
      if ((s & bit(i)) && (s & bit(j)) && m.states[i].kind == percept_kind::robot &&
          m.states[j].kind == percept_kind::robot_leaving && m.states[i].group == m.states[j].group)
        r.push_back(fmt::format("{} and {} exclude each other", names[i], names[j]));
  for (auto& n : m.nevers)
    if (n.condition.eval(s))
      r.push_back(fmt::format("line {}: never {}", n.pos.line, expr_text(n.condition, names)));
  return r;
}

std::vector<region> winning_regions(const model& m, int set, bool& truncated,
                                    std::size_t max_cubes) {
  truncated = false;
  const size_t n = m.states.size();
  std::vector<cube> infeasible;
  if (auto inf = infeasible_cubes(m)) infeasible = *inf;
  else truncated = true;
  auto feasible_count = [&](const cube& c) {
    std::vector<cube> cs{c};
    for (auto& t : infeasible) {
      cs = subtract(cs, t, max_cubes);
      if (cs.size() > max_cubes) {
        truncated = true;
        break;
      }
      if (cs.empty()) return 0.0;
    }
    double total = 0;
    for (auto& x : cs) total += std::ldexp(1.0, static_cast<int>(n) - std::popcount(x.mask));
    return total;
  };
  std::vector<cube> taken;  // conditions of the members before
  auto make = [&](int b, std::vector<cube> cs) {
    cs = make_disjoint(cs, max_cubes);
    for (auto& t : taken) {
      cs = subtract(cs, t, max_cubes);
      if (cs.size() > max_cubes) {
        truncated = true;
        cs.resize(max_cubes);
      }
      if (cs.empty()) break;
    }
    merge_adjacent(cs);
    region r{b, {}, {}, 0};
    for (auto& c : cs) {
      double f = feasible_count(c);
      if (f == 0) continue;
      r.cubes.push_back(c);
      r.feasible.push_back(f);
      r.states += f;
    }
    return r;
  };
  std::vector<region> out;
  for (int b : m.sets[static_cast<size_t>(set)].members) {
    auto cs = to_cubes(m.behaviors[static_cast<size_t>(b)].condition, 4096);
    if (!cs) {
      truncated = true;
      continue;
    }
    out.push_back(make(b, *cs));
    taken.insert(taken.end(), cs->begin(), cs->end());
  }
  out.push_back(make(-1, {cube{0, 0}}));
  return out;
}

}  // namespace sbs
