// Small real batches on the simulator (short time limits, a few trials): the results do not
// depend on the number of threads, and shards merged equal the unsharded batch.
#include <doctest/doctest.h>

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <tuple>

#include <nlohmann/json.hpp>

#include "lang/compile.hpp"
#include "lang/csv.hpp"
#include "lang/seconds.hpp"
#include "lab/compare.hpp"
#include "lab/experiment.hpp"
#include "lab/part_records.hpp"
#include "lab/experiment_report.hpp"
#include "lab/scenario_bounds.hpp"

using namespace sbs;
using namespace sbs::sim;

namespace {

std::shared_ptr<const compiled_rules> paper_rules() {
  auto out = compile_file(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  REQUIRE(out.rules);
  return std::make_shared<const compiled_rules>(std::move(*out.rules));
}

experiment_config quick() {
  experiment_config c;
  c.rules_file = "rules/yamada-saito.sbs";
  c.seed = 11;
  c.trials = 2;
  c.situations = {"S1", "S2", "S3"};
  c.transitions = false;
  c.time_limit_s = 15;  // simulated: enough for robots to move, keeps the test at seconds
  c.scenario_dir = std::string(SBS_SOURCE_DIR) + "/sim/scenarios";
  return c;
}

// quick() on S1 alone for 2 s: a batch that only has to exist.
experiment_config quick_s1() {
  auto c = quick();
  c.situations = {"S1"};
  c.time_limit_s = 2;
  return c;
}

}  // namespace

TEST_CASE("a real batch: same JSON with 1 and 2 threads; shards merge to the whole") {
  auto rules = paper_rules();
  auto c = quick();
  auto one = run_experiment(rules, c, 1);
  auto two = run_experiment(rules, c, 2);
  REQUIRE(one.trials.size() == 6);
  const auto text = to_json_text(one);
  CHECK(to_json_text(two) == text);
  for (const auto& t : one.trials) {
    CHECK(t.robot_s > 0);
    CHECK(t.true_s <= t.robot_s + 1e-9);
    CHECK(t.end_s <= 15 + 1e-9);
    CHECK(t.seed == derive_seed(11, t.situation, t.index));
  }
  // Distinct trials of one situation start from distinct placements.
  CHECK(one.trials[0].fired != one.trials[1].fired);

  std::vector<experiment_data> parts;
  for (int k = 0; k < 4; ++k) {
    auto ck = c;
    ck.shard_index = k;
    ck.shard_count = 4;
    parts.push_back(parse_json_text(to_json_text(run_experiment(rules, ck, 2)), "part"));
  }
  auto merged = merge(parts, {});
  CHECK(to_json_text(merged) == text);
  CHECK(format_table(merged) == format_table(one));
}

TEST_CASE("the CSV: a header, one row per trial with as many fields, the physics as columns") {
  auto c = quick_s1();
  auto d = run_experiment(paper_rules(), c, 1);
  REQUIRE(!d.trials.empty());
  const std::string csv = trials_csv(d);
  std::vector<std::string> lines;
  for (std::size_t at = 0, nl; (nl = csv.find('\n', at)) != std::string::npos; at = nl + 1) lines.push_back(csv.substr(at, nl - at));
  REQUIRE(lines.size() == d.trials.size() + 1);
  CHECK(lines[0].rfind("rules_hash,situation,index,seed,world,success,success_s,end_s,robot_s,true_s,true_share,", 0) == 0);
  CHECK(lines[0].find(",physics.step_s") != std::string::npos);
  const auto fields = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  for (const auto& l : lines) CHECK(fields(l) == fields(lines[0]));
  CHECK(lines[1].rfind(d.config.rules_hash + ",S1,0," + std::to_string(d.trials[0].seed) + ",", 0) == 0);
  // compare's form: a first column, and one header for both files.
  const std::string ab = trials_csv(d, "A") + trials_csv(d, "B", false);
  CHECK(ab.rfind("file,rules_hash,", 0) == 0);
  CHECK(std::count(ab.begin(), ab.end(), '\n') == static_cast<long>(2 * d.trials.size() + 1));
  // A label or situation name with commas, quotes and a line break stays one field.
  auto hostile = d;
  for (auto& t : hostile.trials) t.situation = "S1, \"the\"\nfirst";
  const std::string h = trials_csv(hostile, "A,\"x\"");
  csv_reader r(h);
  std::vector<std::string> header, row;
  REQUIRE(r.next(header));
  for (std::size_t k = 0; k < hostile.trials.size(); ++k) {
    REQUIRE(r.next(row));
    CHECK(row.size() == header.size());
    CHECK(row[0] == "A,\"x\"");
    CHECK(row[2] == "S1, \"the\"\nfirst");
  }
  CHECK_FALSE(r.next(row));
}

TEST_CASE("times in the CSV and the JSON are the decimals of their cycles") {
  auto c = quick_s1();
  auto d = run_experiment(paper_rules(), c, 1);
  REQUIRE(!d.trials.empty());
  // Times summed from cycles in floating point, as a run adds them up.
  double drift = 0;
  for (int i = 0; i < 597; ++i) drift += 0.1;
  REQUIRE(drift != 59.7);
  d.trials[0].end_s = d.trials[0].robot_s = d.trials[0].true_s = drift;
  d.trials[0].success = true;
  d.trials[0].success_s = drift;
  const std::string csv = trials_csv(d);
  csv_reader r(csv);
  std::vector<std::string> header, row;
  REQUIRE(r.next(header));
  REQUIRE(r.next(row));
  for (const char* col : {"success_s", "end_s", "robot_s", "true_s"}) {
    CAPTURE(col);
    const auto at = std::find(header.begin(), header.end(), col) - header.begin();
    REQUIRE(at < static_cast<long>(header.size()));
    CHECK(row[static_cast<std::size_t>(at)] == "59.7");
  }
  const std::string json = to_json_text(d);
  CHECK(json.find("59.7000") == std::string::npos);
  CHECK(json.find("\"end_s\": 59.7,") != std::string::npos);
  CHECK(json.find("\"success_s\": 59.7,") != std::string::npos);
  // The runs' own times are exact already: every trial's, as written, reads back equal.
  auto fresh = run_experiment(paper_rules(), c, 1);
  for (const auto& t : fresh.trials) CHECK(exact_seconds(t.end_s) == t.end_s);
}

TEST_CASE("a batch records the physics in effect; --physics sets it; parts of other physics do not merge") {
  auto rules = paper_rules();
  auto c = quick_s1();
  auto shipped = run_experiment(rules, c, 1);
  auto j = nlohmann::json::parse(to_json_text(shipped));
  REQUIRE(j.contains("physics"));
  CHECK(j["physics"]["step_s"] == physics_params{}.step_s);
  CHECK(j["physics"]["heavy_box_mass_g"] == physics_params{}.heavy_box_mass_g);
  CHECK(j["physics"]["proximity_reading"].size() == physics_params{}.robot.proximity_curve.reading.size());

  auto fine = c;
  fine.physics_overrides = {{"step_s", "0.005"}, {"box_friction", "0.5"}};
  auto f = run_experiment(rules, fine, 1);
  auto jf = nlohmann::json::parse(to_json_text(f));
  CHECK(jf["physics"]["step_s"] == 0.005);
  CHECK(jf["physics"]["box_friction"] == 0.5);
  // sbs compare pairs worlds of one physics only, and records it.
  std::string cmp_why;
  try {
    compare_batches(shipped, f);
  } catch (const experiment_error& e) {
    cmp_why = e.what();
  }
  CHECK(cmp_why.find("the physics (key 'box_friction': 0.6 vs 0.5) differ") != std::string::npos);
  CHECK(nlohmann::json::parse(comparison_json(compare_batches(shipped, shipped)))["physics"]["step_s"] == physics_params{}.step_s);
  // The JSON round-trips the record.
  CHECK(parse_json_text(to_json_text(f), "f").physics == parse_json_text(to_json_text(f), "g").physics);

  // Two shards of one batch, one of them at another step: merge refuses, naming the key.
  auto a = c, b = fine;
  a.shard_index = 0, a.shard_count = 2;
  b.shard_index = 1, b.shard_count = 2;
  b.physics_overrides = {{"step_s", "0.005"}};
  std::vector<experiment_data> parts{parse_json_text(to_json_text(run_experiment(rules, a, 1)), "a.json"),
                                     parse_json_text(to_json_text(run_experiment(rules, b, 1)), "b.json")};
  std::string why;
  try {
    merge(parts, {"a.json", "b.json"});
  } catch (const experiment_error& e) {
    why = e.what();
  }
  CHECK(why.find(fmt::format("b.json: its physics differ from a.json's (key 'step_s': {} vs 0.005)",
                             physics_params{}.step_s)) == 0);
  // The same physics merges.
  b.physics_overrides.clear();
  parts[1] = parse_json_text(to_json_text(run_experiment(rules, b, 1)), "b.json");
  CHECK_NOTHROW(merge(parts, {"a.json", "b.json"}));
}

namespace {
/// The shipped change scenario from -> to, shortened: the change at 2 s and 20 s in all,
/// enough to see who is on the table.
transition_result short_change(const std::string& from, const std::string& to) {
  auto scen = load_scenario(transition_scenario_path(std::string(SBS_SOURCE_DIR) + "/sim/scenarios", from, to));
  for (auto& e : scen.events) e.time_s = 2;
  scen.time_limit_s = 20;
  return run_transition(*paper_rules(), scen, from, to, 5);
}
}  // namespace

TEST_CASE("a change run reports every robot present after the change") {
  // S2 -> S3 (not S1 -> S3: with seed 5 no robot of that one sees S3 within the 18 s, and
  // this case asserts that some robot does).
  auto t = short_change("S2", "S3");
  CHECK(t.change_s == 2);
  CHECK(t.scenario == "s2-to-s3");
  CHECK(t.robot_seconds.size() == 4);  // the four robots of S3
  // Each robot's delay is -1 (never in S3) or within the 18 s after the change; at least one
  // robot recognized S3 (a run where none does fails here), and `recognized` means all did,
  // with `seconds` the slowest one's delay.
  int recognizers = 0;
  double slowest = 0;
  bool all = true;
  for (const auto& [name, s] : t.robot_seconds) {
    CAPTURE(name);
    CHECK((s == -1 || (s >= 0 && s <= 18 + 1e-9)));
    if (s >= 0) ++recognizers, slowest = std::max(slowest, s);
    else all = false;
  }
  CHECK(recognizers >= 1);
  CHECK(t.recognized == all);
  if (all) CHECK(t.seconds == doctest::Approx(slowest));
  else CHECK(t.seconds == -1);
}

TEST_CASE("a change run does not wait for robots the change removed") {
  auto t = short_change("S3", "S1");
  // r2..r4 ran their last cycle at the change itself (the events fire in the step after it).
  CHECK(t.robot_seconds.size() == 1);
  CHECK(t.robot_seconds.count("r1") == 1);
}

TEST_CASE("a batch run with --time reads back although its change runs took longer") {
  // The change runs keep their scenarios' limits, so their delays may pass --time.
  auto c = quick_s1();
  c.transitions = true;
  const auto d = run_experiment(paper_rules(), c, 2);
  const bool longer = std::any_of(d.transitions.begin(), d.transitions.end(),
                                  [&](const transition_result& t) { return t.recognized && t.seconds > c.time_limit_s; });
  REQUIRE(longer);
  const auto back = parse_json_text(to_json_text(d), "a.json");
  CHECK_NOTHROW(check_part_records(back, "a.json"));  // as sbs compare and sbs merge check a file
  CHECK(to_json_text(merge({back}, {})) == to_json_text(d));
}

TEST_CASE("every trial's record counts its line events; a line that holds is one event a trial") {
  // The paper's S3: every trial record and situation has the counts, as numbers.
  auto c = quick();
  c.situations = {"S3"};
  auto d = run_experiment(paper_rules(), c, 1);
  auto j = nlohmann::json::parse(to_json_text(d));
  CHECK(j["lines_counted"] == true);
  REQUIRE(j["trial_results"].size() == 2);
  for (const auto& t : j["trial_results"])
    for (auto key : {"line_events", "line_side_push", "line_s"}) CHECK_MESSAGE(t[key].is_number(), key);
  for (auto key : {"line_events", "trials_with_line", "line_side_push", "line_s"})
    CHECK_MESSAGE(j["situations"][0][key].is_number(), key);
  CHECK(format_table(d).find("S3: ") != std::string::npos);

  // A fixed line of robots that stand still (tests/scenarios/line-fixed.toml as every S1 trial):
  // one event each, held from the first boundary to the end, no side-push in these rules.
  const auto dir = sbs_test::make_scratch_dir("experiment_lines");
  std::ofstream(dir / "s1.toml") << "include = \"" << SBS_SOURCE_DIR << "/tests/scenarios/line-fixed.toml\"\n";
  auto still = compile_file(std::string(SBS_SOURCE_DIR) + "/tests/rules/stand-still.sbs");
  REQUIRE(still.rules);
  c.situations = {"S1"};
  c.time_limit_s = 3;
  c.scenario_dir = dir.string();
  auto fixed = run_experiment(std::make_shared<const compiled_rules>(std::move(*still.rules)), c, 2);
  REQUIRE(fixed.trials.size() == 2);
  for (const auto& t : fixed.trials) {
    CHECK(t.line_events == 1);
    CHECK(t.line_side_push == 0);
    CHECK(t.line_s == doctest::Approx(2.9));
  }
  const auto sums = summarize(fixed);
  REQUIRE(sums.size() == 1);
  CHECK(sums[0].line_events == 2);
  CHECK(sums[0].trials_with_line == 2);
  CHECK(format_table(fixed).find("S1: 2 line events in 2 of 2 trials, 0 followed by a side-push") != std::string::npos);
}

TEST_CASE("a change's box is the one within the robot model's sensing reach (Khepera 50 mm, e-puck 35)") {
  // A robot that stands still facing a light box 42 mm from its body, between the two reaches.
  auto still = compile_file(std::string(SBS_SOURCE_DIR) + "/tests/rules/stand-still.sbs");
  REQUIRE(still.rules);
  const std::string dir = std::string(SBS_SOURCE_DIR) + "/sim/scenarios";
  for (const auto& [model, radius, box] : {std::tuple{"khepera", 27.5, 1}, std::tuple{"e-puck", 35.0, 0}}) {
    CAPTURE(model);
    const double face = 500 - 35;  // the 70 mm box's west face
    const auto scen = parse_scenario(fmt::format("[[boxes]]\nkind = \"light\"\nx_mm = 500\ny_mm = 450\nangle_deg = 0\n"
                                                 "[[robots]]\nname = \"r\"\nmodel = \"{}\"\nx_mm = {}\ny_mm = 450\n"
                                                 "heading_deg = 0\n",
                                                 model, face - 42 - radius),
                                     dir + "/box-reach.toml", dir);
    const auto t = run_trial(*still.rules, scen, "S1", 0, 1, 1, {}, false, true);
    REQUIRE(t.changes.count("r") == 1);
    REQUIRE(!t.changes.at("r").empty());
    CHECK(t.changes.at("r").front().box == box);
  }
}

TEST_CASE("the header names the time limit used and the JSON records it; S4's 0% says it is the design") {
  const std::string dir = std::string(SBS_SOURCE_DIR) + "/sim/scenarios";
  const double limit = load_task_scenario(dir, {}, "S4").time_limit_s;  // the file's, not a copy here
  auto c = quick();
  c.situations = {"S4"};
  c.trials = 1;
  c.time_limit_s = 0;  // the scenario's
  auto d = run_experiment(paper_rules(), c, 2);
  const auto table = format_table(d);
  CHECK(table.find(fmt::format("time limit {} s (the scenario's)", seconds_text(limit))) != std::string::npos);
  CHECK(table.find("S4: cannot succeed by design (1 robot, heavy box): 1 robot pushes at most ") != std::string::npos);
  const auto j = nlohmann::json::parse(to_json_text(d));
  CHECK(j["time_limit_s"] == limit);
  CHECK(j["time_limit_source"] == "scenario");
  CHECK(j["time_limits_s"]["S4"] == limit);
  CHECK(j["notes"]["S4"].get<std::string>().starts_with("cannot succeed by design"));
  // Read back (sbs merge, compare): the same table; the batch still ran with the scenario's limit.
  const auto back = parse_json_text(to_json_text(d), "s4.json");
  CHECK(back.config.time_limit_s == 0);
  CHECK(format_table(back) == table);
  const auto cmp = format_comparison(compare_batches(back, back));
  CHECK(cmp.find(fmt::format("time limit {} s (the scenario's)", seconds_text(limit))) != std::string::npos);
  CHECK(cmp.find("S4: cannot succeed by design") != std::string::npos);
  // --time is named as such; S1..S3 carry no note.
  auto flag = quick();
  flag.trials = 1;
  const auto timed = run_experiment(paper_rules(), flag, 2);
  CHECK(format_table(timed).find("time limit 15 s (--time)") != std::string::npos);
  CHECK(timed.notes.empty());
  CHECK(nlohmann::json::parse(to_json_text(timed))["time_limit_source"] == "--time");
}

TEST_CASE("what a scenario's physics rule out comes from its forces, not its name") {
  const std::string dir = std::string(SBS_SOURCE_DIR) + "/sim/scenarios";
  const auto s4 = cannot_succeed_note(load_task_scenario(dir, {}, "S4"));
  REQUIRE(s4);
  // 0.5 x 70 g x 9.81 = 0.34 N of grip against 0.4 x 100 g x 9.81 = 0.39 N of table friction.
  CHECK(*s4 == "cannot succeed by design (1 robot, heavy box): 1 robot pushes at most 0.34 N, the heavy box needs 0.39 N to slide");
  CHECK_FALSE(cannot_succeed_note(load_task_scenario(dir, {}, "S3")));  // four robots: 1.37 N
  CHECK_FALSE(cannot_succeed_note(load_task_scenario(dir, {}, "S1")));
  CHECK_FALSE(cannot_succeed_note(load_task_scenario(dir, {{"heavy_box_mass_g", "50"}}, "S4")));  // a lighter box moves
  const auto heavy_light = cannot_succeed_note(load_task_scenario(dir, {{"light_box_mass_g", "200"}}, "S1"));
  REQUIRE(heavy_light);
  CHECK(heavy_light->find("(1 robot, light box)") != std::string::npos);
  CHECK(cannot_succeed_note(load_task_scenario(dir, {{"tyre_friction", "0.1"}}, "S3")));  // slipping tyres: 4 x 0.07 N
}
