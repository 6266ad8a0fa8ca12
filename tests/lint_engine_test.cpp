// The BDD engine and the analyses, against brute-force enumeration with the reference
// evaluator (reference.hpp) on many random models of up to 16 states.
#include <doctest/doctest.h>

#include <map>
#include <random>
#include <set>

#include "lang/lint.hpp"
#include "lang/lint_bdd.hpp"
#include "lang/lint_feasible.hpp"
#include "lang/reference.hpp"
#include "lint_model_gen.hpp"

using namespace sbs;
using sbs::testing::gen_shape;
using sbs::testing::random_expr;
using sbs::testing::random_model;

TEST_CASE("bdd counts and evaluates like the expression, on random expressions") {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 200; ++round) {
    int n = 1 + static_cast<int>(rng() % 12);
    lint_bdd::manager mgr(n);
    auto e = random_expr(rng, n, 4);
    auto f = random_expr(rng, n, 4);
    auto be = mgr.from_expr(e), bf = mgr.from_expr(f);
    auto both = mgr.land(be, bf), either = mgr.lor(be, bf), ne = mgr.lnot(be);
    std::uint64_t ce = 0, cb = 0, co = 0;
    bool meet = false;
    for (state_vector s = 0; s < (state_vector{1} << n); ++s) {
      bool x = e.eval(s), y = f.eval(s);
      ce += x, cb += x && y, co += x || y;
      meet |= x && y;
      REQUIRE(mgr.eval(be, s) == x);
      REQUIRE(mgr.eval(ne, s) == !x);
      REQUIRE(mgr.eval(both, s) == (x && y));
    }
    CHECK(mgr.count(be) == ce);
    CHECK(mgr.count(both) == cb);
    CHECK(mgr.count(either) == co);
    CHECK(mgr.intersects(be, bf) == meet);
    // An ISOP covers exactly the function.
    std::vector<lint_bdd::cube> cubes;
    REQUIRE(mgr.isop(be, be, 1u << 20, cubes));
    lint_bdd::node u = lint_bdd::manager::zero;
    for (auto& c : cubes) u = mgr.lor(u, mgr.from_cube(c));
    CHECK(u == be);
  }
}

TEST_CASE("counts are exact up to 2^64") {
  lint_bdd::manager mgr(64);
  CHECK(mgr.count(lint_bdd::manager::one) == (static_cast<lint_bdd::count_t>(1) << 64));
  CHECK(mgr.count(mgr.var(63)) == (static_cast<lint_bdd::count_t>(1) << 63));
  auto f = mgr.lor(mgr.var(0), mgr.var(63));
  CHECK(mgr.count(f) == (static_cast<lint_bdd::count_t>(3) << 62));
  CHECK(count_to_string(static_cast<lint_bdd::count_t>(1) << 64) == "18446744073709551616");
}

namespace {

struct brute {
  std::uint64_t feasible = 0, uncovered = 0;
  std::set<int> unsatisfiable;
  std::map<int, std::set<int>> dead;  // behavior -> winners over its feasible states
  std::set<std::pair<int, int>> ties;
  std::vector<bool> feasible_s, uncovered_s;
};

brute enumerate(const model& m, int set) {
  brute r;
  auto n = m.states.size();
  auto& members = m.sets[static_cast<size_t>(set)].members;
  std::map<int, bool> wins, sat;
  std::map<int, std::set<int>> takers;
  r.feasible_s.resize(std::size_t{1} << n);
  r.uncovered_s.resize(std::size_t{1} << n);
  for (state_vector s = 0; s < (state_vector{1} << n); ++s) {
    if (!reference_feasible(m, s)) continue;
    r.feasible_s[s] = true;
    ++r.feasible;
    auto hits = reference_applicable(m, set, s);
    if (hits.empty()) {
      ++r.uncovered;
      r.uncovered_s[s] = true;
      continue;
    }
    wins[hits[0]] = true;
    for (int h : hits) {
      sat[h] = true;
      takers[h].insert(hits[0]);
    }
    for (std::size_t k = 1; k < hits.size(); ++k)
      if (m.behaviors[static_cast<size_t>(hits[k])].propositions.size() ==
          m.behaviors[static_cast<size_t>(hits[0])].propositions.size())
        r.ties.insert({hits[0], hits[k]});
  }
  for (int b : members) {
    if (!sat[b]) r.unsatisfiable.insert(b);
    else if (!wins[b]) r.dead[b] = takers[b];
  }
  return r;
}

}  // namespace

TEST_CASE("lint_model agrees with brute force on random models of up to 16 states") {
  std::mt19937_64 rng(20261214);
  int checked_dead = 0, checked_gaps = 0, checked_ties = 0;
  for (int round = 0; round < 300; ++round) {
    gen_shape g;
    g.states = 1 + static_cast<int>(rng() % 16);
    g.behaviors = 1 + static_cast<int>(rng() % 20);
    g.sets = 1 + static_cast<int>(rng() % 3);
    g.nevers = static_cast<int>(rng() % 3);
    g.kinds = rng() % 4 != 0;
    auto m = random_model(rng, g);
    lint_options opt;
    opt.max_cubes = 1u << 20;
    auto res = lint_model(m, opt);
    REQUIRE(res.coverage.size() == m.sets.size());
    std::set<int> unsat_all;
    std::set<std::pair<int, int>> ties_all;
    std::map<std::string, std::set<std::string>> dead_lint;  // "set/B" -> winners
    std::set<std::string> unsat_lint;
    std::set<std::pair<std::string, std::string>> ties_lint;
    for (auto& d : res.diagnostics) {
      if (d.code == "unsatisfiable") unsat_lint.insert(d.subject);
      if (d.code == "tie") {
        REQUIRE(d.notes.size() == 1);
        auto a = d.message.substr(0, d.message.find(' '));
        ties_lint.insert({a, d.subject});
      }
      if (d.code == "dead-rule") {
        auto set = d.message.substr(d.message.find(" in ") + 4);
        set = set.substr(0, set.find(':'));
        auto& w = dead_lint[set + "/" + d.subject];
        for (auto& nt : d.notes)
          if (nt.message.find("wins some") != std::string::npos)
            w.insert(nt.message.substr(0, nt.message.find(' ')));
      }
    }
    std::map<std::string, std::set<std::string>> dead_brute;
    for (int s = 0; s < static_cast<int>(m.sets.size()); ++s) {
      auto br = enumerate(m, s);
      auto& cov = res.coverage[static_cast<size_t>(s)];
      CHECK(cov.feasible == br.feasible);
      CHECK(cov.uncovered == br.uncovered);
      CHECK_FALSE(cov.truncated);
      for (int b : br.unsatisfiable) unsat_all.insert(b);
      for (auto& [b, ws] : br.dead) {
        auto& w = dead_brute[m.sets[static_cast<size_t>(s)].name + "/" + m.behaviors[static_cast<size_t>(b)].id];
        for (int x : ws) w.insert(m.behaviors[static_cast<size_t>(x)].id);
        ++checked_dead;
      }
      for (auto& t : br.ties) ties_all.insert(t);
      // The cubes, restricted to feasible states, are exactly the uncovered states, and the
      // per-cube counts are right and sorted.
      std::vector<bool> in_cube(br.feasible_s.size());
      for (std::size_t k = 0; k < cov.cubes.size(); ++k) {
        std::uint64_t care = 0, value = 0;
        for (auto& lit : cov.cubes[k]) {
          bool neg = lit.rfind("not ", 0) == 0;
          int v = m.find_state(neg ? lit.substr(4) : lit);
          REQUIRE(v >= 0);
          care |= std::uint64_t{1} << v;
          if (!neg) value |= std::uint64_t{1} << v;
        }
        std::uint64_t count = 0;
        for (state_vector x = 0; x < br.feasible_s.size(); ++x)
          if (br.feasible_s[x] && (x & care) == value) {
            in_cube[x] = true;
            ++count;
            CHECK(br.uncovered_s[x]);
          }
        CHECK(cov.cube_states[k] == count);
        if (k > 0) CHECK(cov.cube_states[k - 1] >= cov.cube_states[k]);
      }
      for (state_vector x = 0; x < br.feasible_s.size(); ++x)
        if (br.uncovered_s[x]) CHECK(in_cube[x]);
      if (br.uncovered) ++checked_gaps;
    }
    std::set<std::string> unsat_ids;
    for (int b : unsat_all) unsat_ids.insert(m.behaviors[static_cast<size_t>(b)].id);
    // brute force only sees members of sets; every generated behavior is in some set.
    CHECK(unsat_lint == unsat_ids);
    CHECK(dead_lint == dead_brute);
    std::set<std::pair<std::string, std::string>> ties_ids;
    for (auto& [a, b] : ties_all)
      ties_ids.insert({m.behaviors[static_cast<size_t>(a)].id, m.behaviors[static_cast<size_t>(b)].id});
    checked_ties += static_cast<int>(ties_ids.size());
    CHECK(ties_lint == ties_ids);
  }
  // The random models do exercise every analysis.
  CHECK(checked_dead > 20);
  CHECK(checked_gaps > 20);
  CHECK(checked_ties > 20);
}

TEST_CASE("the feasible set equals reference_feasible") {
  std::mt19937_64 rng(99);
  for (int round = 0; round < 200; ++round) {
    gen_shape g;
    g.states = 1 + static_cast<int>(rng() % 12);
    g.nevers = static_cast<int>(rng() % 3);
    auto m = random_model(rng, g);
    lint_bdd::manager mgr(g.states);
    auto f = lint_feasible(m, mgr);
    for (state_vector s = 0; s < (state_vector{1} << g.states); ++s)
      REQUIRE(mgr.eval(f, s) == reference_feasible(m, s));
  }
}
