// The runner on several threads (run_options::threads): the same seed gives the same run for
// any thread count (state hash every cycle, every robot's record in order, the summaries), and
// the near-robot counts from the runner's grid equal a scan of every pair.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "sim/runner.hpp"

using namespace sbs::sim;

namespace {

/// 60 robots (more than the runner's smallest shared cycle) and boxes on a 2 m x 1.5 m table:
/// crowded enough that robots meet, shade each other's light and push boxes.
scenario crowd() {
  return parse_scenario(R"(
time_limit_s = 30
[arena]
width_mm = 2000
height_mm = 1500
[lamp]
x_mm = 2150
y_mm = 750
power_w = 150
[placement]
start_spread_s = 2
[[robots]]
count = 60
[[boxes]]
kind = "light"
count = 6
[[boxes]]
kind = "heavy"
count = 3
)",
                        "crowd.toml");
}

std::shared_ptr<const sbs::compiled_rules> paper_rules() {
  auto out = sbs::compile_file(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  REQUIRE(out.rules);
  return std::make_shared<const sbs::compiled_rules>(std::move(*out.rules));
}

struct run_log {
  std::vector<std::uint64_t> hashes;  ///< after every step
  std::vector<std::string> cycles;    ///< every robot's record, in hook order
  run_result res;
};

run_log run(int threads, std::uint64_t seed) {
  run_log log;
  run_options o;
  o.threads = threads;
  o.stop_at_success = false;
  o.on_step = [&](world& w) { log.hashes.push_back(w.state_hash()); };
  o.on_cycle = [&](const cycle_view& v) {
    std::string line = std::to_string(v.robot) + ":" + std::to_string(v.record.time_s) + ":" +
                       std::to_string(v.record.states) + ":" + std::to_string(v.record.behavior) + ":" +
                       std::to_string(v.record.command.left_mm_s) + ":" + std::to_string(v.record.command.right_mm_s);
    for (int p : v.frame.proximity) line += "," + std::to_string(p);
    for (int l : v.frame.light) line += "," + std::to_string(l);
    log.cycles.push_back(std::move(line));
  };
  log.res = run_scenario(paper_rules(), crowd(), seed, o);
  return log;
}

}  // namespace

TEST_CASE("the same seed gives the same run on 1, 2 and 3 threads") {
  const run_log one = run(1, 7);
  REQUIRE(one.hashes.size() == 300);
  for (int threads : {2, 3}) {
    CAPTURE(threads);
    const run_log many = run(threads, 7);
    CHECK(many.hashes == one.hashes);
    CHECK(many.cycles == one.cycles);
    REQUIRE(many.res.robots.size() == one.res.robots.size());
    for (std::size_t i = 0; i < one.res.robots.size(); ++i) {
      CHECK(many.res.robots[i].behavior_fired == one.res.robots[i].behavior_fired);
      CHECK(many.res.robots[i].situation_s == one.res.robots[i].situation_s);
      CHECK(many.res.robots[i].near_cycles == one.res.robots[i].near_cycles);
      CHECK(many.res.robots[i].still_cycles == one.res.robots[i].still_cycles);
    }
  }
  // Not one run whatever the seed: another seed parts at once.
  CHECK(run(2, 8).hashes.front() != one.hashes.front());
}

TEST_CASE("near-robot counts from the runner's grid equal a scan of every pair, by each robot's body and reach") {
  // The crowd with 30 e-pucks (70 mm, 35 mm reach) among the Kheperas (55 mm, 50 mm): "near" is
  // another robot's body within the observer's reach of its own, edge to edge, each its own model's.
  scenario s = crowd();
  {
    std::string text = "[[robots]]\ncount = 30\nmodel = \"e-puck\"\n";
    const scenario epucks = parse_scenario(text, "e-pucks.toml", std::string(SBS_SOURCE_DIR) + "/sim/scenarios");
    s.robots.insert(s.robots.end(), epucks.robots.begin(), epucks.robots.end());
    s.models.insert(epucks.models.begin(), epucks.models.end());
  }
  const world* wp = nullptr;
  std::vector<long> scan(s.robots.size(), 0), by_khepera(s.robots.size(), 0);
  run_options o;
  o.stop_at_success = false;
  o.time_limit_s = 20;
  o.on_start = [&](const world& w) { wp = &w; };
  // The hook runs before the world steps: the poses are those the runner tested.
  o.on_cycle = [&](const cycle_view& v) {
    const double r = wp->model(v.robot).body_diameter_mm / 2, reach = wp->model(v.robot).proximity_reach_mm;
    bool near = false, near_khepera = false;
    for (std::size_t k = 0; k < wp->robot_count(); ++k) {
      if (k == v.robot || wp->state(k) == robot_state::removed) continue;
      const pose p = wp->robot_pose(k);
      const double d = std::hypot(p.x_mm - v.where.x_mm, p.y_mm - v.where.y_mm);
      near = near || d <= r + wp->model(k).body_diameter_mm / 2 + reach;
      // every body and reach a Khepera's
      near_khepera = near_khepera || d <= s.physics.robot.body_diameter_mm + s.physics.robot.proximity_reach_mm;
    }
    scan[v.robot] += near;
    by_khepera[v.robot] += near_khepera;
  };
  const run_result r = run_scenario(paper_rules(), s, 3, o);
  REQUIRE(r.robots.size() == 90);
  CHECK(r.robots[89].model == "e-puck");
  long total = 0, total_khepera = 0;
  for (std::size_t i = 0; i < r.robots.size(); ++i) {
    CAPTURE(i);
    CHECK(r.robots[i].near_cycles == scan[i]);
    total += scan[i];
    total_khepera += by_khepera[i];
  }
  CHECK(total > 100);            // the robots do meet: the test compares something
  CHECK(total != total_khepera);  // and the e-pucks' bodies and reach count: a Khepera's differ
}
