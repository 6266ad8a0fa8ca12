// The batch's bookkeeping on synthetic trial results: Wilson intervals, medians, seeds that
// depend on (base, name, index) only, shard partitions, the thread pool, JSON round trips,
// and merge == unsharded.
#include <doctest/doctest.h>

#include <algorithm>
#include <sstream>

#include <atomic>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"

using namespace sbs::sim;

namespace {

experiment_config small_config() {
  experiment_config c;
  c.rules_file = "rules/x.sbs";
  c.seed = 7;
  c.trials = 5;
  return c;
}

// A synthetic batch: trial i of situation s succeeds unless (i + s) % 3 == 0.
experiment_data synthetic(const experiment_config& c) {
  experiment_data d;
  d.config = c;
  d.set_behaviors["S1"] = {{"B-1", 10}, {"B-2", 11}, {"B-3", 12}};
  d.set_behaviors["S2"] = {{"B-1", 10}, {"B-6", 20}};
  if (c.shard_count > 1) d.shards = {c.shard_index};
  for (const auto& t : shard_tasks(c)) {
    if (t.is_transition) {
      transition_result r;
      r.from = t.from;
      r.to = t.to;
      r.scenario = t.situation;
      r.seed = derive_seed(c.seed, t.situation, 0);
      r.change_s = 120;
      r.recognized = t.global % 5 != 0;
      r.seconds = r.recognized ? 1.5 * double(t.global) : -1;
      r.robot_seconds["r1"] = r.recognized ? r.seconds : -1;
      d.transitions.push_back(r);
    } else {
      trial_result r;
      r.situation = t.situation;
      r.index = t.index;
      r.seed = derive_seed(c.seed, t.situation, t.index);
      r.success = (t.index + t.situation[1]) % 3 != 0;
      r.success_s = r.success ? 10.0 + t.index * 3.25 : -1;
      r.end_s = r.success ? r.success_s : 600;
      r.robot_s = r.end_s;
      r.true_s = r.end_s * 0.75;
      r.fired["B-1"] = 100 + t.index;
      if (t.index % 2) r.fired["B-2"] = 3;
      r.line_events = t.index % 3;
      r.line_side_push = t.index % 3 == 2;
      r.line_s = 2.5 * r.line_events;
      d.trials.push_back(r);
    }
  }
  return d;
}

}  // namespace

TEST_CASE("Wilson interval matches published values") {
  // 24/30: Wilson 95% = [0.627, 0.905] (e.g. Newcombe 1998 method 3).
  auto [lo, hi] = wilson_interval(24, 30);
  CHECK(lo == doctest::Approx(0.6269).epsilon(1e-3));
  CHECK(hi == doctest::Approx(0.9050).epsilon(1e-3));
  auto [l0, h0] = wilson_interval(0, 30);
  CHECK(l0 == 0.0);
  CHECK(h0 == doctest::Approx(0.1135).epsilon(1e-3));
  auto [l1, h1] = wilson_interval(30, 30);
  CHECK(h1 == 1.0);
  CHECK(l1 == doctest::Approx(0.8865).epsilon(1e-3));
  auto [ln, hn] = wilson_interval(0, 0);
  CHECK(ln == 0.0);
  CHECK(hn == 1.0);
}

TEST_CASE("median of odd and even counts") {
  CHECK(median({3, 1, 2}) == 2);
  CHECK(median({4, 1, 3, 2}) == 2.5);
  CHECK(median({5}) == 5);
}

TEST_CASE("seeds depend on base, name and index only, and differ between them") {
  std::set<std::uint64_t> seen;
  for (const char* s : {"S1", "S2", "S3", "S4"})
    for (int i = 0; i < 100; ++i) seen.insert(derive_seed(1, s, i));
  CHECK(seen.size() == 400);
  CHECK(derive_seed(1, "S1", 3) == derive_seed(1, "S1", 3));
  CHECK(derive_seed(1, "S1", 3) != derive_seed(2, "S1", 3));
  // Base and index are not interchangeable: with the old XOR of mixes, seed a trial b - 1 was
  // seed b trial a - 1, so a batch on seed 100 repeated worlds of seeds 1..99.
  CHECK(derive_seed(5, "S2", 9) != derive_seed(10, "S2", 4));
  CHECK(derive_seed(1, "S2", 0) != derive_seed(5, "S2", 4));
  std::set<std::uint64_t> across;
  for (std::uint64_t base = 1; base <= 60; ++base)
    for (int i = 0; i < 60; ++i) across.insert(derive_seed(base, "S2", i));
  CHECK(across.size() == 3600);
}

TEST_CASE("batch tasks: 4 x N trials then the 12 changes; shards partition them") {
  auto c = small_config();
  auto all = batch_tasks(c);
  REQUIRE(all.size() == 4 * 5 + 12);
  CHECK(all.front().situation == "S1");
  CHECK(all[5].situation == "S2");
  CHECK(all.back().is_transition);
  CHECK(all_transitions().size() == 12);
  for (int n : {1, 2, 3, 7, 40}) {
    std::multiset<std::size_t> got;
    for (int k = 0; k < n; ++k) {
      c.shard_index = k;
      c.shard_count = n;
      for (auto& t : shard_tasks(c)) got.insert(t.global);
    }
    CHECK(got.size() == all.size());
    for (std::size_t j = 0; j < all.size(); ++j) CHECK(got.count(j) == 1);
  }
}

TEST_CASE("parallel_for runs every job once whatever the thread count, and rethrows") {
  for (unsigned threads : {1u, 2u, 5u}) {
    std::vector<int> hits(50, 0);
    std::size_t last_done = 0;
    parallel_for(hits.size(), threads, [&](std::size_t i) { ++hits[i]; },
                 [&](std::size_t done, std::size_t count) {
                   CHECK(count == 50);
                   CHECK(done == last_done + 1);
                   last_done = done;
                 });
    CHECK(last_done == 50);
    for (int h : hits) CHECK(h == 1);
  }
  CHECK_THROWS_AS(parallel_for(10, 2,
                               [](std::size_t i) {
                                 if (i == 3) throw std::runtime_error("boom");
                               }),
                  std::runtime_error);
}

TEST_CASE("summary: rate, interval, times, share, never fired") {
  auto d = synthetic(small_config());
  auto sums = summarize(d);
  REQUIRE(sums.size() == 4);
  const auto& s1 = sums[0];  // '1' = 49: fails when (i + 49) % 3 == 0, i.e. i = 2
  CHECK(s1.name == "S1");
  CHECK(s1.trials == 5);
  CHECK(s1.successes == 4);
  CHECK(s1.success_rate == doctest::Approx(0.8));
  CHECK(s1.ci_low == doctest::Approx(wilson_interval(4, 5).first));
  REQUIRE(s1.median_s);
  // successes at i = 0, 1, 3, 4: times 10, 13.25, 19.75, 23
  CHECK(*s1.median_s == doctest::Approx((13.25 + 19.75) / 2));
  CHECK(*s1.min_s == 10);
  CHECK(*s1.max_s == 23);
  CHECK(s1.true_share == doctest::Approx(0.75));
  CHECK(s1.fired.at("B-1") == 100 + 101 + 102 + 103 + 104);
  CHECK(s1.fired.at("B-2") == 6);
  REQUIRE(s1.never_fired.size() == 1);
  CHECK(s1.never_fired[0].id == "B-3");
  CHECK(s1.never_fired[0].line == 12);
  auto table = format_table(d);
  CHECK(table.find("B-3 (line 12)") != std::string::npos);
  CHECK(table.find("80.0%") != std::string::npos);
  // Read at a glance: one header line whose columns are said under the table, no line over
  // 100 columns however many behaviors fired, no section of zeros.
  CHECK(table.find("in true sit.\n") != std::string::npos);
  CHECK(table.find("(Wilson)") == std::string::npos);
  CHECK(table.find("share of robot-time spent in the scenario's own situation") != std::string::npos);
  auto many = d;
  for (auto& t : many.trials)
    for (int b = 1; b <= 40; ++b) t.fired["B-" + std::to_string(b)] += 1000 + b;
  std::istringstream lines(format_table(many));
  std::size_t longest = 0, rows = 0;
  for (std::string l; std::getline(lines, l);) longest = std::max(longest, l.size()), rows += l.rfind("  S1: B-1 ", 0) == 0;
  CHECK(longest <= 100);
  CHECK(rows == 1);
  auto quiet = d;
  quiet.lines_counted = true;
  for (auto& t : quiet.trials) t.line_events = 0, t.line_side_push = 0, t.line_s = 0;
  CHECK(format_table(quiet).find("lines of robots (a head pushing a box, robots queued behind it): none formed in any trial") !=
        std::string::npos);
  CHECK(format_table(quiet).find(" 0 line events") == std::string::npos);
}

TEST_CASE("JSON has the docs/experiments.md shape and round-trips") {
  auto d = synthetic(small_config());
  auto text = to_json_text(d);
  auto j = nlohmann::json::parse(text);
  REQUIRE(j["situations"].is_array());
  CHECK(j["situations"][0]["name"] == "S1");
  CHECK(j["situations"][0]["trials"] == 5);
  CHECK(j["situations"][0]["successes"] == 4);
  CHECK(j["situations"][0]["success_rate"].get<double>() == doctest::Approx(0.8));
  REQUIRE(j["transitions"].size() == 12);
  CHECK(j["transitions"][0]["from"] == "S1");
  CHECK(j["transitions"][0]["to"] == "S2");
  CHECK(j["transitions"][0]["recognized"].is_boolean());
  CHECK(j["transitions"][0].contains("seconds"));
  auto back = parse_json_text(text, "x.json");
  CHECK(to_json_text(back) == text);
  CHECK(format_table(back) == format_table(d));
}

TEST_CASE("sharded then merged gives the unsharded JSON and table") {
  auto c = small_config();
  const auto whole = synthetic(c);
  for (int n : {2, 3, 32}) {
    std::vector<experiment_data> parts;
    std::vector<std::string> names;
    for (int k = n - 1; k >= 0; --k) {  // any order
      auto ck = c;
      ck.shard_index = k;
      ck.shard_count = n;
      parts.push_back(parse_json_text(to_json_text(synthetic(ck)), "part"));
      names.push_back("part" + std::to_string(k));
    }
    auto merged = merge(parts, names);
    CHECK(merged.shards.empty());
    CHECK(to_json_text(merged) == to_json_text(whole));
    CHECK(format_table(merged) == format_table(whole));
    // Some shards only: the result says so.
    std::vector<experiment_data> some(parts.begin(), parts.begin() + 1);
    auto partial = merge(some, names);
    CHECK(partial.shards.size() == 1);
    CHECK(format_table(partial).find("INCOMPLETE") != std::string::npos);
    // A shard given twice, or parts of different batches, are refused.
    some.push_back(parts[0]);
    CHECK_THROWS_AS(merge(some, names), experiment_error);
    auto other = parts;
    other[0].config.seed = 99;
    CHECK_THROWS_AS(merge(other, names), experiment_error);
  }
}

TEST_CASE("bad JSON parts get a message naming the file") {
  try {
    parse_json_text("{\"rules\": 3}", "bad.json");
    FAIL("no throw");
  } catch (const experiment_error& e) {
    CHECK(std::string(e.what()).find("bad.json") != std::string::npos);
  }
  CHECK_THROWS_AS(parse_json_text("not json", "x.json"), experiment_error);
  CHECK_THROWS_AS(parse_json_text("[1,2]", "x.json"), experiment_error);
}

TEST_CASE("line counts: per trial and situation; parts written before them merge alone, not with newer ones") {
  auto c = small_config();
  const auto d = synthetic(c);
  auto j = nlohmann::json::parse(to_json_text(d));
  CHECK(j["lines_counted"] == true);
  CHECK(j["trial_results"][2]["line_events"] == 2);
  CHECK(j["trial_results"][2]["line_side_push"] == 1);
  CHECK(j["situations"][0]["line_events"] == 0 + 1 + 2 + 0 + 1);
  CHECK(j["situations"][0]["trials_with_line"] == 3);
  CHECK(j["situations"][0]["line_side_push"] == 1);
  CHECK(format_table(d).find("S1: 4 line events in 3 of 5 trials, 1 followed by a side-push; lines held 10.0 s") !=
        std::string::npos);

  // A part of before: no `lines_counted`, no counts. It reads, merges with its like, and says nothing of lines.
  auto old_text = [&](int k, int n) {
    auto ck = c;
    ck.shard_index = k;
    ck.shard_count = n;
    auto o = nlohmann::json::parse(to_json_text(synthetic(ck)));
    o.erase("lines_counted");
    for (auto& t : o["trial_results"]) t.erase("line_events"), t.erase("line_side_push"), t.erase("line_s");
    for (auto& s : o["situations"]) s.erase("line_events"), s.erase("trials_with_line"), s.erase("line_side_push"), s.erase("line_s");
    return o.dump();
  };
  auto old0 = parse_json_text(old_text(0, 2), "old0.json"), old1 = parse_json_text(old_text(1, 2), "old1.json");
  CHECK(!old0.lines_counted);
  auto merged = merge({old0, old1}, {"old0.json", "old1.json"});
  CHECK(!merged.lines_counted);
  CHECK(to_json_text(merged).find("line_events") == std::string::npos);
  CHECK(format_table(merged).find("lines of robots") == std::string::npos);
  // With a newer part: refused, naming the old one.
  auto c1 = c;
  c1.shard_index = 1;
  c1.shard_count = 2;
  auto new1 = parse_json_text(to_json_text(synthetic(c1)), "new1.json");
  try {
    merge({old0, new1}, {"old0.json", "new1.json"});
    FAIL("no throw");
  } catch (const experiment_error& e) {
    CHECK(std::string(e.what()).find("old0.json: its trials have no line counts (line_events), new1.json's have") == 0);
  }
  // Parts whose line counts used other [line] keys are refused, naming both.
  auto c0 = c;
  c0.shard_index = 0;
  c0.shard_count = 2;
  auto new0 = synthetic(c0);
  new0.line = sbs::sim::line_json(sbs::sim::line_spec{});
  auto loose = nlohmann::json::parse(to_json_text(synthetic(c1)));
  auto spec = sbs::sim::line_spec{};
  spec.gap_mm = 80;
  loose["line"] = nlohmann::json::parse(sbs::sim::line_json(spec));
  auto new0_back = parse_json_text(to_json_text(new0), "new0.json");
  CHECK(nlohmann::json::parse(to_json_text(new0_back))["line"]["gap_mm"] == 50);
  try {
    merge({new0_back, parse_json_text(loose.dump(), "loose.json")}, {"new0.json", "loose.json"});
    FAIL("no throw");
  } catch (const experiment_error& e) {
    CHECK(std::string(e.what()).find("loose.json: its [line] keys differ from new0.json's") == 0);
    CHECK(std::string(e.what()).find("\"gap_mm\":80") != std::string::npos);
  }
  // A newer part with a trial's counts missing, or impossible, is refused with the trial.
  auto cut = nlohmann::json::parse(to_json_text(d));
  cut["trial_results"][1].erase("line_events");
  CHECK_THROWS_WITH_AS(parse_json_text(cut.dump(), "cut.json"), "cut.json: missing key 'line_events'", experiment_error);
  auto odd = nlohmann::json::parse(to_json_text(d));
  odd["trial_results"][1]["line_side_push"] = 5;
  try {
    merge({parse_json_text(odd.dump(), "odd.json")}, {"odd.json"});
    FAIL("no throw");
  } catch (const experiment_error& e) {
    CHECK(std::string(e.what()) == "odd.json: S1 trial 1: line_side_push 5 is not between 0 and line_events (1)");
  }
}

TEST_CASE("the time limit as the header says it; results that did not record it read as before") {
  experiment_config c;
  c.situations = {"S1", "S2"};
  CHECK(time_limit_text(0, c.situations, {{"S1", 1800}, {"S2", 1800}}) == "time limit 1800 s (the scenario's)");
  CHECK(time_limit_text(0, c.situations, {{"S2", 600}, {"S1", 1800.5}}) == "time limits S1 1800.5 s, S2 600 s (the scenarios')");
  CHECK(time_limit_text(90, c.situations, {{"S1", 90}}) == "time limit 90 s (--time)");
  CHECK(time_limit_text(0, c.situations, {}) == "time limit of the scenario");
  // Limits that differ: the JSON's time_limit_s is null, each situation has its own.
  auto d = synthetic(small_config());
  d.time_limits_s = {{"S1", 1800}, {"S2", 600}, {"S3", 1800}, {"S4", 1800}};
  auto j = nlohmann::json::parse(to_json_text(d));
  CHECK(j["time_limit_s"].is_null());
  CHECK(j["time_limit_source"] == "scenario");
  CHECK(j["time_limits_s"]["S2"] == 600);
  CHECK(to_json_text(parse_json_text(to_json_text(d), "d.json")) == to_json_text(d));
  // Written before: time_limit_s 0 and no source mean the scenario's, its number unknown.
  j.erase("time_limit_source");
  j["time_limit_s"] = 0.0;
  j.erase("time_limits_s");
  const auto old = parse_json_text(j.dump(), "old.json");
  CHECK(old.config.time_limit_s == 0);
  CHECK(old.time_limits_s.empty());
  CHECK(format_table(old).find("time limit of the scenario") != std::string::npos);
  j["time_limit_source"] = "guess";
  CHECK_THROWS_WITH_AS(parse_json_text(j.dump(), "bad.json"), doctest::Contains("bad.json: 'time_limit_source' is 'guess'"),
                       experiment_error);
}
