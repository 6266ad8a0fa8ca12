// Runtime coverage: the counts of `sbs experiment` equal a count made from the `sbs run
// --trace` CSV of the same trial; shards merge to the unsharded counts; `sbs lint --runs`
// ranks the gaps by those cycles and notes behaviors that never won, in text, JSON and SARIF.
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lang/behavior_runs.hpp"
#include "lang/compile.hpp"
#include "lang/csv.hpp"
#include "lang/lint.hpp"
#include "lang/lint_runs.hpp"
#include "lang/reference.hpp"
#include "lang/run_coverage.hpp"
#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"

using namespace sbs;
using namespace sbs::sim;

namespace {

std::string src(const std::string& rel) { return std::string(SBS_SOURCE_DIR) + "/" + rel; }

int sbs_cli(const std::string& args, const std::string& out) {
  std::string cmd = std::string(SBS_BINARY_DIR) + "/sbs " + args + " >" + out + " 2>" + out + ".err";
  return std::system(cmd.c_str());
}

std::shared_ptr<const compiled_rules> paper() {
  auto out = compile_file(src("rules/yamada-saito.sbs"));
  REQUIRE(out.rules);
  return std::make_shared<const compiled_rules>(std::move(*out.rules));
}

experiment_config one_trial(const std::string& situation) {
  experiment_config c;
  c.rules_file = "rules/yamada-saito.sbs";
  c.seed = 17;
  c.trials = 1;
  c.situations = {situation};
  c.transitions = false;
  c.time_limit_s = 60;
  c.scenario_dir = src("sim/scenarios");
  return c;
}

struct trace_count {
  std::map<std::pair<std::string, std::vector<std::string>>, long> cells;  // (set, true states)
  std::map<std::pair<std::string, std::vector<std::string>>, int> winner;  // reference_decide
  long rows = 0;
};

// The test's own count from the CSV: the set from the situation column, the true states from
// the state columns, the winner from the reference interpreter (not the compiled tables).
trace_count count_trace(const std::string& csv, const compiled_rules& r) {
  trace_count t;
  csv_reader in(csv);
  std::vector<std::string> header, cells;
  in.next(header);
  while (in.next(cells)) {
    cells.resize(header.size());
    std::string situation;
    std::vector<std::string> on;
    state_vector s = 0;
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c] == "situation") situation = cells[c];
      int i = r.model.find_state(header[c]);
      if (i >= 0 && cells[c] == "1") s |= state_vector{1} << i;
    }
    for (std::size_t i = 0; i < r.model.states.size(); ++i)
      if ((s >> i) & 1u) on.push_back(r.model.states[i].name);
    const int sit = r.model.find_situation(situation);
    REQUIRE(sit >= 0);
    const int set = r.model.situations[static_cast<std::size_t>(sit)].set;
    const auto key = std::make_pair(r.model.sets[static_cast<std::size_t>(set)].name, on);
    ++t.cells[key];
    t.winner[key] = reference_decide(r.model, set, s);
    ++t.rows;
  }
  return t;
}

}  // namespace

TEST_CASE("coverage of a trial equals the count made from sbs run --trace of that trial") {
  auto rules = paper();
  for (const std::string situation : {"S1", "S2", "S3"}) {
    CAPTURE(situation);
    auto d = run_experiment(rules, one_trial(situation), 1);
    REQUIRE(d.trials.size() == 1);
    const auto& t = d.trials[0];
    const std::string csv = std::string(SBS_BINARY_DIR) + "/evidence_trace_" + situation + ".csv";
    std::string scen = src("sim/scenarios/" + std::string(1, char(std::tolower(situation[0]))) +
                           situation.substr(1) + ".toml");
    // Exit 0 when the boxes reached the goal, 1 when the time ran out (docs/commands.md): both a run.
    const int status = sbs_cli("run " + src("rules/yamada-saito.sbs") + " --scenario " + scen +
                                   " --seed " + std::to_string(t.seed) + " --time 60 --trace " + csv,
                               csv + ".out");
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == (t.success ? 0 : 1));
    auto count = count_trace(sbs_test::read_file(csv), *rules);
    REQUIRE(count.rows > 100);
    // Every robot-cycle of the trace is in the coverage, in its set and state, and nothing else.
    long total = 0;
    std::size_t cells = 0;
    for (const auto& [set, states] : d.coverage.sets)
      for (const auto& [names, cell] : states) {
        auto key = std::make_pair(set, names);
        INFO(set, " ", names.size(), " true states");
        REQUIRE(count.cells.count(key));
        CHECK(cell.cycles == count.cells.at(key));
        const int w = count.winner.at(key);
        CHECK(cell.winner == (w < 0 ? std::string() : rules->model.behaviors[static_cast<std::size_t>(w)].id));
        total += cell.cycles;
        ++cells;
      }
    CHECK(cells == count.cells.size());
    CHECK(total == count.rows);
    // The robot-time the batch reports is the same run's: cycles x 0.1 s.
    CHECK(static_cast<double>(total) * 0.1 == doctest::Approx(t.robot_s));
    // The library's own trace reader (used by sbs lint --runs TRACE.csv) agrees too.
    auto from_trace = coverage_from_trace(sbs_test::read_file(csv), *rules, csv);
    CHECK(from_trace.sets == d.coverage.sets);
  }
}

TEST_CASE("coverage: JSON round trip, shards merged equal the whole, --no-coverage leaves it out") {
  auto rules = paper();
  auto c = one_trial("S2");
  c.trials = 3;
  auto whole = run_experiment(rules, c, 2);
  REQUIRE(!whole.coverage.empty());
  std::vector<experiment_data> parts;
  for (int k = 0; k < 2; ++k) {
    auto ck = c;
    ck.shard_index = k;
    ck.shard_count = 2;
    parts.push_back(parse_json_text(to_json_text(run_experiment(rules, ck, 1)), "part"));
  }
  auto merged = merge(parts, {"p0", "p1"});
  CHECK(merged.coverage == whole.coverage);
  CHECK(to_json_text(merged) == to_json_text(whole));
  auto j = nlohmann::json::parse(to_json_text(whole));
  REQUIRE(j.contains("coverage"));
  long sum = 0;
  for (const auto& s : j["coverage"]) {
    long states = 0, behaviors = 0, defaults = 0;
    for (const auto& st : s["states"]) {
      states += st["cycles"].get<long>();
      if (st["winner"].is_null()) defaults += st["cycles"].get<long>();
    }
    for (const auto& b : s["behaviors"]) behaviors += b["cycles"].get<long>();
    CHECK(states == s["cycles"].get<long>());
    CHECK(behaviors + defaults == states);  // every cycle won by a member or by the default
    sum += states;
  }
  double robot_s = 0;
  for (const auto& t : whole.trials) robot_s += t.robot_s;
  CHECK(double(sum) * 0.1 == doctest::Approx(robot_s));
  c.coverage = false;
  auto off = run_experiment(rules, c, 2);
  CHECK(off.coverage.empty());
  CHECK(!nlohmann::json::parse(to_json_text(off)).contains("coverage"));
  // Coverage changes no result: the trials are the same with it off.
  for (std::size_t i = 0; i < off.trials.size(); ++i) {
    CHECK(off.trials[i].end_s == whole.trials[i].end_s);
    CHECK(off.trials[i].fired == whole.trials[i].fired);
  }
  parts[1].config.coverage = false;
  CHECK_THROWS_AS(merge(parts, {"p0", "p1"}), experiment_error);
}

TEST_CASE("sbs lint --runs ranks the gaps by robot-cycles and notes behaviors that never won") {
  auto rules = paper();
  // An S2 trial of 60 s that visits sets some of whose members never win there: the first
  // such seed from 17 (the physics decides which; the search is deterministic).
  auto never_won = [&](const experiment_data& x) {
    for (const auto& b : rules->model.behaviors) {
      long visited = 0, won = 0;
      for (const auto& s : rules->model.sets) {
        bool member = false;
        for (int m : s.members) member |= rules->model.behaviors[static_cast<std::size_t>(m)].id == b.id;
        if (!member || x.coverage.set_cycles(s.name) == 0) continue;
        ++visited;
        won += x.coverage.behavior_cycles(s.name, b.id);
      }
      if (visited && !won) return true;
    }
    return false;
  };
  auto config = one_trial("S2");
  auto d = run_experiment(rules, config, 1);
  while (!never_won(d) && config.seed < 40) {
    ++config.seed;
    d = run_experiment(rules, config, 1);
  }
  auto text = sbs_test::read_file(src("rules/yamada-saito.sbs"));
  auto r = lint_source(text, "rules/yamada-saito.sbs");
  auto times = rank_by_runs(r, *rules, d.coverage);
  REQUIRE(times.size() == r.coverage.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    const auto& g = times[i];
    CHECK(g.set == r.coverage[i].set);
    if (i > 0) CHECK(times[i - 1].cycles >= g.cycles);  // gaps by time spent
    long uncovered = 0;
    auto it = d.coverage.sets.find(g.set);
    if (it != d.coverage.sets.end())
      for (const auto& [names, cell] : it->second)
        if (cell.winner.empty()) uncovered += cell.cycles;
    CHECK(g.cycles == uncovered);
    CHECK(g.set_cycles == d.coverage.set_cycles(g.set));
    long cubes = g.other_cycles;
    for (std::size_t k = 0; k < g.cube_cycles.size(); ++k) {
      cubes += g.cube_cycles[k];
      if (k > 0) CHECK(g.cube_cycles[k - 1] >= g.cube_cycles[k]);  // cubes by time spent
    }
    CHECK(cubes == g.cycles);
  }
  // The trial spends time where no behavior applies (the default go-ahead), so the costliest
  // gap has cycles and its finding says how many.
  REQUIRE(times[0].cycles > 0);
  bool message = false;
  for (const auto& diag : r.diagnostics)
    if (diag.code == "coverage-gap" && diag.subject == times[0].set)
      message = diag.message.find(std::to_string(times[0].cycles) + " robot-cycles") != std::string::npos &&
                !diag.notes.empty();
  CHECK(message);
  // never-fired: exactly the members of visited sets that won no cycle in any of them.
  std::set<std::string> expected, got;
  for (const auto& b : rules->model.behaviors) {
    long visited = 0, won = 0;
    for (const auto& s : rules->model.sets) {
      bool member = false;
      for (int m : s.members) member |= rules->model.behaviors[static_cast<std::size_t>(m)].id == b.id;
      if (!member || d.coverage.set_cycles(s.name) == 0) continue;
      ++visited;
      won += d.coverage.behavior_cycles(s.name, b.id);
    }
    if (visited && !won) expected.insert(b.id);
  }
  for (const auto& diag : r.diagnostics)
    if (diag.code == "never-fired") {
      got.insert(diag.subject);
      CHECK(diag.pos.line == rules->model.behaviors[static_cast<std::size_t>(rules->model.find_behavior(diag.subject))].pos.line);
    }
  CHECK(got == expected);
  CHECK(!expected.empty());

  // The command: text, JSON and SARIF, from the experiment JSON and from a trace.
  const std::string results = std::string(SBS_BINARY_DIR) + "/evidence_runs.json";
  {
    std::ofstream out(results, std::ios::binary);
    out << to_json_text(d);
  }
  const std::string out = std::string(SBS_BINARY_DIR) + "/evidence_lint";
  const std::string file = src("rules/yamada-saito.sbs");
  CHECK(sbs_cli("lint " + file + " --runs " + results + " --format json", out + ".json") == 0);
  auto j = nlohmann::json::parse(sbs_test::read_file(out + ".json"));
  REQUIRE(!j["coverage"].empty());
  CHECK(j["coverage"][0]["set"] == times[0].set);
  CHECK(j["coverage"][0]["cycles"] == times[0].cycles);
  CHECK(j["coverage"][0]["share"].get<double>() == doctest::Approx(times[0].share()));
  CHECK(j["coverage"][0]["cube_cycles"].size() == j["coverage"][0]["cubes"].size());
  std::set<std::string> json_never;
  for (const auto& diag : j["diagnostics"])
    if (diag["code"] == "never-fired") json_never.insert(diag["subject"].get<std::string>());
  CHECK(json_never == expected);
  CHECK(sbs_cli("lint " + file + " --runs " + results + " --format sarif", out + ".sarif") == 0);
  auto sarif = nlohmann::json::parse(sbs_test::read_file(out + ".sarif"));
  std::set<std::string> sarif_never;
  for (const auto& res : sarif["runs"][0]["results"])
    if (res["ruleId"] == "never-fired") {
      sarif_never.insert(res["properties"]["subject"].get<std::string>());
      CHECK(res.contains("ruleIndex"));
    }
  CHECK(sarif_never == expected);
  CHECK(sbs_cli("lint " + file + " --runs " + results, out + ".txt") == 0);
  auto txt = sbs_test::read_file(out + ".txt.err");
  CHECK(txt.find("[never-fired]") != std::string::npos);
  CHECK(txt.find(std::to_string(times[0].cycles) + " robot-cycles there") != std::string::npos);
  // Bad --runs files: a clear message and exit 2.
  const std::string bad = std::string(SBS_BINARY_DIR) + "/evidence_bad_trace.csv";
  {
    // A column for every state of the file (a trace of other rules is refused at line 1),
    // and a value that is not 0 or 1 on line 2.
    auto compiled = sbs::compile_file(file);
    REQUIRE(compiled.rules);
    std::string header = "time,robot,situation", row = "1,r1,S1";
    for (const auto& st : compiled.rules->model.states) header += "," + st.name, row += st.name == "forward-object" ? ",7" : ",0";
    std::ofstream o(bad, std::ios::binary);
    o << header << "\n" << row << "\n";
  }
  CHECK(WEXITSTATUS(sbs_cli("lint " + file + " --runs " + bad, out + ".bad")) == 2);
  CHECK(sbs_test::read_file(out + ".bad.err").find("evidence_bad_trace.csv:2:") != std::string::npos);
}

TEST_CASE("sbs explain --runs: per behavior, the robot-cycles its IF part held, won and lost, and to whom") {
  auto rules = paper();
  const auto& m = rules->model;
  auto vec = [&](std::vector<std::string> names) {
    state_vector s = 0;
    for (const auto& n : names) s |= state_vector{1} << m.find_state(n);
    return s;
  };
  auto id = [&](int b) { return b < 0 ? std::string() : m.behaviors[static_cast<std::size_t>(b)].id; };
  const int sbs3 = m.find_set("SBS-3"), sbs1 = m.find_set("SBS-1");
  // A robot behind another at the lit face: B-4, B-14 and B-19 all hold; the conflict rule
  // gives B-4 (2 propositions like B-19, a smaller number). No behavior holds in the second.
  const std::vector<std::string> behind = {"forward-object", "forward-light", "forward-robot"};
  const std::vector<std::string> none = {"forward-object", "left-object"};
  run_coverage c;
  c.sets["SBS-3"][behind] = {40, id(rules->tables[static_cast<std::size_t>(sbs3)].decide(vec(behind)))};
  c.sets["SBS-3"][none] = {5, id(rules->tables[static_cast<std::size_t>(sbs3)].decide(vec(none)))};
  c.sets["SBS-1"][behind] = {7, id(rules->tables[static_cast<std::size_t>(sbs1)].decide(vec(behind)))};
  REQUIRE(c.sets["SBS-3"][behind].winner == "B-4");
  auto r = behaviors_in_runs(*rules, sbs3, c);
  CHECK(r.set_cycles == 45);
  CHECK(r.all_cycles == 52);
  CHECK(r.default_cycles == 5);
  REQUIRE(r.members.size() == m.sets[static_cast<std::size_t>(sbs3)].members.size());
  std::map<std::string, behavior_in_runs> by_id;
  for (const auto& row : r.members) by_id[id(row.behavior)] = row;
  CHECK(by_id["B-4"].held == 40);
  CHECK(by_id["B-4"].won == 40);
  CHECK(by_id["B-4"].held_any_set == 47);
  CHECK(by_id["B-19"].held == 40);
  CHECK(by_id["B-19"].won == 0);
  CHECK(by_id["B-19"].held_any_set == 47);  // SBS-1 lacks B-19, yet its IF part held there
  CHECK(by_id["B-19"].beaten_by == std::map<std::string, long>{{"B-4", 40}});
  CHECK(by_id["B-14"].beaten_by == std::map<std::string, long>{{"B-4", 40}});
  CHECK(by_id["B-10"].held_any_set == 0);
  // Every cycle a member held is won by it or counted against its winner.
  for (const auto& row : r.members) {
    long lost = 0;
    for (const auto& [w, n] : row.beaten_by) lost += n;
    CHECK(row.won + lost == row.held);
  }
  // The command on an experiment's results: the same counts as the library's, in JSON and text.
  auto config = one_trial("S3");
  config.rules_hash = sbs::sim::rules_hash(sbs_test::read_file(src("rules/yamada-saito.sbs")));
  auto d = run_experiment(rules, config, 1);
  const std::string results = std::string(SBS_BINARY_DIR) + "/evidence_explain_runs.json";
  {
    std::ofstream out(results, std::ios::binary);
    out << to_json_text(d);
  }
  const std::string out = std::string(SBS_BINARY_DIR) + "/evidence_explain";
  const std::string file = src("rules/yamada-saito.sbs");
  REQUIRE(sbs_cli("explain " + file + " --set SBS-3 --runs " + results + " --format json", out + ".json") == 0);
  auto j = nlohmann::json::parse(sbs_test::read_file(out + ".json"));
  auto lib = behaviors_in_runs(*rules, sbs3, d.coverage);
  CHECK(j["set_cycles"] == lib.set_cycles);
  CHECK(lib.set_cycles > 0);
  REQUIRE(j["behaviors"].size() == lib.members.size());
  for (std::size_t k = 0; k < lib.members.size(); ++k) {
    CHECK(j["behaviors"][k]["id"] == id(lib.members[k].behavior));
    CHECK(j["behaviors"][k]["held"] == lib.members[k].held);
    CHECK(j["behaviors"][k]["won"] == lib.members[k].won);
  }
  REQUIRE(sbs_cli("explain " + file + " --set SBS-3 --runs " + results, out + ".txt") == 0);
  CHECK(sbs_test::read_file(out + ".txt").find("B-19") != std::string::npos);
  // Runs of another file are refused, as lint --runs refuses them.
  const std::string other = src("rules/steady-push.sbs");
  CHECK(WEXITSTATUS(sbs_cli("explain " + other + " --set SBS-1 --runs " + results, out + ".other")) == 2);
  CHECK(sbs_test::read_file(out + ".other.err").find("is a run of other rules") != std::string::npos);
  // Without a hash (an old results file), a state the file lacks is named.
  d.config.rules_hash.clear();
  {
    std::ofstream o(results, std::ios::binary);
    o << to_json_text(d);
  }
  CHECK(WEXITSTATUS(sbs_cli("explain " + other + " --set SBS-1 --runs " + results, out + ".other")) == 2);
  const std::string lacks = sbs_test::read_file(out + ".other.err");
  CHECK(lacks.find("the runs have a state `") != std::string::npos);
  CHECK(lacks.find("` that " + other + " does not declare") != std::string::npos);
}

TEST_CASE("sbs compare of a file with itself: the same worlds, no difference, p = 1") {
  const std::string out = std::string(SBS_BINARY_DIR) + "/evidence_compare";
  const std::string file = src("rules/yamada-saito.sbs");
  REQUIRE(sbs_cli("compare " + file + " " + file + " --situation S1 --trials 3 --time 30 --seed 4 --jobs 2 --json " +
                      out + ".json", out + ".txt") == 0);
  auto j = nlohmann::json::parse(sbs_test::read_file(out + ".json"));
  REQUIRE(j["situations"].size() == 1);
  const auto& s = j["situations"][0];
  CHECK(s["trials"] == 3);
  CHECK(s["a"]["successes"] == s["b"]["successes"]);
  CHECK(s["a_only"] == 0);
  CHECK(s["b_only"] == 0);
  CHECK(s["difference"] == 0.0);
  CHECK(s["p_value"] == 1.0);
  CHECK(s["verdict"] == "no difference found at 3 trials");
  CHECK(sbs_test::read_file(out + ".txt").find("no difference found at 3 trials") != std::string::npos);
  // Without --json it prints the table only and still exits 0.
  CHECK(sbs_cli("compare " + file + " " + file + " --situation S1 --trials 1 --time 10", out + "2.txt") == 0);
  // Wrong usage: exit 2.
  CHECK(WEXITSTATUS(sbs_cli("compare " + file + " " + file + " --shard 3/2", out + "3.txt")) == 2);
}
