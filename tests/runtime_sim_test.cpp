// End to end: the real rules/yamada-saito.sbs on the real simulator, S1 from a fixed start:
// the robot starts in S4, recognizes S1 by pushing the box, and brings it to the goal.
// Also: the same seed gives the same run; hot reload through run_scenario's hook.
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "lang/compile.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "view/trajectory_svg.hpp"

using namespace sbs;

namespace {
std::shared_ptr<const compiled_rules> paper_rules() {
  auto out = compile_file(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  REQUIRE(out.rules);
  return std::make_shared<const compiled_rules>(std::move(*out.rules));
}
sim::scenario fixed_s1() { return sim::load_scenario(std::string(SBS_SOURCE_DIR) + "/tests/scenarios/s1-fixed.toml"); }
}  // namespace

TEST_CASE("S1 from a fixed start: S4 -> S1, the box reaches the goal") {
  auto rules = paper_rules();
  auto scen = fixed_s1();
  sim::run_options o;
  o.keep_paths = true;
  auto r = sim::run_scenario(rules, scen, 1, o);
  REQUIRE(r.robots.size() == 1);
  INFO("end " << r.end_s << " s, boxes at goal " << r.boxes_at_goal);
  CHECK(r.success);
  REQUIRE(r.success_s);
  CHECK(*r.success_s < 60);
  const auto& ch = r.robots[0].changes;
  REQUIRE(ch.size() >= 2);
  CHECK(ch[0].to == "S4");
  CHECK(ch[1].to == "S1");
  CHECK(r.robots[0].behavior_fired.count("B-4"));  // push-straight toward the lamp
  // the box ended at the goal wall
  REQUIRE(r.box_paths.size() == 1);
  CHECK(r.box_paths[0].back().where.x_mm > scen.arena.width_mm - 60);
  std::ostringstream svg;
  sim::write_trajectory_svg(svg, scen, r, {0, "S1-fixed - rules/yamada-saito.sbs - seed 1"});
  CHECK(svg.str().find("<svg") == 0);
  CHECK(svg.str().find("robot in S1") != std::string::npos);
  // It says what it is a plot of, and at what scale (0.6 px/mm: a 200 mm bar, 120 px).
  CHECK(svg.str().find("<title>S1-fixed - rules/yamada-saito.sbs - seed 1 - ") != std::string::npos);
  CHECK(svg.str().find(">S1-fixed - rules/yamada-saito.sbs - seed 1</text>") != std::string::npos);
  CHECK(svg.str().find("v4 h120.0 v-4") != std::string::npos);
  CHECK(svg.str().find(">200 mm</text>") != std::string::npos);
}

TEST_CASE("push-group = front, a group with the forward sensors: T as with the paper's file") {
  auto paper_text = [] {
    std::ifstream in(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }();
  auto named = [&](const std::string& group) {
    std::string t = paper_text;
    t.replace(t.find("  right   = 5\n"), 14, "  right   = 5\n  front = 1 2 3 4\n");
    t.replace(t.find("  cycle = 100 ms\n"), 17, "  cycle = 100 ms\n  push-group = " + group + "\n");
    auto out = compile_source(t, "push-group.sbs");
    for (auto& d : out.diagnostics) INFO(d.message);
    REQUIRE(out.rules);
    return std::make_shared<const compiled_rules>(std::move(*out.rules));
  };
  auto scen = fixed_s1();
  // T, cycle by cycle, of the one robot over the run.
  auto t_of = [&](std::shared_ptr<const compiled_rules> rules) {
    std::vector<bool> ts;
    sim::run_options o;
    o.on_cycle = [&](const sim::cycle_view& v) { ts.push_back(v.record.T); };
    sim::run_scenario(rules, scen, 1, o);
    return ts;
  };
  auto paper = t_of(paper_rules());
  REQUIRE(std::count(paper.begin(), paper.end(), true) > 0);  // the paper's robot gains T
  CHECK(t_of(named("front")) == paper);
  // The parameter is read: T from the back sensors is another T (none while pushing ahead).
  auto back = t_of(named("back"));
  CHECK(back != paper);
}

TEST_CASE("robots switched on one after another (placement.start_spread_s)") {
  auto rules = paper_rules();
  auto scen = sim::parse_scenario("[placement]\nstart_spread_s = 20\n[[robots]]\ncount = 4\n", "t.toml");
  sim::run_options o;
  o.time_limit_s = 25;
  o.keep_paths = true;
  // Each robot's first controller cycle, sorted.
  auto first_cycles = [&](sim::run_result* kept) {
    std::vector<double> first(4, -1);
    o.on_cycle = [&](const sim::cycle_view& v) {
      if (first[v.robot] < 0) first[v.robot] = v.record.time_s;
    };
    auto r = sim::run_scenario(rules, scen, 3, o);
    if (kept) *kept = std::move(r);
    std::sort(first.begin(), first.end());
    return first;
  };
  sim::run_result r;
  const auto first_cycle = first_cycles(&r);
  CHECK(first_cycle.front() >= 0);
  CHECK(first_cycle.back() <= 20);
  CHECK(first_cycle.back() - first_cycle.front() > 1);  // 4 draws in [0, 20] s
  // A robot runs its controller from its start on, not before.
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& path = r.robot_paths[i];
    REQUIRE(!path.empty());
    CHECK(r.robots[i].active_s == doctest::Approx(25 - path.front().time_s));
  }
  // The same seed, the same start times.
  CHECK(first_cycles(nullptr) == first_cycle);
}

TEST_CASE("same seed, same run; another seed, another run") {
  auto rules = paper_rules();
  auto scen = sim::load_scenario(std::string(SBS_SOURCE_DIR) + "/sim/scenarios/s1.toml");
  sim::run_options o;
  o.time_limit_s = 60;
  o.keep_paths = true;
  auto a = sim::run_scenario(rules, scen, 7, o);
  auto b = sim::run_scenario(rules, scen, 7, o);
  auto c = sim::run_scenario(rules, scen, 8, o);
  REQUIRE(a.robot_paths[0].size() == b.robot_paths[0].size());
  bool same = true;
  for (size_t k = 0; k < a.robot_paths[0].size(); ++k)
    same = same && a.robot_paths[0][k].where.x_mm == b.robot_paths[0][k].where.x_mm &&
           a.robot_paths[0][k].where.y_mm == b.robot_paths[0][k].where.y_mm;
  CHECK(same);
  CHECK(a.robots[0].behavior_fired == b.robots[0].behavior_fired);
  CHECK(a.robot_paths[0].front().where.x_mm != c.robot_paths[0].front().where.x_mm);
}

TEST_CASE("hot reload through run_scenario: the tables swap at a cycle boundary, M and T stay") {
  auto rules = paper_rules();
  auto scen = fixed_s1();
  // New rules whose push-straight is faster: from the swap on, pushes run at 100 mm/s.
  std::ifstream in(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  std::stringstream text;
  text << in.rdbuf();
  std::string changed = text.str();
  const std::string old_push = "push-straight = drive(60 mm/s, 60 mm/s)";
  auto at = changed.find(old_push);
  REQUIRE(at != std::string::npos);
  changed.replace(at, old_push.size(), "push-straight = drive(100 mm/s, 100 mm/s)");
  auto next = compile_source(changed, "changed.sbs");
  REQUIRE(next.rules);
  auto next_rules = std::make_shared<const compiled_rules>(std::move(*next.rules));

  struct row { double t; bool T; std::string situation; double left; const compiled_rules* rules; std::string action; };
  std::vector<row> rows;
  int boundary = 0;
  int swapped_at = -1;
  sim::run_options o;
  o.stop_at_success = false;
  o.time_limit_s = 12;
  o.reload = [&]() -> std::shared_ptr<const compiled_rules> {
    ++boundary;
    if (boundary == 61) {  // before the 61st cycle, t = 6 s: the robot is pushing in S1
      swapped_at = static_cast<int>(rows.size());
      return next_rules;
    }
    return nullptr;
  };
  o.on_cycle = [&](const sim::cycle_view& v) {
    const auto& m = v.ctl.rules().model;
    rows.push_back({v.record.time_s, v.record.T, m.situations[static_cast<size_t>(v.record.situation)].name,
                    v.record.command.left_mm_s, &v.ctl.rules(),
                    v.record.action >= 0 ? m.actions[static_cast<size_t>(v.record.action)].name : ""});
  };
  sim::run_scenario(rules, scen, 1, o);
  REQUIRE(swapped_at == 60);
  REQUIRE(rows.size() > 80);
  // Every cycle before the swap ran the old rules, every cycle from it the new: no torn cycle.
  for (int k = 0; k < static_cast<int>(rows.size()); ++k)
    CHECK(rows[static_cast<size_t>(k)].rules == (k < swapped_at ? rules.get() : next_rules.get()));
  // The recognizer's state survived: S1 (T) on both sides of the swap.
  CHECK(rows[59].T);
  CHECK(rows[60].T);
  CHECK(rows[59].situation == "S1");
  CHECK(rows[60].situation == "S1");
  // And the new rules act: push-straight now drives at 100 mm/s, never before.
  bool fast_before = false, fast_after = false;
  for (int k = 0; k < static_cast<int>(rows.size()); ++k) {
    bool fast = rows[static_cast<size_t>(k)].action == "push-straight" && rows[static_cast<size_t>(k)].left == 100;
    (k < swapped_at ? fast_before : fast_after) |= fast;
  }
  CHECK_FALSE(fast_before);
  CHECK(fast_after);
}
