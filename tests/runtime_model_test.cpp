// The runtime's small contracts: the robot model's speed steps, trace headings in (-180, 180],
// and the rule watcher seeing a save by rename or a same-size edit that keeps the mtime.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "lang/compile.hpp"
#include "lang/csv.hpp"
#include "lang/run_coverage.hpp"
#include "runtime/angles.hpp"
#include "runtime/percepts.hpp"
#include "runtime/robot_model.hpp"
#include "runtime/rule_watcher.hpp"
#include "runtime/trace.hpp"

using namespace sbs;

namespace {
const std::string turn_rules = std::string(SBS_SOURCE_DIR) + "/tests/rules/turn-quarter.sbs";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}
// Sets the file's modification time (and access time) to `t`.
void set_mtime(const std::string& path, const timespec& t) {
  timespec both[2] = {t, t};
  REQUIRE(::utimensat(AT_FDCWD, path.c_str(), both, 0) == 0);
}
timespec mtime_of(const std::string& path) {
  struct stat st {};
  REQUIRE(::stat(path.c_str(), &st) == 0);
  return st.st_mtim;
}
}  // namespace

TEST_CASE("the Khepera model: 8 mm/s steps, 127 of them, sensors as docs/khepera.md's table") {
  robot_model k;
  CHECK(k.speed_step_mm_s == 8);
  CHECK(k.max_speed_steps() == 127);
  CHECK(k.speed_steps(1016) == 127);
  CHECK(k.speed_steps(-3.9) == 0);
  CHECK(k.speed_steps(-4.1) == -1);
  CHECK(k.sensors[0].facing_deg == 85);
  CHECK(k.sensors[6].x_mm == -26);
  CHECK(k.body_radius_mm() == 27.5);
}

TEST_CASE("headings are normalized to (-180, 180]") {
  CHECK(normalize_deg(1724) == doctest::Approx(-76));
  CHECK(normalize_deg(180) == 180);
  CHECK(normalize_deg(-180) == 180);
  CHECK(normalize_deg(540) == 180);
  CHECK(normalize_deg(-190) == doctest::Approx(170));
  CHECK(normalize_deg(0) == 0);
  CHECK(normalize_deg_rounded(-179.97, 1) == 180);  // printed "180.0", not "-180.0"

  auto out = compile_file(turn_rules);
  REQUIRE(out.rules);
  std::ostringstream csv;
  trace_writer w(csv, *out.rules);
  cycle_record rec;
  for (double h : {1724.0, -179.97, 359.0, -720.0}) w.write("r1", rec, *out.rules, trace_pose{1, 2, h});
  const std::string text = csv.str();
  csv_reader lines(text);
  std::vector<std::string> f;
  REQUIRE(lines.next(f));  // header
  std::vector<std::string> headings;
  while (lines.next(f)) headings.push_back(f.at(4));  // time,robot,x,y,heading,...
  CAPTURE(text);
  CHECK(headings == std::vector<std::string>{"-76.0", "180.0", "-1.0", "0.0"});
}

TEST_CASE("a trace of robots with hostile names reads back: one field a name, times exact") {
  auto out = compile_file(turn_rules);
  REQUIRE(out.rules);
  std::ostringstream csv;
  trace_writer w(csv, *out.rules);
  const std::vector<std::string> names = {"r,1 \"q\"\n", "\"", "plain"};
  cycle_record rec;
  rec.situation = 0;
  double t = 0;
  for (int i = 0; i < 597; ++i) t += 0.1;  // 59.70000000000058
  rec.time_s = t;
  for (const auto& n : names) w.write(n, rec, *out.rules, trace_pose{1, 2, 3});
  const std::string text = csv.str();
  CAPTURE(text);
  csv_reader r(text);
  std::vector<std::string> header, f;
  REQUIRE(r.next(header));
  CHECK(header.size() == 14 + out.rules->model.states.size());
  for (const auto& n : names) {
    REQUIRE(r.next(f));
    CHECK(f.size() == header.size());
    CHECK(f[1] == n);
    CHECK(f[0] == "59.7");
  }
  CHECK_FALSE(r.next(f));
  // What sbs lint --runs and sbs explain --runs read: every row counted, none refused.
  const auto c = coverage_from_trace(text, *out.rules, "t.csv");
  long cycles = 0;
  for (const auto& [set, states] : c.sets) cycles += c.set_cycles(set);
  CHECK(cycles == 3);
}

TEST_CASE("the rule watcher sees an atomic rename-save that keeps size and mtime") {
  const std::string path = std::string(SBS_BINARY_DIR) + "/tests/watch-rename.sbs";
  const std::string tmp = path + ".tmp";
  std::string text = slurp(turn_rules);
  write(path, text);
  const timespec t = mtime_of(path);
  rule_watcher wt(path);
  CHECK_FALSE(wt.poll());
  // An editor's save: a new file of the same length and (coarse clock) the same mtime,
  // renamed over the old one.
  auto at = text.rfind("turn(90 deg)");
  REQUIRE(at != std::string::npos);
  text.replace(at, 12, "turn(80 deg)");
  write(tmp, text);
  set_mtime(tmp, t);
  REQUIRE(std::rename(tmp.c_str(), path.c_str()) == 0);
  auto r = wt.poll();
  REQUIRE(r);
  REQUIRE(r->rules);
  CHECK(r->rules->model.actions[0].steps[0].angle_deg == 80);
  CHECK_FALSE(wt.poll());
  std::remove(path.c_str());
}

TEST_CASE("the rule watcher sees a same-size edit in place whose mtime did not move") {
  const std::string path = std::string(SBS_BINARY_DIR) + "/tests/watch-inplace.sbs";
  std::string text = slurp(turn_rules);
  write(path, text);
  const timespec t = mtime_of(path);
  rule_watcher wt(path);
  CHECK_FALSE(wt.poll());
  // Let the file system's coarse clock tick, so that the edit's ctime differs (the edit
  // happening within the same mtime tick is what set_mtime reproduces).
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  auto at = text.rfind("turn(90 deg)");
  text.replace(at, 12, "turn(70 deg)");
  write(path, text);
  set_mtime(path, t);
  auto r = wt.poll();
  REQUIRE(r);
  REQUIRE(r->rules);
  CHECK(r->rules->model.actions[0].steps[0].angle_deg == 70);
  std::remove(path.c_str());
}

TEST_CASE("T watches the group named by the recognizer parameter push-group (default forward)") {
  const std::string base = slurp(turn_rules);
  auto with = [&](const std::string& sensors, const std::string& param) {
    std::string t = base;
    t.replace(t.find("  forward = 1 2 3 4\n"), 20, sensors);
    t.replace(t.find("  cycle = 100 ms\n"), 17, "  cycle = 100 ms\n" + param);
    return compile_source(t, "push-group.sbs");
  };
  auto def = compile_file(turn_rules);
  REQUIRE(def.rules);
  CHECK(def.rules->model.params.push_group == "forward");
  CHECK(percepts::forward_sensors(def.rules->model) == std::vector<int>{1, 2, 3, 4});

  auto front = with("  forward = 1 2 3 4\n  front = 2 3\n", "  push-group = front\n");
  REQUIRE(front.rules);
  CHECK(front.rules->model.params.push_group == "front");
  CHECK(percepts::forward_sensors(front.rules->model) == std::vector<int>{2, 3});

  auto missing = with("  forward = 1 2 3 4\n", "  push-group = nose\n");
  CHECK_FALSE(missing.rules);
  REQUIRE_FALSE(missing.diagnostics.empty());
  CHECK(missing.diagnostics[0].message == "unknown sensor group `nose`");

  auto number = with("  forward = 1 2 3 4\n", "  push-group = 3\n");
  CHECK_FALSE(number.rules);
  auto word = with("  forward = 1 2 3 4\n", "  t_T = forward\n");
  CHECK_FALSE(word.rules);
}
