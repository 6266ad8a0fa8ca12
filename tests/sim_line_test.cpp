// Lines of robots (sim/line_finder.hpp, sim/line_watch.hpp, docs/simulator.md "Lines of
// robots"): fixed scenes of a head at a box and robots behind it are a line or not by the
// [line] keys; the counter's onsets, holds, breaks and side-push windows; a run counts the
// same line events on any thread count, and watching changes no trajectory.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "sim/line_finder.hpp"
#include "sim/line_watch.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

using namespace sbs;
using namespace sbs::sim;

namespace {

/// A robot's fixed pose: x, y mm, heading deg.
using place = std::array<double, 3>;

/// The heavy box at (600, 450) (west face at x = 555), robots at `robots`, the [line] keys `line`.
scenario scene(const std::vector<place>& robots, const std::string& line = "") {
  std::string text = "time_limit_s = 20\n[placement]\nstart_spread_s = 0\n";
  if (!line.empty()) text += "[line]\n" + line + "\n";
  text += "[[boxes]]\nkind = \"heavy\"\nx_mm = 600\ny_mm = 450\nangle_deg = 0\n";
  for (const auto& r : robots) text += fmt::format("[[robots]]\nx_mm = {}\ny_mm = {}\nheading_deg = {}\n", r[0], r[1], r[2]);
  return parse_scenario(text, "line.toml");
}

/// A head 1 mm from the west face, facing it, then `gaps` (mm, edge to edge) to each robot behind.
std::vector<place> queue(const std::vector<double>& gaps, double heading = 0) {
  std::vector<place> out{{526.5, 450, heading}};
  for (double g : gaps) out.push_back({out.back()[0] - 55 - g, 450, heading});
  return out;
}

std::vector<line_chain> lines_of(const scenario& s) {
  world w(s, 1);
  line_finder f(s.line);
  return f.find(w);
}

std::shared_ptr<const compiled_rules> rules(const std::string& name) {
  auto out = compile_file(std::string(SBS_SOURCE_DIR) + "/tests/rules/" + name);
  REQUIRE(out.rules);
  return std::make_shared<const compiled_rules>(std::move(*out.rules));
}

std::string load_error(const std::string& line) {
  try {
    scene(queue({30, 30, 30}), line);
  } catch (const scenario_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("robots of other models are a line by their own bodies (a mixed world)") {
  // E-pucks (70 mm): a head 1 mm from the west face, three behind it 45 mm apart edge to
  // edge; then a Khepera head with e-pucks behind. By a Khepera's 55 mm body the e-puck head
  // would be 8.5 mm from the face and the gaps 60 mm: no line.
  auto mixed = [](const std::vector<place>& robots, const std::vector<bool>& epuck) {
    std::string text = "time_limit_s = 20\n[placement]\nstart_spread_s = 0\n";
    text += "[[boxes]]\nkind = \"heavy\"\nx_mm = 600\ny_mm = 450\nangle_deg = 0\n";
    for (std::size_t i = 0; i < robots.size(); ++i)
      text += fmt::format("[[robots]]\nx_mm = {}\ny_mm = {}\nheading_deg = {}\n{}", robots[i][0], robots[i][1],
                          robots[i][2], epuck[i] ? "model = \"e-puck\"\n" : "");
    return parse_scenario(text, "mixed-line.toml", std::string(SBS_SOURCE_DIR) + "/sim/scenarios");
  };
  const std::vector<place> epucks{{519, 450, 0}, {404, 450, 0}, {289, 450, 0}, {174, 450, 0}};
  const auto found = lines_of(mixed(epucks, {true, true, true, true}));
  REQUIRE(found.size() == 1);
  CHECK(found[0].robots == std::vector<std::size_t>{0, 1, 2, 3});
  // A Khepera head (27.5 mm), then e-pucks: centre to centre 27.5 + 35 + 45, then 35 + 35 + 45.
  const std::vector<place> behind_khepera{{526.5, 450, 0}, {419, 450, 0}, {304, 450, 0}, {189, 450, 0}};
  const auto found2 = lines_of(mixed(behind_khepera, {false, true, true, true}));
  REQUIRE(found2.size() == 1);
  CHECK(found2[0].robots == std::vector<std::size_t>{0, 1, 2, 3});
  // One e-puck 6 mm farther back: 51 mm from the robot ahead, edge to edge: the line ends there.
  auto short_queue = epucks;
  short_queue[3][0] -= 6;
  CHECK(lines_of(mixed(short_queue, {true, true, true, true})).empty());
}

TEST_CASE("a head at the box and three robots queued behind it are a line") {
  const auto found = lines_of(scene(queue({30, 30, 30})));
  REQUIRE(found.size() == 1);
  CHECK(found[0].box == 0);
  CHECK(found[0].robots == std::vector<std::size_t>{0, 1, 2, 3});
  // Listed in any order, the robots make the same line (the head is found at the box).
  auto shuffled = queue({30, 30, 30});
  std::swap(shuffled[0], shuffled[3]);
  const auto again = lines_of(scene(shuffled));
  REQUIRE(again.size() == 1);
  CHECK(again[0].robots == std::vector<std::size_t>{3, 1, 2, 0});
  // The shipped scene of the line tests is one.
  CHECK(lines_of(load_scenario(std::string(SBS_SOURCE_DIR) + "/tests/scenarios/line-fixed.toml")).size() == 1);
}

TEST_CASE("no line: a gap too big, a robot turned away, only two behind, a head not at the box or not facing it") {
  CHECK(lines_of(scene(queue({30, 60, 30}))).empty());  // 60 mm > gap_mm 50
  CHECK(lines_of(scene(queue({30, 30})))     .empty());  // head + 2
  auto turned = queue({30, 30, 30});
  turned[2][2] = 40;                                     // 40 deg > heading_deg 30
  CHECK(lines_of(scene(turned)).empty());
  auto aside = queue({30, 30, 30});
  aside[3][1] += 60;                                     // 35 deg off the line behind r3 > behind_deg 30
  CHECK(lines_of(scene(aside)).empty());
  auto away = queue({30, 30, 30});
  for (auto& p : away) p[0] -= 10;                       // the head 11 mm from the face > contact_mm 5
  CHECK(lines_of(scene(away)).empty());
  CHECK(lines_of(scene(queue({30, 30, 30}, 60))).empty());  // all at 60 deg: the box not ahead of the head
}

TEST_CASE("the [line] keys decide: a longer gap, fewer queued") {
  CHECK(lines_of(scene(queue({30, 60, 30}), "gap_mm = 70")).size() == 1);
  CHECK(lines_of(scene(queue({30, 30}), "min_queued = 2")).size() == 1);
  auto turned = queue({30, 30, 30});
  turned[2][2] = 40;
  CHECK(lines_of(scene(turned, "heading_deg = 45\nbehind_deg = 45")).size() == 1);  // r4 is 40 deg off r3's back
}

TEST_CASE("bad [line] values are refused with the key") {
  CHECK(load_error("gap_mm = -1").find("key 'line.gap_mm': -1 is out of range") != std::string::npos);
  CHECK(load_error("min_queued = 0").find("key 'line.min_queued'") != std::string::npos);
  CHECK(load_error("min_queued = 2.5").find("key 'line.min_queued': expected an integer") != std::string::npos);
  CHECK(load_error("heading_deg = 200").find("key 'line.heading_deg'") != std::string::npos);
  CHECK(load_error("side_push_action = \"\"").find("key 'line.side_push_action': must name an action") != std::string::npos);
  CHECK(load_error("gap = 3").find("key 'line.gap': unknown key") != std::string::npos);
  CHECK(load_error("min_hold_s = \"1\"").find("key 'line.min_hold_s': expected a number") != std::string::npos);
  CHECK(load_error("").empty());
}

TEST_CASE("line events: counted after min_hold_s, one through short breaks, side-push within the window") {
  line_spec spec;  // min_hold_s 1, break_s 0.5, side_push_within_s 10
  const line_chain at_box{0, {0, 1, 2, 3}};
  line_watch w(spec);
  double t = 0;
  auto run = [&](double seconds, bool held, std::vector<std::size_t> pushers = {}) {
    for (double end = t + seconds - 1e-9; t < end;) {
      t += 0.1;
      w.update(t, held ? std::vector<line_chain>{at_box} : std::vector<line_chain>{}, pushers);
    }
  };
  run(0.5, true);  // half a second: not yet an event
  CHECK(w.events().empty());
  CHECK(w.counted_now().empty());
  run(2, false);
  run(1.5, true);  // a new onset, held 1.4 s: an event
  REQUIRE(w.events().size() == 1);
  CHECK(w.counted_now().size() == 1);
  run(0.4, false);  // a break shorter than break_s: still the same line
  run(1, true);
  CHECK(w.events().size() == 1);
  run(0.1, false, {7});  // robot 7 was never in it: no follow-up
  CHECK(w.side_push_events() == 0);
  run(5, false);
  run(0.1, false, {2});  // r3, 5 s after the line ended: within 10 s
  CHECK(w.side_push_events() == 1);
  run(1.5, true);  // a second line, then a side-push of one of its robots 11 s after its end
  run(11, false);
  run(0.1, false, {1});
  w.finish();
  REQUIRE(w.events().size() == 2);
  CHECK(w.events()[0].side_push);
  CHECK(!w.events()[1].side_push);
  CHECK(w.events()[0].robots == std::vector<std::size_t>{0, 1, 2, 3});
  CHECK(w.events()[0].end_s - w.events()[0].start_s == doctest::Approx(2.8));  // 2.6 s to 5.4 s, the break within
  CHECK(w.held_s() == doctest::Approx(2.8 + 1.4));
}

TEST_CASE("a run counts the line of robots that stand still, the same on any thread count") {
  const auto scen = load_scenario(std::string(SBS_SOURCE_DIR) + "/tests/scenarios/line-fixed.toml");
  run_options o;
  o.time_limit_s = 5;
  o.stop_at_success = false;
  o.watch_lines = true;
  o.keep_paths = true;
  std::vector<std::size_t> marked;
  o.on_lines = [&](const std::vector<line_chain>& now) { marked.push_back(now.size()); };
  const auto r = run_scenario(rules("stand-still.sbs"), scen, 1, o);
  CHECK(r.lines_watched);
  REQUIRE(r.line_events.size() == 1);
  const auto& e = r.line_events[0];
  CHECK(e.start_s == doctest::Approx(0.1));
  CHECK(e.end_s == doctest::Approx(5.0));
  CHECK(e.robots == std::vector<std::size_t>{0, 1, 2, 3});
  CHECK(!e.side_push);  // the rules have no side-push
  // Marked from the boundary at which it had held 1 s (1.1 s) to the end: 40 boundaries.
  REQUIRE(r.line_frames.size() == 40);
  CHECK(r.line_frames.front().time_s == doctest::Approx(1.1));
  CHECK(r.line_frames.front().chains == std::vector<line_chain>{{0, {0, 1, 2, 3}}});
  REQUIRE(marked.size() == 50);
  CHECK(marked[9] == 0);
  CHECK(marked[10] == 1);

  // An action named side-push, selected by every robot at its first cycle: followed.
  const auto s = run_scenario(rules("stand-side-push.sbs"), scen, 1, o);
  REQUIRE(s.line_events.size() == 1);
  CHECK(s.line_events[0].side_push);
  // The same with another name for the side-push: not followed.
  auto renamed = scen;
  renamed.line.side_push_action = "step-aside";
  CHECK(!run_scenario(rules("stand-side-push.sbs"), renamed, 1, o).line_events[0].side_push);

  // Threads do not change the count; watching does not change the run.
  auto paper = compile_file(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  REQUIRE(paper.rules);
  auto s3 = load_scenario(std::string(SBS_SOURCE_DIR) + "/sim/scenarios/s3.toml");
  run_options p;
  p.time_limit_s = 30;
  p.keep_paths = true;
  p.watch_lines = true;
  const auto one = run_scenario(*paper.rules, s3, 5, p);
  p.threads = 2;
  const auto two = run_scenario(*paper.rules, s3, 5, p);
  p.watch_lines = false;
  const auto unwatched = run_scenario(*paper.rules, s3, 5, p);
  CHECK(one.line_events.size() == two.line_events.size());
  CHECK(one.line_frames.size() == two.line_frames.size());
  CHECK(!unwatched.lines_watched);
  REQUIRE(one.robot_paths.size() == unwatched.robot_paths.size());
  for (std::size_t i = 0; i < one.robot_paths.size(); ++i) {
    REQUIRE(one.robot_paths[i].size() == unwatched.robot_paths[i].size());
    CHECK(one.robot_paths[i].back().where.x_mm == unwatched.robot_paths[i].back().where.x_mm);
    CHECK(one.robot_paths[i].back().where.y_mm == unwatched.robot_paths[i].back().where.y_mm);
  }
}
