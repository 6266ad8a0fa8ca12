// Lint on hand-built models (the paper's dead-by-union B-14), and the JSON and SARIF
// renderings of its findings.
#include <doctest/doctest.h>

#include "lang/lint.hpp"
#include "lang/lint_report.hpp"
#include "lang/sarif.hpp"

using namespace sbs;

namespace {
// The SBS-3 fragment of the paper: B-14 forward-robot -> stop is taken by B-18
// (forward-robot and not forward-light) and B-19 (forward-robot and forward-light).
model paper_fragment() {
  model m;
  m.file = "frag.sbs";
  m.groups = {{"forward", {1, 2, 3, 4}, {2, 3}}, {"back", {6, 7}, {3, 3}}, {"spare", {0}, {4, 3}}};
  m.states = {{"forward-robot", percept_kind::robot, 0, {6, 3}},
              {"forward-light", percept_kind::light, 0, {7, 3}},
              {"back-robot", percept_kind::robot, 1, {8, 3}},
              {"back-robot-leaving", percept_kind::robot_leaving, 1, {9, 3}}};
  m.actions = {{"go-ahead", {}, {11, 3}}, {"stop", {}, {12, 3}}, {"turn", {}, {13, 3}},
               {"never-used", {}, {14, 3}}};
  m.default_action = 0;
  behavior_set s;
  s.name = "SBS-3";
  s.pos = {20, 1};
  m.sets.push_back(s);
  auto add = [&](std::string id, int number, expr e, int action, int line) {
    behavior_def b;
    b.id = id;
    b.number = number;
    b.condition = e;
    b.action = action;
    b.declared_in = 0;
    b.propositions = e.variables();
    b.pos = {line, 3};
    m.sets[0].own.push_back(static_cast<int>(m.behaviors.size()));
    m.behaviors.push_back(b);
  };
  expr e14; e14.add_var(0); add("B-14", 14, e14, 1, 21);
  expr e18; e18.add_and(e18.add_var(0), e18.add_not(e18.add_var(1))); add("B-18", 18, e18, 2, 22);
  expr e19; e19.add_and(e19.add_var(0), e19.add_var(1)); add("B-19", 19, e19, 2, 23);
  // back-robot and back-robot-leaving exclude each other: unsatisfiable.
  expr e20; e20.add_and(e20.add_var(2), e20.add_var(3)); add("B-20", 20, e20, 1, 24);
  expr e21; e21.add_var(2); add("B-21", 21, e21, 1, 25);
  expr e22; e22.add_var(3); add("B-22", 22, e22, 1, 26);
  expr e23; e23.add_var(1); add("B-23", 23, e23, 1, 27);
  m.sets[0].members = m.sets[0].own;
  return m;
}

const diagnostic* find(const lint_result& r, const std::string& code, const std::string& subject) {
  for (auto& d : r.diagnostics)
    if (d.code == code && d.subject == subject) return &d;
  return nullptr;
}
}  // namespace

TEST_CASE("B-14 is dead by union: B-18 and B-19 take all its states") {
  auto r = lint_model(paper_fragment());
  auto* d = find(r, "dead-rule", "B-14");
  REQUIRE(d);
  CHECK(d->severity == severity::warning);
  CHECK(d->pos.line == 21);
  CHECK(d->message == "B-14 never wins in SBS-3: one of B-18 and B-19 always applies and ranks above it");
  REQUIRE(d->notes.size() == 2);
  CHECK(d->notes[0].pos.line == 22);
  CHECK(d->notes[1].pos.line == 23);
  CHECK(find(r, "unsatisfiable", "B-20"));
  CHECK_FALSE(find(r, "dead-rule", "B-20"));  // unsatisfiable is not also dead
  CHECK(find(r, "unused", "never-used"));
  CHECK(find(r, "unused", "spare"));
  CHECK_FALSE(find(r, "unused", "forward"));
  // A group no state reads is used when T watches it (push-group).
  auto watched = paper_fragment();
  watched.params.push_group = "spare";
  CHECK_FALSE(find(lint_model(watched), "unused", "spare"));
  // back-robot and back-robot-leaving exclude each other: B-21 and B-22 never tie; B-21 and
  // B-23 (forward-light) do.
  CHECK_FALSE(find(r, "tie", "B-22"));
  auto* t = find(r, "tie", "B-23");
  REQUIRE(t);
  CHECK(t->severity == severity::note);
  CHECK(t->message.rfind("B-21 and B-23", 0) == 0);
}

TEST_CASE("coverage: counts and cubes of the paper fragment") {
  auto r = lint_model(paper_fragment());
  REQUIRE(r.coverage.size() == 1);
  auto& c = r.coverage[0];
  // lights: forward-light only, no no-light: 2 values; back robot/leaving: 3 combos; fr: 2.
  CHECK(c.feasible == 12);
  // uncovered: none of the four states.
  CHECK(c.uncovered == 1);
  REQUIRE(c.cubes.size() == 1);
  CHECK(c.cubes[0] == std::vector<std::string>{"not forward-robot", "not forward-light",
                                               "not back-robot", "not back-robot-leaving"});
  auto* d = find(r, "coverage-gap", "SBS-3");
  REQUIRE(d);
  CHECK(d->message.find("1 of 12 feasible states (8.3%)") != std::string::npos);
}

TEST_CASE("json and sarif shapes") {
  auto r = lint_model(paper_fragment());
  nlohmann::json ds = nlohmann::json::array(), cov = nlohmann::json::array();
  append_lint_json(r, "frag.sbs", ds, cov);
  REQUIRE(ds.size() == r.diagnostics.size());
  for (auto& d : ds)
    for (auto* k : {"file", "line", "column", "severity", "code", "message", "subject"})
      CHECK(d.contains(k));
  REQUIRE(cov.size() == 1);
  CHECK(cov[0]["set"] == "SBS-3");
  CHECK(cov[0]["feasible"] == 12);
  CHECK(cov[0]["uncovered"] == 1);
  CHECK(cov[0]["cubes"].size() == 1);
  CHECK_FALSE(cov[0].contains("truncated"));
  CHECK(count_json(static_cast<lint_bdd::count_t>(1) << 64).get<double>() == 18446744073709551616.0);

  auto log = sarif_log(r.diagnostics, "0.1.0");
  auto parsed = nlohmann::json::parse(log.dump());  // valid JSON text
  CHECK(parsed["version"] == "2.1.0");
  CHECK(parsed.contains("$schema"));
  auto& run = parsed["runs"][0];
  CHECK(run["tool"]["driver"]["name"] == "sbs");
  std::vector<std::string> ids;
  for (auto& rule : run["tool"]["driver"]["rules"]) ids.push_back(rule["id"]);
  // docs/language.md's 12 codes, never-fired (sbs lint --runs, docs/evidence.md) and the robot model's
  // speed-limit, sensor-range and proximity-range (sbs lint --model, docs/lint.md), flapping
  // and oscillation (sbs lint --runs with traces)
  CHECK(ids.size() == 18);
  CHECK(ids[12] == "never-fired");
  CHECK(ids[13] == "speed-limit");
  CHECK(ids[14] == "sensor-range");
  CHECK(ids[15] == "proximity-range");
  CHECK(ids[16] == "flapping");
  CHECK(ids.back() == "oscillation");
  CHECK(ids[8] == "dead-rule");
  REQUIRE(run["results"].size() == r.diagnostics.size());
  for (auto& res : run["results"]) {
    CHECK(res["ruleId"] == ids[res["ruleIndex"].get<std::size_t>()]);
    CHECK(res["message"]["text"].is_string());
    auto& loc = res["locations"][0]["physicalLocation"];
    CHECK(loc["artifactLocation"]["uri"] == "frag.sbs");
    CHECK(loc["region"]["startLine"].get<int>() >= 1);
    CHECK(loc["region"]["startColumn"].get<int>() >= 1);
    std::string level = res["level"];
    CHECK((level == "error" || level == "warning" || level == "note"));
  }
  CHECK(sarif_uri("rules/my file.sbs") == "rules/my%20file.sbs");
}
