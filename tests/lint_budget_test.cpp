// Issue 14: the variable order chosen for the file, the node budget and what lint says when it
// gives up. Every budget here is a node budget (the time budget is set far out of reach), so
// no outcome depends on the machine's speed or load.
#include <doctest/doctest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "lang/compile.hpp"
#include "lang/lint.hpp"
#include "lang/lint_bdd.hpp"
#include "lang/lint_order.hpp"
#include "lang/lint_report.hpp"
#include "lang/reference.hpp"
#include "lint_model_gen.hpp"

using namespace sbs;
using sbs::testing::generated_sbs;
using sbs::testing::text_shape;

namespace {

model compiled(const std::string& text) {
  auto c = compile_source(text, "generated.sbs");
  REQUIRE(c.rules);
  REQUIRE_FALSE(has_errors(c.diagnostics));
  auto m = c.rules->model;
  m.file = "generated.sbs";
  return m;
}

lint_options node_budget(std::size_t nodes, std::size_t declared = 1u << 16) {
  lint_options o;
  o.budget_seconds = 1e6;      // steps: never the limit here
  o.wall_limit_seconds = 1e9;  // nor the clock, in any test
  o.max_nodes = nodes;
  o.declared_order_nodes = declared;
  o.max_cubes = 1u << 20;
  return o;
}

// What brute force says about one set: counts, uncovered states, dead and unsatisfiable
// members, tie pairs.
struct truth {
  std::uint64_t feasible = 0, uncovered = 0;
  std::vector<char> uncovered_s, feasible_s;
  std::set<std::string> dead, unsat, alive;
  std::set<std::pair<std::string, std::string>> ties;
};

truth enumerate(const model& m, int set) {
  truth t;
  auto n = m.states.size();
  t.uncovered_s.assign(std::size_t{1} << n, 0);
  t.feasible_s.assign(std::size_t{1} << n, 0);
  std::map<int, bool> wins, sat;
  for (state_vector s = 0; s < (state_vector{1} << n); ++s) {
    if (!reference_feasible(m, s)) continue;
    t.feasible_s[s] = 1;
    ++t.feasible;
    auto hits = reference_applicable(m, set, s);
    if (hits.empty()) {
      ++t.uncovered;
      t.uncovered_s[s] = 1;
      continue;
    }
    wins[hits[0]] = true;
    for (int h : hits) sat[h] = true;
    for (std::size_t k = 1; k < hits.size(); ++k)
      if (m.behaviors[static_cast<std::size_t>(hits[k])].propositions.size() ==
          m.behaviors[static_cast<std::size_t>(hits[0])].propositions.size())
        t.ties.insert({m.behaviors[static_cast<std::size_t>(hits[0])].id,
                       m.behaviors[static_cast<std::size_t>(hits[k])].id});
  }
  for (int b : m.sets[static_cast<std::size_t>(set)].members) {
    auto& id = m.behaviors[static_cast<std::size_t>(b)].id;
    if (!sat[b]) t.unsat.insert(id);
    else if (!wins[b]) t.dead.insert(id);
    else t.alive.insert(id);
  }
  return t;
}

std::string set_of(const diagnostic& d) {
  auto at = d.message.find(" in ");
  auto s = d.message.substr(at + 4);
  return s.substr(0, s.find(':'));
}

// lint's findings on `m` match brute force exactly, set by set.
void check_exact(const model& m, const lint_result& r) {
  REQUIRE(r.coverage.size() == m.sets.size());
  std::set<std::string> unsat_lint, unsat_true;
  std::set<std::pair<std::string, std::string>> ties_lint, ties_true;
  for (auto& d : r.diagnostics) {
    CHECK(d.exact);
    if (d.code == "unsatisfiable") unsat_lint.insert(d.subject);
    if (d.code == "tie") ties_lint.insert({d.message.substr(0, d.message.find(' ')), d.subject});
  }
  for (int s = 0; s < static_cast<int>(m.sets.size()); ++s) {
    auto t = enumerate(m, s);
    auto& cov = r.coverage[static_cast<std::size_t>(s)];
    CHECK(cov.exact);
    CHECK(cov.feasible == t.feasible);
    CHECK(cov.uncovered == t.uncovered);
    std::set<std::string> dead_lint;
    for (auto& d : r.diagnostics)
      if (d.code == "dead-rule" && set_of(d) == m.sets[static_cast<std::size_t>(s)].name) dead_lint.insert(d.subject);
    CHECK(dead_lint == t.dead);
    unsat_true.insert(t.unsat.begin(), t.unsat.end());
    // Ties are reported once per pair, in the first set.
    for (auto& p : t.ties) ties_true.insert(p);
    // The cubes cover exactly the uncovered feasible states.
    std::vector<char> in_cube(t.feasible_s.size(), 0);
    for (auto& c : cov.cubes) {
      std::uint64_t care = 0, value = 0;
      for (auto& lit : c) {
        bool neg = lit.rfind("not ", 0) == 0;
        int v = m.find_state(neg ? lit.substr(4) : lit);
        REQUIRE(v >= 0);
        care |= std::uint64_t{1} << v;
        if (!neg) value |= std::uint64_t{1} << v;
      }
      for (state_vector x = 0; x < t.feasible_s.size(); ++x)
        if (t.feasible_s[x] && (x & care) == value) {
          in_cube[x] = 1;
          REQUIRE(t.uncovered_s[x]);
        }
    }
    if (!cov.truncated)
      for (state_vector x = 0; x < t.feasible_s.size(); ++x)
        if (t.uncovered_s[x]) REQUIRE(in_cube[x]);
  }
  CHECK(unsat_lint == unsat_true);
  CHECK(ties_lint == ties_true);
}

// A tie finding's pairs (winner, loser, set): one from a single pair's message ("A and B (N
// propositions each) can both apply in SET; ..."), or one per note of a behavior's grouped
// ties ("A and B can both apply in SET; ...").
std::vector<std::tuple<std::string, std::string, std::string>> tie_pairs(const nlohmann::json& d) {
  auto parse = [](const std::string& m) {
    auto a = m.substr(0, m.find(' '));
    auto rest = m.substr(a.size() + 5);  // after " and "
    auto b = rest.substr(0, rest.find(' '));
    auto at = m.find(" can both apply in ") + 19;
    return std::make_tuple(a, b, m.substr(at, m.find(';', at) - at));
  };
  std::vector<std::tuple<std::string, std::string, std::string>> out;
  const std::string m = d["message"];
  if (m.find(" ties with ") == std::string::npos) out.push_back(parse(m));
  else
    for (const auto& n : d["notes"]) out.push_back(parse(n["message"].get<std::string>()));
  return out;
}

// The findings of `got` against the snapshot `expected`: equal, but for ties, which lint_source
// now groups per behavior (every pair a note): the snapshot's one pair must be the group's first.
void check_against_snapshot(const nlohmann::json& got, const nlohmann::json& expected, bool cubes_too) {
  REQUIRE(got["diagnostics"].size() == expected["diagnostics"].size());
  for (std::size_t i = 0; i < got["diagnostics"].size(); ++i) {
    auto& g = got["diagnostics"][i];
    auto& e = expected["diagnostics"][i];
    CHECK(g["code"] == e["code"]);
    CHECK(g["subject"] == e["subject"]);
    if (g["code"] == "tie") {
      auto pairs = tie_pairs(g);
      REQUIRE(!pairs.empty());
      CHECK(pairs.front() == tie_pairs(e).front());
      for (const auto& [a, b, set] : pairs) CHECK(b == g["subject"].get<std::string>());
      CHECK(g["line"] == e["line"]);
    } else if (cubes_too || g["code"] != "coverage-gap") {
      CHECK(g == e);
    }
  }
  if (cubes_too) CHECK(got["coverage"] == expected["coverage"]);
}

nlohmann::json as_cli_json(const lint_result& r, const std::string& file) {
  nlohmann::json ds = nlohmann::json::array(), cov = nlohmann::json::array();
  append_lint_json(r, file, ds, cov);
  return {{"diagnostics", ds}, {"coverage", cov}};
}

}  // namespace

TEST_CASE("the chosen order puts the states of one rule next to each other") {
  text_shape sh;
  sh.states = 64;
  sh.behaviors = 400;
  sh.shuffle_declarations = true;
  auto m = compiled(generated_sbs(3, sh));
  std::vector<int> declared(m.states.size());
  for (std::size_t i = 0; i < declared.size(); ++i) declared[i] = static_cast<int>(i);
  auto order = lint_variable_order(m);
  auto sorted = order;
  std::sort(sorted.begin(), sorted.end());
  CHECK(sorted == declared);  // a permutation
  // Shuffled declarations: each IF part spans about 40 levels declared, a dozen chosen.
  auto before = lint_order_span(m, declared), after = lint_order_span(m, order);
  MESSAGE("total span declared " << before << ", chosen " << after);
  CHECK(after * 3 < before);
  CHECK(lint_variable_order(m) == order);  // deterministic
}

TEST_CASE("structured 20-state files against brute force, in either order") {
  for (bool shuffled : {false, true})
    for (std::uint64_t seed : {1u}) {
      text_shape sh;
      sh.states = 20;
      sh.behaviors = 120;
      sh.shuffle_declarations = shuffled;
      auto m = compiled(generated_sbs(seed, sh));
      INFO("seed " << seed << (shuffled ? " shuffled" : ""));
      // The declaration order first (as shipped), then the chosen order only.
      check_exact(m, lint_model(m, node_budget(1u << 22)));
      check_exact(m, lint_model(m, node_budget(1u << 22, 0)));
    }
}

TEST_CASE("the manager never grows past its node budget") {
  lint_bdd::budget b;
  b.max_nodes = 5000;
  lint_bdd::manager mgr(40, {}, b);
  std::mt19937_64 rng(5);
  bool thrown = false;
  try {
    lint_bdd::node f = lint_bdd::manager::zero;
    for (int i = 0; i < 10000; ++i) {
      // Pairs far apart in the order: the union of x_i and x_{i+20} needs 2^20 nodes.
      int v = static_cast<int>(rng() % 20);
      f = mgr.lor(f, mgr.land(rng() % 2 ? mgr.var(v) : mgr.lnot(mgr.var(v)), mgr.var(v + 20)));
    }
  } catch (const lint_bdd::budget_exceeded& e) {
    thrown = true;
    CHECK(e.what == lint_bdd::budget_exceeded::limit::nodes);
  }
  CHECK(thrown);
  CHECK(mgr.size() <= 5000);
}

TEST_CASE("sampling draws feasible states uniformly") {
  lint_bdd::manager mgr(3);
  // x0 or (x1 and x2): 5 of 8 assignments.
  auto f = mgr.lor(mgr.var(0), mgr.land(mgr.var(1), mgr.var(2)));
  std::mt19937_64 rng(1);
  std::map<state_vector, int> seen;
  for (int i = 0; i < 50000; ++i) {
    auto s = mgr.sample(f, rng);
    REQUIRE(mgr.eval(f, s));
    ++seen[s];
  }
  CHECK(seen.size() == 5);
  for (auto& [s, k] : seen) CHECK(std::abs(k - 10000) < 600);  // 6 sd of a binomial
}

TEST_CASE("a tiny node budget: lint gives up, says so, and its estimate is deterministic and covers") {
  int files = 0, covered = 0, gave_up_dead = 0;
  for (std::uint64_t seed = 1; files < 20; ++seed) {
    REQUIRE(seed < 200);
    text_shape sh;
    sh.states = 16;
    sh.behaviors = 60;
    sh.window = 8;
    sh.min_literals = 2;
    sh.max_literals = 4;
    sh.shuffle_declarations = seed % 2 == 0;
    auto m = compiled(generated_sbs(seed, sh));
    auto opt = node_budget(300, 100);
    opt.samples = 2000;
    auto r = lint_model(m, opt);
    // Set 1 must have given up on its coverage for the file to count.
    auto& cov = r.coverage[0];
    if (cov.exact) continue;
    ++files;
    INFO("seed " << seed);
    // Same file, same output.
    auto again = lint_model(m, opt);
    CHECK(as_cli_json(r, "f.sbs") == as_cli_json(again, "f.sbs"));
    auto t = enumerate(m, 0);
    REQUIRE(cov.estimate);
    CHECK(cov.estimate->samples == 2000);
    CHECK(cov.cubes.empty());
    CHECK(cov.uncovered == 0);
    // The file's 300 nodes are shared out among its 4 sets: the first gets a quarter.
    CHECK(cov.gave_up == "after 75 BDD nodes");
    double share = static_cast<double>(t.uncovered) / static_cast<double>(t.feasible);
    if (cov.estimate->low <= share && share <= cov.estimate->high) ++covered;
    // The finding says it is not exact, in words, and in JSON and SARIF.
    const diagnostic* gap = nullptr;
    for (auto& d : r.diagnostics)
      if (d.code == "coverage-gap" && d.subject == "SBS-1") gap = &d;
    REQUIRE(gap);
    CHECK_FALSE(gap->exact);
    CHECK(gap->message.rfind("coverage of SBS-1 not exact: the analysis gave up after 75 BDD nodes", 0) == 0);
    CHECK(gap->message.find("2000 uniform samples") != std::string::npos);
    CHECK((gap->severity == severity::warning) == (cov.estimate->hits > 0));
    auto j = as_cli_json(r, "f.sbs");
    CHECK(j["coverage"][0]["exact"] == false);
    CHECK(j["coverage"][0]["uncovered"].is_null());
    CHECK(j["coverage"][0]["interval"].size() == 2);
    CHECK(j["coverage"][0]["samples"] == 2000);
    // Dead rules: every one reported is dead; those not decided are named in a note.
    std::set<std::string> undecided_note;
    for (auto& d : r.diagnostics) {
      if (d.code == "dead-rule" && d.severity == severity::warning && set_of(d) == "SBS-1")
        CHECK(t.dead.count(d.subject));
      if (d.code == "dead-rule" && d.severity == severity::note && d.subject == "SBS-1") {
        CHECK_FALSE(d.exact);
        // Members no sample shows winning are named as not decided; or only ties were cut short.
        CHECK((d.message.find("is not decided") != std::string::npos ||
               d.message.find("ties are not all checked") != std::string::npos));
        ++gave_up_dead;
      }
    }
  }
  MESSAGE(covered << " of 20 intervals cover the true share; " << gave_up_dead << " undecided notes");
  CHECK(covered >= 19);
}

TEST_CASE("files exact within the budget give what they gave before the budget") {
  // tests/lint_expected/*.json: `sbs lint --format json` of these files on the tree before
  // issue 14 (run in the file's directory).
  auto dir = std::string(SBS_SOURCE_DIR);
  std::vector<std::pair<std::string, std::string>> files = {
      {dir + "/tests/golden/lint/clean.sbs", "clean"},
      {dir + "/tests/golden/lint/findings.sbs", "findings"},
      {dir + "/tests/golden/paper-ok.sbs", "paper-ok"},
      {dir + "/rules/yamada-saito.sbs", "yamada-saito"},
      {dir + "/rules/steady-push.sbs", "steady-push"}};
  for (auto& [path, name] : files) {
    INFO(path);
    auto base = path.substr(path.rfind('/') + 1);
    auto r = lint_source(sbs_test::read_file(path), base);
    auto expected = nlohmann::json::parse(sbs_test::read_file(dir + "/tests/lint_expected/" + name + ".json"));
    check_against_snapshot(as_cli_json(r, base), expected, true);
  }
  // Generated 20-state files (200 behaviors, windows of 12), declared in window order and
  // shuffled: as exact as before, the same counts, dead rules and ties, and cubes that cover
  // the same states (the cubes themselves depend on the variable order).
  for (bool shuffled : {false, true}) {
    text_shape sh;
    sh.states = 20;
    sh.behaviors = 200;
    sh.shuffle_declarations = shuffled;
    std::string name = shuffled ? "window20-shuffled" : "window20";
    auto text = generated_sbs(shuffled ? 2 : 1, sh);
    auto r = lint_source(text, name + ".sbs");
    auto got = as_cli_json(r, name + ".sbs");
    auto expected = nlohmann::json::parse(sbs_test::read_file(dir + "/tests/lint_expected/" + name + ".json"));
    INFO(name);
    check_against_snapshot(got, expected, false);
    REQUIRE(got["coverage"].size() == expected["coverage"].size());
    for (std::size_t i = 0; i < got["coverage"].size(); ++i) {
      CHECK(got["coverage"][i]["feasible"] == expected["coverage"][i]["feasible"]);
      CHECK(got["coverage"][i]["uncovered"] == expected["coverage"][i]["uncovered"]);
      CHECK_FALSE(got["coverage"][i].contains("exact"));
    }
  }
}

TEST_CASE("lint_source keeps every tie pair of lint_model: one finding per behavior, a note per pair") {
  auto dir = std::string(SBS_SOURCE_DIR);
  text_shape sh;
  sh.states = 20;
  sh.behaviors = 200;
  for (const auto& [text, name] : std::vector<std::pair<std::string, std::string>>{
           {sbs_test::read_file(dir + "/rules/yamada-saito.sbs"), "yamada-saito.sbs"},
           {generated_sbs(1, sh), "window20.sbs"}}) {
    INFO(name);
    auto compiled = compile_source(text, name);
    REQUIRE(compiled.rules);
    lint_options every;
    every.every_tie = true;
    auto all = lint_model(compiled.rules->model, every);
    std::set<std::tuple<std::string, std::string, std::string>> want, got;
    const auto all_json = as_cli_json(all, name), source_json = as_cli_json(lint_source(text, name), name);
    for (const auto& d : all_json["diagnostics"])
      if (d["code"] == "tie")
        for (auto& p : tie_pairs(d)) want.insert(p);
    std::set<std::pair<int, int>> places;
    for (const auto& d : source_json["diagnostics"])
      if (d["code"] == "tie") {
        CHECK(places.insert({d["line"].get<int>(), d["column"].get<int>()}).second);  // one per place
        for (auto& p : tie_pairs(d)) CHECK(got.insert(p).second);
      }
    CHECK(got == want);
    CHECK(want.size() > places.size());  // some behavior ties with more than one
  }
}

TEST_CASE("a set cancel flag stops lint at once, with no result") {
  text_shape sh;
  sh.states = 20;
  sh.behaviors = 100;
  auto m = compiled(generated_sbs(1, sh));
  std::atomic<bool> cancel{true};
  auto opt = node_budget(1u << 22);
  opt.cancel = &cancel;
  CHECK_THROWS_AS(lint_model(m, opt), lint_bdd::cancelled);
  CHECK_THROWS_AS(lint_source(generated_sbs(1, sh), "g.sbs", opt), lint_bdd::cancelled);
  cancel = false;  // not set: the same analysis runs to the end
  check_exact(m, lint_model(m, opt));
}

TEST_CASE("the budget is counted work; the clock is only a safety net, and says so") {
  lint_options o;
  auto w = lint_work_budget(o);  // the default: 8 s of the reference machine
  CHECK(w.steps == 12000000);
  CHECK(w.nodes == 4000000);
  CHECK(w.wall_seconds == doctest::Approx(34));
  o.budget_seconds = 1000;
  CHECK(lint_work_budget(o).nodes == 8388608);  // memory stays bounded
  // A safety limit already passed: every set of issue 14's file (each takes tens of thousands
  // of steps, the clock is read every 4096) stops on it and its findings say so.
  text_shape sh;
  auto m = compiled(generated_sbs(1, sh));
  lint_options late;
  late.wall_limit_seconds = 1e-9;
  auto r = lint_model(m, late);
  REQUIRE(r.coverage.size() == 4);
  for (auto& c : r.coverage) {
    CHECK_FALSE(c.exact);
    CHECK(c.gave_up.find("the wall-clock safety limit (this result depends on the machine's speed)") !=
          std::string::npos);
  }
}
