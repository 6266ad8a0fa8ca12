// sbs diff: the changed states, as cubes with before/after, against brute force: on the
// paper's file with one condition edited, and on random pairs of models.
#include <doctest/doctest.h>

#include <random>

#include "lang/compile.hpp"
#include "lang/reference.hpp"
#include "lang/semantic_diff.hpp"
#include "lang_test_util.hpp"
#include "lint_model_gen.hpp"

using namespace sbs;

namespace {
decision_ref decide(const model& m, int set, state_vector s) {
  int b = reference_decide(m, set, s);
  if (b < 0) return {"", m.actions[static_cast<std::size_t>(m.default_action)].name};
  auto& bd = m.behaviors[static_cast<std::size_t>(b)];
  return {bd.id, m.actions[static_cast<std::size_t>(bd.action)].name};
}

// Both models declare the same states in the same order (as the tests here make them).
void check_against_brute_force(const model& a, const model& b, const semantic_diff_result& r) {
  REQUIRE(r.states.size() == a.states.size());
  std::size_t n = a.states.size();
  for (auto& sd : r.sets) {
    int sa = a.find_set(sd.set), sb = b.find_set(sd.set);
    std::uint64_t feasible = 0, changed = 0;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> masks;  // care, value per change
    for (auto& c : sd.changes) {
      std::uint64_t care = 0, value = 0;
      for (auto& lit : c.cube) {
        bool neg = lit.rfind("not ", 0) == 0;
        int v = a.find_state(neg ? lit.substr(4) : lit);
        REQUIRE(v >= 0);
        care |= std::uint64_t{1} << v;
        if (!neg) value |= std::uint64_t{1} << v;
      }
      masks.push_back({care, value});
    }
    std::vector<std::uint64_t> per_cube(sd.changes.size());
    for (state_vector s = 0; s < (state_vector{1} << n); ++s) {
      if (!reference_feasible(a, s) || !reference_feasible(b, s)) continue;
      ++feasible;
      auto before = decide(a, sa, s), after = decide(b, sb, s);
      bool differs = !(before == after);
      changed += differs;
      bool in_some = false;
      for (std::size_t k = 0; k < masks.size(); ++k)
        if ((s & masks[k].first) == masks[k].second) {
          in_some = true;
          ++per_cube[k];
          CHECK(sd.changes[k].before == before);
          CHECK(sd.changes[k].after == after);
        }
      CHECK(in_some == differs);
    }
    CHECK(sd.feasible == feasible);
    CHECK(sd.changed == changed);
    for (std::size_t k = 0; k < masks.size(); ++k) CHECK(sd.changes[k].states == per_cube[k]);
  }
}
}  // namespace

TEST_CASE("a file against itself: no change") {
  auto out = compile_file(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  REQUIRE(out.rules);
  auto r = semantic_diff(out.rules->model, out.rules->model);
  CHECK_FALSE(r.changed());
  CHECK(r.sets.size() == 4);
  for (auto& s : r.sets) CHECK(s.changes.empty());
}

TEST_CASE("editing one condition of the paper shows exactly the changed cubes") {
  auto text = test::read_text(test::paper_path());
  auto a = compile_source(text, "old.sbs");
  std::string edited = text;
  std::string from = "B-18: if forward-robot and not forward-light then direction-change";
  auto at = edited.find(from);
  REQUIRE(at != std::string::npos);
  edited.replace(at, from.size(), "B-18: if forward-robot and back-light then direction-change");
  auto b = compile_source(edited, "new.sbs");
  REQUIRE(a.rules);
  REQUIRE(b.rules);
  auto r = semantic_diff(a.rules->model, b.rules->model);
  CHECK(r.changed());
  check_against_brute_force(a.rules->model, b.rules->model, r);
  // Only SBS-3 holds B-18.
  for (auto& s : r.sets) CHECK((s.changed > 0) == (s.set == "SBS-3"));
  auto only = semantic_diff(a.rules->model, b.rules->model, std::string("SBS-1"));
  CHECK_FALSE(only.changed());
}

TEST_CASE("random pairs of models: one behavior's condition or action changed") {
  std::mt19937_64 rng(5);
  int changed = 0;
  for (int round = 0; round < 150; ++round) {
    testing::gen_shape g;
    g.states = 1 + static_cast<int>(rng() % 10);
    g.behaviors = 1 + static_cast<int>(rng() % 12);
    g.sets = 1 + static_cast<int>(rng() % 3);
    auto a = testing::random_model(rng, g);
    auto b = a;
    auto& bd = b.behaviors[rng() % b.behaviors.size()];
    if (rng() % 2) {
      bd.condition = testing::random_expr(rng, g.states, 2);
      bd.propositions = bd.condition.variables();
    } else {
      bd.action = static_cast<int>((bd.action + 1) % static_cast<int>(b.actions.size()));
    }
    auto r = semantic_diff(a, b);
    changed += r.changed();
    check_against_brute_force(a, b, r);
  }
  CHECK(changed > 30);
}
