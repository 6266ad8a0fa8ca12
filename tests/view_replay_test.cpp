// The browser replay (view/replay_html.*): the data the player reads is the run, frame for
// frame; bodies that events add or take away say so; nothing in the data can end the script.
#include <doctest/doctest.h>
#include <unistd.h>  // getpid: scratch names of this process (two runs may share /tmp)

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "lang/compile.hpp"
#include "lang_test_util.hpp"
#include "view/replay_html.hpp"
#include "view/trajectory_svg.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"

using namespace sbs;

namespace {
// The JSON block the player parses, between its script tags.
nlohmann::json replay_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"run\">";
  auto a = html.find(open);
  REQUIRE(a != std::string::npos);
  a += open.size();
  auto b = html.find("</script>", a);
  REQUIRE(b != std::string::npos);
  return nlohmann::json::parse(html.substr(a, b - a));
}

std::shared_ptr<const compiled_rules> paper_rules() {
  auto out = compile_file(test::paper_path());
  REQUIRE(out.rules);
  return std::make_shared<const compiled_rules>(std::move(*out.rules));
}

// Runs the paper's rules on `scen` for `seconds` with paths kept; the run and its replay page.
std::pair<sim::run_result, std::string> replay_of(const sim::scenario& scen, double seconds,
                                                  std::uint64_t seed, const std::string& title) {
  sim::run_options o;
  o.keep_paths = true;
  o.time_limit_s = seconds;
  auto r = sim::run_scenario(paper_rules(), scen, seed, o);
  std::ostringstream html;
  sim::write_replay_html(html, scen, r, title);
  return {std::move(r), html.str()};
}

// `sbs run ARGS` as a user types it: the exit code and stderr.
std::pair<int, std::string> sbs_run(const std::string& args) {
  auto err = (std::filesystem::temp_directory_path() / ("sbs_replay_err_" + std::to_string(::getpid()) + ".txt")).string();
  std::string cmd = std::string(SBS_BINARY_DIR) + "/sbs run " + args + " >/dev/null 2>" + err;
  int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, test::read_text(err)};
}

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("the replay holds every cycle of the run, and the bodies events add and remove") {
  // S4 -> S2: at 120 s the heavy box goes, two light boxes and a robot come.
  auto scen = sim::load_scenario(std::string(SBS_SOURCE_DIR) + "/sim/scenarios/s4-to-s2.toml");
  const auto [r, page] = replay_of(scen, 200, 7, "S4 to S2 </script><b>");
  // The title's "</script>" is escaped in the page and in the data: only the three real ones
  // (the data, the shared player, the timeline).
  CHECK(count(page, "</script>") == 3);
  CHECK(page.find("id=\"view\"") != std::string::npos);
  CHECK(page.find("requestAnimationFrame") != std::string::npos);
  CHECK(page.find("<canvas id=\"timeline\">") != std::string::npos);  // the situation timeline

  auto d = replay_data(page);
  CHECK(d["title"] == "S4 to S2 </script><b>");
  CHECK(d["end_s"].get<double>() == doctest::Approx(r.end_s).epsilon(1e-3));
  CHECK(d["arena"]["w"].get<double>() == scen.arena.width_mm);
  CHECK(d["situations"].size() == r.situation_names.size());
  CHECK(d["behaviors"].size() == r.behavior_ids.size());

  REQUIRE(d["robots"].size() == 2);
  for (size_t i = 0; i < 2; ++i) {
    const auto& jr = d["robots"][i];
    const auto& path = r.robot_paths[i];
    REQUIRE(!path.empty());
    CHECK(jr["name"] == r.robots[i].name);
    REQUIRE(jr["k"].size() == path.size());
    REQUIRE(jr["f"].size() == 5 * path.size());
    for (size_t q = 0; q < path.size(); q += 97) {
      CHECK(jr["k"][q].get<long>() == std::lround(path[q].time_s / scen.physics.robot.control_cycle_s));
      CHECK(std::abs(jr["f"][5 * q].get<double>() - path[q].where.x_mm) <= 0.05 + 1e-9);  // 0.1 mm
      CHECK(std::abs(jr["f"][5 * q + 1].get<double>() - path[q].where.y_mm) <= 0.05 + 1e-9);
      CHECK(jr["f"][5 * q + 3].get<int>() == path[q].situation);
      int beh = jr["f"][5 * q + 4].get<int>();
      CHECK(beh == path[q].behavior);
      CHECK((beh >= -2 && beh < static_cast<int>(r.behavior_ids.size())));
    }
    for (size_t q = 1; q < path.size(); ++q) REQUIRE(jr["k"][q].get<long>() > jr["k"][q - 1].get<long>());
  }
  CHECK(d["robots"][0]["added_s"].get<double>() == 0);
  // Put on the table in the step that crosses the event's 120 s.
  CHECK(d["robots"][1]["added_s"].get<double>() >= 120);
  CHECK(d["robots"][1]["added_s"].get<double>() <= 120.2);
  CHECK(d["robots"][1]["k"][0].get<long>() >= 1200);  // switched on at or after the event

  // The timeline's events: the four of 120 s as one mark, each body named.
  REQUIRE(d["events"].size() == 1);
  CHECK(d["events"][0]["t"].get<double>() == 120);
  const auto label = d["events"][0]["label"].get<std::string>();
  CHECK(label.find("+" + r.robots[1].name) != std::string::npos);
  CHECK(label.find("-box") != std::string::npos);
  CHECK(count(label, "+box") == 2);

  REQUIRE(d["boxes"].size() == 3);
  CHECK(d["boxes"][0]["on_table_at_end"] == false);  // the heavy box, taken away at 120 s
  CHECK(d["boxes"][0]["w"].get<double>() == scen.physics.heavy_box_size_x_mm);
  CHECK(d["boxes"][0]["k"].back().get<long>() <= 1200);
  for (size_t j = 1; j < 3; ++j) {
    CHECK(d["boxes"][j]["on_table_at_end"] == true);
    CHECK(d["boxes"][j]["k"][0].get<long>() >= 1200);
    CHECK(d["boxes"][j]["f"].size() == 3 * r.box_paths[j].size());
  }
}

TEST_CASE("sbs run --html: the replay of the run; a path that cannot be written is exit 2") {
  const std::string src = SBS_SOURCE_DIR;
  const std::string args = src + "/rules/yamada-saito.sbs --scenario " + src + "/tests/scenarios/s1-fixed.toml";
  auto path = (std::filesystem::temp_directory_path() / ("sbs_replay_s1_" + std::to_string(::getpid()) + ".html")).string();
  std::filesystem::remove(path);
  auto [code, err] = sbs_run(args + " --html " + path);
  CHECK(code == 0);  // the fixed S1 start brings its box to the goal
  auto d = replay_data(test::read_text(path));
  REQUIRE(d["robots"].size() == 1);
  CHECK(d["robots"][0]["k"].size() > 10);
  CHECK(d["success_s"].is_number());

  auto [bad, bad_err] = sbs_run(args + " --html /nonexistent-dir/replay.html");
  CHECK(bad == 2);
  CHECK(bad_err.find("/nonexistent-dir/replay.html") != std::string::npos);
}

TEST_CASE("the replay keeps a broken robot on the table and lets a removed one go") {
  auto scen = sim::parse_scenario(
      "[[robots]]\nname = \"a\"\nx_mm = 200\ny_mm = 200\nheading_deg = 0\n"
      "[[robots]]\nname = \"b\"\nx_mm = 200\ny_mm = 600\nheading_deg = 0\n"
      "[[events]]\ntime_s = 1\naction = \"break_robot\"\nrobot = \"a\"\n"
      "[[events]]\ntime_s = 2\naction = \"remove_robot\"\nrobot = \"b\"\n",
      "t.toml");
  auto d = replay_data(replay_of(scen, 5, 1, "break and remove").second);
  REQUIRE(d["robots"].size() == 2);
  CHECK(d["robots"][0]["on_table_at_end"] == true);   // broken: an obstacle where it stopped
  CHECK(d["robots"][1]["on_table_at_end"] == false);  // removed
  CHECK(d["robots"][0]["k"].back().get<long>() <= 10);
  CHECK(d["robots"][1]["k"].back().get<long>() <= 20);
  CHECK(d["robots"][1]["k"].back().get<long>() > 10);
}

TEST_CASE("the replay marks a line of robots while it holds, and says when lines were not watched") {
  const std::string src = SBS_SOURCE_DIR;
  // sbs run --html watches lines: robots that stand still in a line (tests/scenarios/line-fixed.toml).
  auto path = (std::filesystem::temp_directory_path() / ("sbs_replay_line_" + std::to_string(::getpid()) + ".html")).string();
  std::filesystem::remove(path);
  auto [code, err] = sbs_run(src + "/tests/rules/stand-still.sbs --scenario " + src +
                             "/tests/scenarios/line-fixed.toml --time 3 --html " + path);
  CHECK(code == 1);  // the box stays: time up
  const std::string page = test::read_text(path);
  auto d = replay_data(page);
  CHECK(d["lines_watched"] == true);
  // Marked from the boundary at which the line had held 1 s (cycle 11) to the end (cycle 30).
  REQUIRE(d["lines"].size() == 20);
  CHECK(d["lines"][0]["k"] == 11);
  CHECK(d["lines"][0]["c"] == nlohmann::json::parse("[[0, 1, 2, 3]]"));
  CHECK(d["lines"].back()["k"] == 30);
  // The player draws it and the legend names it.
  CHECK(page.find("drawLine(points)") != std::string::npos);
  CHECK(page.find("line: robots queued behind one pushing a box") != std::string::npos);
  CHECK(page.find("linesAt(k)") != std::string::npos);

  // A run that did not watch lines has none, and the page says nothing of them.
  sim::run_options o;
  o.keep_paths = true;
  o.time_limit_s = 3;
  auto rules = compile_file(src + "/tests/rules/stand-still.sbs");
  REQUIRE(rules.rules);
  auto scen = sim::load_scenario(src + "/tests/scenarios/line-fixed.toml");
  auto r = sim::run_scenario(*rules.rules, scen, 1, o);
  std::ostringstream html;
  sim::write_replay_html(html, scen, r, "unwatched");
  auto u = replay_data(html.str());
  CHECK(u["lines_watched"] == false);
  CHECK(u["lines"].empty());
}

TEST_CASE("the replay and the plot draw each robot by its model's body") {
  // A Khepera (55 mm) and an e-puck (70 mm): the replay's data carries each robot's diameter,
  // and the plot's end circles are 27.5 and 35 mm across at the plot's scale.
  const auto scen = sim::load_scenario(std::string(SBS_SOURCE_DIR) + "/tests/scenarios/two-models.toml");
  auto [r, html] = replay_of(scen, 1, 1, "two models");
  const auto data = replay_data(html);
  REQUIRE(data["robots"].size() == 2);
  CHECK(data["robots"][0]["d"] == 55);
  CHECK(data["robots"][1]["d"] == 70);
  std::ostringstream svg;
  sim::write_trajectory_svg(svg, scen, r);
  const std::string s = svg.str();
  // The plot's scale is the same for both: the ratio of the radii is 70 / 55.
  auto radius_after = [&](std::size_t from) {
    const auto at = s.find("class=\"robot-end\"", from);
    REQUIRE(at != std::string::npos);
    const auto rp = s.find(" r=\"", at);
    return std::make_pair(std::stod(s.substr(rp + 4)), at + 1);
  };
  const auto [k, next] = radius_after(0);
  const auto [e, unused] = radius_after(next);
  CHECK(e / k == doctest::Approx(70.0 / 55.0).epsilon(0.02));
}

TEST_CASE("the replay's boxes carry their names and the cycles they touched the goal, as the world saw it") {
  // The paper's S2, seed 1: b2 reaches the goal at 15.6 s, b1 at 476 s, when the task is done.
  const auto scen = sim::load_scenario(std::string(SBS_SOURCE_DIR) + "/sim/scenarios/s2.toml");
  sim::run_options o;
  o.keep_paths = true;
  std::vector<std::vector<long>> at_goal(scen.boxes.size());  // per box, the cycles the world said so
  o.on_step = [&](sim::world& w) {
    for (std::size_t j = 0; j < w.box_count() && j < at_goal.size(); ++j)
      if (w.box_present(j) && w.box_at_goal(j)) at_goal[j].push_back(std::lround(w.time_s() / scen.physics.robot.control_cycle_s));
  };
  const auto r = sim::run_scenario(paper_rules(), scen, 1, o);
  REQUIRE(r.success);
  std::ostringstream html;
  sim::write_replay_html(html, scen, r, "S2");
  const auto d = replay_data(html.str());
  REQUIRE(d["boxes"].size() == 2);
  std::vector<long> first;
  for (std::size_t j = 0; j < 2; ++j) {
    const auto& b = d["boxes"][j];
    CHECK(b["name"] == scen.boxes[j].name);
    std::vector<long> spanned;  // the spans' cycles, one by one
    for (const auto& g : b["goal"]) {
      REQUIRE(g.size() == 2);
      CHECK(g[0].get<long>() <= g[1].get<long>());
      for (long k = g[0].get<long>(); k <= g[1].get<long>(); ++k) spanned.push_back(k);
    }
    CHECK(spanned == at_goal[j]);
    REQUIRE(!spanned.empty());
    first.push_back(spanned.front());
    CHECK(spanned.back() == std::lround(r.end_s / scen.physics.robot.control_cycle_s));  // at the goal at the end
  }
  // The task was done when the later of the two arrived, for the last time.
  const long last_arrival = std::max(d["boxes"][0]["goal"].back()[0].get<long>(), d["boxes"][1]["goal"].back()[0].get<long>());
  CHECK(last_arrival == std::lround(*r.success_s / scen.physics.robot.control_cycle_s));
  CHECK(first[1] < first[0]);
}
