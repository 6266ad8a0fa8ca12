// Compiled tables against the reference evaluator: the paper's file on every state of every
// set, random files through the real parser (exhaustive for few states, random vectors for
// up to 64 states and 1000 behaviors), and the disassembly's regions.
#include <doctest/doctest.h>

#include "lang/compile.hpp"
#include "lang/disassembly.hpp"
#include "lang/reference.hpp"
#include "lang_random_sbs.hpp"
#include "lang_test_util.hpp"

using namespace sbs;

namespace {
compiled_rules compile_ok(const std::string& text) {
  auto out = compile_source(text, "random.sbs");
  if (!out.diagnostics.empty()) FAIL_CHECK(out.diagnostics[0].message << "\n" << text);
  REQUIRE(out.rules);
  return std::move(*out.rules);
}
}  // namespace

TEST_CASE("the paper's tables agree with the reference on all 2^16 states of every set") {
  auto out = compile_file(test::paper_path());
  REQUIRE(out.rules);
  auto& r = *out.rules;
  REQUIRE(r.tables.size() == 4);
  long mismatches = 0;
  for (size_t set = 0; set < r.tables.size(); ++set)
    for (state_vector s = 0; s < (1u << 16); ++s)
      if (r.tables[set].decide(s) != reference_decide(r.model, static_cast<int>(set), s)) ++mismatches;
  CHECK(mismatches == 0);
  CHECK(std::string(r.tables[2].form()) == "flat");
}

TEST_CASE("the paper's selections, spot checks by hand from section III") {
  auto out = compile_file(test::paper_path());
  REQUIRE(out.rules);
  auto& m = out.rules->model;
  auto state = [&](std::initializer_list<const char*> names) {
    state_vector s = 0;
    for (auto n : names) s |= state_vector{1} << m.find_state(n);
    return s;
  };
  auto winner = [&](const char* set, state_vector s) {
    int b = out.rules->tables[m.find_set(set)].decide(s);
    return b < 0 ? std::string("default") : m.behaviors[b].id;
  };
  CHECK(winner("SBS-1", state({"no-light"})) == "B-1");
  CHECK(winner("SBS-1", state({"forward-object", "left-light"})) == "B-3");
  CHECK(winner("SBS-1", state({"forward-object", "left-light", "no-rotation"})) == "B-2");
  CHECK(winner("SBS-2", state({"forward-object", "forward-light", "left-object"})) == "B-8");
  CHECK(winner("SBS-2", state({"forward-object", "back-light", "back-object"})) == "B-6");
  CHECK(winner("SBS-1", state({"left-object", "no-light"})) == "default");
  CHECK(winner("SBS-3", state({"forward-robot", "forward-light", "left-object"})) == "B-19");
  CHECK(winner("SBS-3", state({"left-robot", "right-robot", "left-object"})) == "B-10");
  CHECK(winner("SBS-3", state({"forward-object", "back-robot", "forward-light"})) == "B-15");
}

TEST_CASE("random files, few states: tables == reference on every state") {
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    test::random_file_options o;
    o.states = 1 + static_cast<int>(seed % 12);
    o.behaviors = 1 + static_cast<int>(seed * 7 % 40);
    o.sets = 1 + static_cast<int>(seed % 4);
    auto r = compile_ok(test::random_sbs(seed, o));
    for (size_t set = 0; set < r.tables.size(); ++set)
      for (state_vector s = 0; s < (state_vector{1} << o.states); ++s)
        REQUIRE_MESSAGE(r.tables[set].decide(s) == reference_decide(r.model, static_cast<int>(set), s),
                        "seed " << seed << " set " << set << " state " << s);
  }
}

TEST_CASE("random files, up to 64 states and 1000 behaviors: tables == reference on random vectors") {
  test::rng vec{99};
  int cube_form = 0;
  for (std::uint64_t seed = 100; seed < 112; ++seed) {
    test::random_file_options o;
    o.states = seed % 3 == 0 ? 64 : 17 + static_cast<int>(seed % 40);
    o.behaviors = seed % 4 == 0 ? 1000 : 100;
    o.sets = 3;
    o.depth = 3;
    auto r = compile_ok(test::random_sbs(seed, o));
    for (size_t set = 0; set < r.tables.size(); ++set) {
      cube_form += std::string(r.tables[set].form()) == "cubes";
      for (int k = 0; k < 2000; ++k) {
        // Sparse and dense vectors both: random bits, and random bits of random bits.
        state_vector s = vec.next();
        if (k % 2) s &= vec.next() & vec.next();
        REQUIRE(r.tables[set].decide(s) == reference_decide(r.model, static_cast<int>(set), s));
      }
    }
  }
  CHECK(cube_form > 0);  // the large form was exercised
}

TEST_CASE("the flat form with gathered bits: few relevant states, high in the vector") {
  std::string states;
  for (int i = 0; i < 60; ++i) states += "  s" + std::to_string(i) + " = object(forward)\n";
  auto r = compile_ok(test::frame(
      states, "sbs A-1 { B-1: if s20 and not s47 then go  B-2: if s59 or (s3 and s31) then halt\n"
              "  B-3: if not s20 and s40 and s59 then go  B-4: if s8 then halt }"));
  REQUIRE(std::string(r.tables[0].form()) == "flat");
  REQUIRE(r.tables[0].gathered());
  CHECK(r.tables[0].size() == 128);  // 7 relevant states
  test::rng vec{11};
  for (int k = 0; k < 20000; ++k) {
    state_vector s = vec.next();
    if (k % 3 == 0) s &= vec.next();
    REQUIRE(r.tables[0].decide(s) == reference_decide(r.model, 0, s));
  }
}

TEST_CASE("a deep condition that has no small normal form still decides right (fallback)") {
  // (s0 or s1) and (s2 or s3) and ... over 40 states: 2^20 cubes, beyond the DNF limit.
  std::string cond;
  for (int i = 0; i < 40; i += 2)
    cond += (i ? " and " : "") + std::string("(s") + std::to_string(i) + " or s" + std::to_string(i + 1) + ")";
  std::string states;
  for (int i = 0; i < 40; ++i) states += "  s" + std::to_string(i) + " = object(forward)\n";
  auto r = compile_ok(test::frame(states, "sbs A-1 { B-1: if " + cond + " then go  B-2: if s0 then halt }"));
  test::rng vec{5};
  for (int k = 0; k < 5000; ++k) {
    state_vector s = vec.next() | vec.next();
    CHECK(r.tables[0].decide(s) == reference_decide(r.model, 0, s));
  }
}

TEST_CASE("the disassembly's regions partition the feasible states, each to its winner") {
  auto out = compile_file(test::paper_path());
  REQUIRE(out.rules);
  auto& m = out.rules->model;
  for (int set = 0; set < static_cast<int>(m.sets.size()); ++set) {
    bool truncated = true;
    auto regions = winning_regions(m, set, truncated);
    CHECK_FALSE(truncated);
    long bad = 0, feasible = 0;
    double counted = 0;
    for (auto& rg : regions) counted += rg.states;
    for (state_vector s = 0; s < (1u << 16); ++s) {
      if (!reference_feasible(m, s)) continue;
      ++feasible;
      int holders = 0, who = -2;
      for (auto& rg : regions)
        for (auto& c : rg.cubes)
          if (c.contains(s)) ++holders, who = rg.behavior;
      if (holders != 1 || who != reference_decide(m, set, s)) ++bad;
    }
    CHECK(bad == 0);
    CHECK(counted == static_cast<double>(feasible));
  }
}

TEST_CASE("feasibility: exactly one light state only when the light groups cover all 8 sensors") {
  auto part = compile_ok(test::frame("  fl = light(forward)\n  nl = no-light", "sbs A-1 { B-1: if fl then go }"));
  CHECK(reference_feasible(part.model, 0));      // the brightest may be on sensor 0, 5, 6 or 7
  CHECK_FALSE(reference_feasible(part.model, 3));  // both at once
  std::string all =
      "sensors { f = 1 2 3 4  b = 6 7  l = 0  r = 5 }\nstates { a = light(f)  b2 = light(b)  c = light(l)\n"
      "  d = light(r)  n = no-light }\nactions { go = stop() }\nsituations { S = M or not M -> A-1 }\n"
      "sbs A-1 { B-1: if a then go }\ndefault go\n";
  auto full = compile_ok(all);
  int feasible = 0;
  for (state_vector s = 0; s < 32; ++s) feasible += reference_feasible(full.model, s);
  CHECK(feasible == 5);
  CHECK_FALSE(reference_feasible(full.model, 0));
  auto inf = infeasible_cubes(full.model);
  REQUIRE(inf);
  for (state_vector s = 0; s < 32; ++s) {
    bool in = false;
    for (auto& c : *inf) in = in || c.contains(s);
    CHECK(in == !reference_feasible(full.model, s));
  }
}
