// Scenario TOML and merge parts: one case per error the reader or the merger can raise, each
// message naming the place (file:line:col and the TOML key, or the part's file name).
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"
#include "sim/scenario.hpp"

using namespace sbs::sim;

namespace {

std::string scenario_error_of(const std::string& text) {
  try {
    parse_scenario(text, "bad.toml", SBS_SOURCE_DIR + "/sim/scenarios");
  } catch (const scenario_error& e) {
    return e.what();
  }
  return "(no error)";
}

const char* robot = "[[robots]]\ncount = 1\n";

}  // namespace

TEST_CASE("every error of the scenario reader names the file, the line and the key") {
  struct row {
    std::string text, message;
  };
  const std::string r = robot;
  const std::vector<row> rows{
      {"name = \n", "bad.toml:1:"},                                               // TOML syntax
      {"colour = 1\n" + r, "bad.toml:1:10: key 'colour': unknown key"},
      {r + "[arena]\ndepth_mm = 5\n", "key 'arena.depth_mm': unknown key"},
      {"time_limit_s = nan\n" + r, "key 'time_limit_s': must be a finite number"},
      {"time_limit_s = \"long\"\n" + r, "key 'time_limit_s': expected a number, found a string"},
      {"time_limit_s = 0\n" + r, "key 'time_limit_s': 0 is out of range"},
      {"[[robots]]\ncount = 1.5\n", "key 'robots[0].count': expected an integer, found a number"},
      {"[[robots]]\ncount = 0\n", "key 'robots[0].count': 0 is out of range [1, 100000]"},
      {r + "[placement]\nreplace_boxes_at_goal = 1\n", "key 'placement.replace_boxes_at_goal': expected true or false"},
      {"name = 5\n" + r, "key 'name': expected a string, found an integer"},
      {"arena = 5\n" + r, "key 'arena': expected a table, found an integer"},
      {r + "[[boxes]]\nkind = \"medium\"\n", "'medium' is not 'light' or 'heavy'"},
      {"robots = 5\n", "key 'robots': expected an array of tables ([[robots]])"},
      {"boxes = 5\n" + r, "key 'boxes': expected an array of tables ([[boxes]])"},
      {"events = 5\n" + r, "key 'events': expected an array of tables ([[events]])"},
      {"[[robots]]\ncount = 2\nname = \"a\"\n", "a group (count > 1) takes no name or position"},
      {r + "[[boxes]]\ncount = 2\nx_mm = 100\n", "a group (count > 1) takes no name or position"},
      {r + "[[events]]\naction = \"add_robot\"\n", "events[0].time_s': missing"},
      {r + "[[events]]\ntime_s = 1\n", "events[0].action': missing"},
      {r + "[[events]]\ntime_s = 1\naction = \"explode\"\n", "key 'events[0].action'"},
      {r + "[[events]]\ntime_s = 1\naction = \"remove_robot\"\n", "key 'events[0].robot': missing: which robot"},
      {r + "[[events]]\ntime_s = 1\naction = \"remove_box\"\n", "key 'events[0].box': missing: which box"},
      {"seed = -1\n" + r, "key 'seed': expected a non-negative integer"},
      {"include = \"nope.toml\"\n" + r, "key 'include': cannot open"},
      {"[[robots]]\nname = \"a\"\n[[robots]]\nname = \"a\"\n", "key 'robots[1].name': duplicate robot name 'a'"},
      {r + "[[boxes]]\nname = \"b\"\n[[boxes]]\nname = \"b\"\n", "key 'boxes[1].name': duplicate box name 'b'"},
      {"[[robots]]\nname = \"a\"\n[[events]]\ntime_s = 1\naction = \"add_robot\"\nrobot = \"a\"\n",
       "key 'events[0].robot': robot 'a' already exists"},
      {r + "[[boxes]]\nname = \"b\"\n[[events]]\ntime_s = 1\naction = \"add_box\"\nbox = \"b\"\n",
       "key 'events[0].box': box 'b' already exists"},
      {r + "[[events]]\ntime_s = 1\naction = \"remove_robot\"\nrobot = \"zz\"\n", "key 'events[0].robot': no robot 'zz' on the table at 1 s"},
      {r + "[[events]]\ntime_s = 1\naction = \"remove_box\"\nbox = \"zz\"\n", "key 'events[0].box': no box 'zz' on the table at 1 s"},
      {"[[robots]]\nx_mm = -50\ny_mm = 100\n", "bad.toml:2:8: key 'robots[0].x_mm': -50 is out of range"},
      {"[[robots]]\nx_mm = 5000\ny_mm = 100\n", "key 'robots[0].x_mm': position outside the"},
      {"time_limit_s = 0.01\n" + r, "key 'time_limit_s': shorter than one control cycle"},
      {"", "bad.toml: key 'robots': scenario has no robots"},
      {"[[boxes]]\nkind = \"light\"\n", "bad.toml: key 'robots': scenario has no robots"},
  };
  for (auto& rw : rows) {
    CAPTURE(rw.text);
    auto got = scenario_error_of(rw.text);
    CAPTURE(got);
    CHECK(got.find(rw.message) != std::string::npos);
    CHECK(got.find("bad.toml") == 0);
  }
  // A scenario without boxes is allowed (the command says so once).
  CHECK(parse_scenario(robot, "ok.toml").boxes.empty());
}

namespace {
experiment_data part(int index, int count) {
  experiment_data d;
  d.config.rules_file = "rules/yamada-saito.sbs";
  d.config.seed = 1;
  d.config.trials = 2;
  d.config.situations = {"S1"};
  d.config.transitions = false;
  d.config.shard_index = index;
  d.config.shard_count = count;
  if (count > 1) d.shards = {index};
  return d;
}
std::string merge_error(const std::vector<experiment_data>& parts, const std::vector<std::string>& names) {
  try {
    merge(parts, names);
  } catch (const experiment_error& e) {
    return e.what();
  }
  return "(no error)";
}
std::string parse_error(const std::string& text) {
  try {
    parse_json_text(text, "p.json");
  } catch (const experiment_error& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("every error of the part reader and the merger names the part") {
  auto good = nlohmann::json::parse(to_json_text(part(0, 2)));
  CHECK(parse_error(good.dump()) == "(no error)");
  CHECK(parse_error("{").find("p.json: not JSON") == 0);
  CHECK(parse_error("[1]").find("p.json: not an experiment result object") == 0);
  auto missing = good;
  missing.erase("trial_results");
  CHECK(parse_error(missing.dump()).find("p.json: missing key") == 0);
  auto wrong = good;
  wrong["seed"] = "one";
  auto w = parse_error(wrong.dump());
  CAPTURE(w);
  CHECK(w.find("p.json: ") == 0);
  CHECK(w.find("wrong type") != std::string::npos);
  auto sets = good;
  sets["set_behaviors"] = 5;
  CHECK(parse_error(sets.dump()).find("p.json: 'set_behaviors' is not an object") == 0);
  auto count = good;
  count["shard"]["count"] = 0;
  CHECK(parse_error(count.dump()).find("p.json: shard count must be at least 1") == 0);
  auto outside = good;
  outside["shard"]["held"] = {7};
  CHECK(parse_error(outside.dump()).find("p.json: shard 7 outside 0..1") == 0);

  CHECK(merge_error({}, {}) == "nothing to merge");
  auto other_seed = part(1, 2);
  other_seed.config.seed = 2;
  CHECK(merge_error({part(0, 2), other_seed}, {"a.json", "b.json"}).find("b.json: the seed differs from a.json's") == 0);
  auto other_rules = part(1, 2);
  other_rules.config.rules_file = "x.sbs";
  CHECK(merge_error({part(0, 2), other_rules}, {"a.json", "b.json"}).find("b.json: the rules file differs") == 0);
  auto other_trials = part(1, 2);
  other_trials.config.trials = 3;
  CHECK(merge_error({part(0, 2), other_trials}, {"a.json", "b.json"}).find("b.json: the trial count differs") == 0);
  auto other_time = part(1, 2);
  other_time.config.time_limit_s = 5;
  CHECK(merge_error({part(0, 2), other_time}, {"a.json", "b.json"}).find("b.json: the time limit differs") == 0);
  auto other_sit = part(1, 2);
  other_sit.config.situations = {"S2"};
  CHECK(merge_error({part(0, 2), other_sit}, {"a.json", "b.json"}).find("b.json: the situation list differs") == 0);
  auto other_behaviors = part(1, 2);
  other_behaviors.set_behaviors["S1"] = {};
  other_behaviors.set_behaviors["S9"] = {};
  CHECK(merge_error({part(0, 2), other_behaviors}, {"a.json", "b.json"}).find("b.json: the rules' behaviors differs") == 0);
  CHECK(merge_error({part(0, 2), part(0, 2)}, {"a.json", "b.json"}).find("b.json: shard 0 of 2 is given twice") == 0);
  auto whole = part(0, 1);
  auto m = merge_error({part(0, 2), whole}, {"a.json", "whole.json"});
  CAPTURE(m);
  CHECK(m.find("whole.json") != std::string::npos);
}

namespace {
// A part of a 2-trial S1 batch that holds every trial of its shards, with plausible times.
experiment_data full_part(int index, int count, const std::string& hash = "00000000000000aa") {
  auto d = part(index, count);
  d.config.rules_hash = hash;
  for (int i = 0; i < d.config.trials; ++i) {
    if (count > 1 && i % count != index) continue;
    trial_result t;
    t.situation = "S1";
    t.index = i;
    t.end_s = 10;
    t.robot_s = 10;
    t.true_s = 4;
    d.trials.push_back(t);
  }
  return d;
}
}  // namespace

TEST_CASE("merge matches parts by the rules' contents (rules_hash), not their path") {
  CHECK(rules_hash("default go-ahead\n").size() == 16);
  CHECK(rules_hash("default go-ahead\n") != rules_hash("default go-ahead \n"));
  auto moved = full_part(1, 2);
  moved.config.rules_file = "elsewhere/copy.sbs";  // the same text at another path
  CHECK(merge_error({full_part(0, 2), moved}, {"a.json", "b.json"}) == "(no error)");
  auto edited = full_part(1, 2, "00000000000000bb");  // the same path after an edit
  CHECK(merge_error({full_part(0, 2), edited}, {"a.json", "b.json"}).find("b.json: the rules' contents (rules_hash) differs from a.json's") == 0);
  auto unrecorded = full_part(1, 2, "");
  CHECK(merge_error({full_part(0, 2), unrecorded}, {"a.json", "b.json"}).find("b.json: the rules' record") == 0);
  // The hash goes through the JSON.
  CHECK(parse_json_text(to_json_text(full_part(0, 1)), "p.json").config.rules_hash == "00000000000000aa");
}

TEST_CASE("merge checks every per-trial record and names the part and the trial") {
  CHECK(merge_error({full_part(0, 1)}, {"w.json"}) == "(no error)");
  struct row {
    std::function<void(experiment_data&)> edit;
    std::string message;
  };
  const std::vector<row> rows{
      {[](auto& d) { d.trials.clear(); }, "w.json: S1 trial 0: missing"},
      {[](auto& d) { d.trials[1] = d.trials[0]; }, "w.json: S1 trial 0: given twice"},
      {[](auto& d) { d.trials[0].situation = "S9"; }, "w.json: S9 trial 0: not a run of this batch"},
      {[](auto& d) { d.trials[1].index = 7; }, "w.json: S1 trial 7: not a run of this batch"},
      {[](auto& d) { d.trials[0].success = true; d.trials[0].success_s = -1; }, "w.json: S1 trial 0: success_s -1 is not a time"},
      {[](auto& d) { d.trials[0].success = true; d.trials[0].success_s = 1e308; }, "w.json: S1 trial 0: success_s 1e+308"},
      {[](auto& d) { d.trials[0].end_s = 1e308; }, "w.json: S1 trial 0: end_s 1e+308 is not a time"},
      {[](auto& d) { d.trials[0].end_s = -3; }, "w.json: S1 trial 0: end_s -3"},
      {[](auto& d) { d.trials[0].success_s = 5; }, "w.json: S1 trial 0: success_s 5 without success"},
      {[](auto& d) { d.trials[1].true_s = 1e9; }, "w.json: S1 trial 1: true_s 1000000000 is not between 0 and robot_s (10)"},
      {[](auto& d) { d.trials[1].robot_s = std::nan(""); }, "w.json: S1 trial 1: robot_s nan"},
  };
  for (auto& r : rows) {
    auto d = full_part(0, 1);
    r.edit(d);
    auto got = merge_error({d}, {"w.json"});
    CAPTURE(r.message);
    CHECK(got.find(r.message) == 0);
  }
  // A trial of another shard in a part: shard 0 of 2 holds trial 0 only.
  auto foreign = full_part(0, 2);
  foreign.trials[0].index = 1;
  CHECK(merge_error({foreign, full_part(1, 2)}, {"a.json", "b.json"}).find("a.json: S1 trial 1: belongs to shard 1 of 2, which this part does not hold") == 0);
}
