// The one search for scenarios, rule files and robot models by name (sim/data_dir.*), as a
// user meets it: the build's sbs, and copies of it outside the clone (DIR/bin/sbs), one of them
// made to forget its clone (the compiled-in paths overwritten: a build whose clone is gone).
// Every command names a shipped scenario the same way (`e-puck/s1`); a name not found lists
// each folder looked in, in order. (The installed layout: script/install-test.)
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <doctest/doctest.h>

#include "runtime/robot_model_file.hpp"
#include "sim/data_dir.hpp"

namespace fs = std::filesystem;
using sbs::sim::data_kind;

namespace {
bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

/// Where `what` is in `s` (npos when not), for checks of order.
std::size_t at(const std::string& s, const std::string& what) { return s.find(what); }

fs::path scratch() {
  static const fs::path d = sbs_test::make_scratch_dir("sbs_data_dir");
  return d;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string paper() { return SBS_SOURCE_DIR + "/rules/yamada-saito.sbs"; }

/// A copy of the build's sbs as DIR/bin/sbs. With `forget_clone`, the clone and the prefix it
/// was configured with, compiled into it (sim/data_dir_paths.cpp), become folders that do not
/// exist: what a build whose clone was deleted is.
fs::path copy_sbs(const fs::path& dir, bool forget_clone) {
  std::string bytes = sbs_test::read_file(SBS_BINARY_DIR + "/sbs");
  if (forget_clone)
    for (const std::string mark : {"sbs-clone-dir=/", "sbs-configured-share=/"}) {
      auto from = bytes.find(mark);
      REQUIRE(from != std::string::npos);
      REQUIRE(bytes.find(mark, from + 1) == std::string::npos);
      from += mark.size() - 1;
      const auto end = bytes.find('\0', from);
      std::string gone = "/no-such-sbs-folder";
      gone.resize(end - from, 'x');  // the same length: "/no-s" for a short path
      bytes.replace(from, end - from, gone);
    }
  const fs::path exe = dir / "bin/sbs";
  write(exe, bytes);
  fs::permissions(exe, fs::perms::owner_all);
  return exe;
}

/// `SBS ARGS` from `cwd`, with neither $SBS_DATA_DIR nor $SBS_SCENARIOS unless `env` sets them.
sbs_test::cli_result run(const fs::path& sbs, const std::string& args, const fs::path& cwd, const std::string& env = "") {
  const fs::path out = scratch() / "out";
  fs::create_directories(out);
  return sbs_test::run_cli_at(sbs, args, out, "cd " + cwd.string() + " && env -u SBS_DATA_DIR -u SBS_SCENARIOS " + env + " ");
}

fs::path build_sbs() { return SBS_BINARY_DIR + "/sbs"; }

/// A rule file with a threshold in mm: `sbs check` notes its reading on each robot model.
std::string mm_rules() {
  const fs::path p = scratch() / "mm.sbs";
  write(p, "sensors { forward = 1 2 3 4 }\nstates { a = object(forward) }\n"
           "recognizer {\n  object-threshold = 20 mm\n}\n"
           "actions { go = drive(50 mm/s, 50 mm/s)  halt = stop() }\n"
           "situations { S1 = M -> A-1  S2 = not M -> A-1 }\n"
           "sbs A-1 { B-1: if a then halt }\ndefault go\n");
  return p.string();
}
}  // namespace

TEST_CASE("a copy of sbs outside the clone finds the clone's robot models and scenarios") {
  const fs::path home = scratch() / "copy";
  const fs::path sbs = copy_sbs(home, false);
  auto model = run(sbs, "check " + paper() + " --model e-puck", home);
  CAPTURE(model.err);
  CHECK(model.code == 0);
  auto scen = run(sbs, "run " + paper() + " --scenario s3 --time 0.2", home);
  CAPTURE(scen.err);
  CHECK(scen.out.rfind("scenario S3 seed 1: ", 0) == 0);
}

TEST_CASE("a copy of sbs whose clone is gone still has the khepera and the e-puck, built in") {
  const fs::path home = scratch() / "gone";
  const fs::path sbs = copy_sbs(home, true);
  // The default model of `run --robot`: the robot's device is what fails, not the model.
  auto robot = run(sbs, "run " + paper() + " --robot /dev/does-not-exist", home);
  CAPTURE(robot.err);
  CHECK(robot.code == 1);
  CHECK(has(robot.err, "cannot open: No such file or directory"));
  CHECK(!has(robot.err, "no robot model"));
  CHECK(run(sbs, "check " + paper() + " --model e-puck", home).code == 0);
  CHECK(run(sbs, "check " + paper() + " --model khepera", home).code == 0);
  // Plain check notes a threshold's reading on each model, the e-puck too.
  auto check = run(sbs, "check " + mm_rules(), home);
  CAPTURE(check.err);
  CHECK(check.code == 0);
  CHECK(has(check.err, "raw reading of 450 on the khepera"));
  CHECK(has(check.err, "raw reading of 613 on the e-puck"));
  // The clone's scenarios went with it: the note says where the name was looked for.
  auto scen = run(sbs, "run " + paper() + " --scenario s3", home);
  CHECK(scen.code == 2);
  CHECK(has(scen.err, "(the clone sbs was built from; no such folder)"));
}

TEST_CASE("a copy in PREFIX/bin uses PREFIX/share/sbs, before the clone") {
  const fs::path home = scratch() / "prefix";
  const fs::path sbs = copy_sbs(home, false);
  write(home / "share/sbs/scenarios/s1.toml",
        "include = \"" + SBS_SOURCE_DIR + "/sim/scenarios/s1.toml\"\nname = \"S1-installed\"\n");
  auto r = run(sbs, "run " + paper() + " --scenario s1 --time 0.2", "/");
  CAPTURE(r.err);
  CHECK(r.out.rfind("scenario S1-installed seed 1: ", 0) == 0);
}

TEST_CASE("a user's scenario outside the clone finds its model by name, in $SBS_DATA_DIR too") {
  const fs::path mine = scratch() / "user/arenas";
  const std::string s1 = "include = \"" + SBS_SOURCE_DIR + "/sim/scenarios/s1.toml\"\n";
  write(mine / "e-pucks.toml", s1 + "model = \"e-puck\"\nname = \"mine\"\n");
  write(mine / "my-bots.toml", s1 + "model = \"my-bot\"\nname = \"my-bots\"\n");
  const fs::path data = scratch() / "user-data";
  std::string epuck = sbs_test::read_file(SBS_SOURCE_DIR + "/robots/e-puck.toml");
  epuck.replace(epuck.find("name = \"e-puck\""), 15, "name = \"my-bot\"");
  write(data / "robots/my-bot.toml", epuck);
  for (const fs::path& sbs : {build_sbs(), copy_sbs(scratch() / "user-copy", true)}) {
    CAPTURE(sbs);
    auto e = run(sbs, "run " + paper() + " --scenario " + (mine / "e-pucks.toml").string() + " --time 0.2", "/tmp");
    CAPTURE(e.err);
    CHECK(e.out.rfind("scenario mine seed 1: ", 0) == 0);
    auto found = run(sbs, "run " + paper() + " --scenario " + (mine / "my-bots.toml").string() + " --time 0.2", "/tmp",
                     "SBS_DATA_DIR=" + data.string());
    CAPTURE(found.err);
    CHECK(found.out.rfind("scenario my-bots seed 1: ", 0) == 0);
    auto lost = run(sbs, "run " + paper() + " --scenario " + (mine / "my-bots.toml").string(), "/tmp");
    CHECK(lost.code == 1);
    CHECK(has(lost.err, "my-bots.toml:2:9: key 'model': no robot model 'my-bot'; looked for `my-bot.toml` in:\n  `" +
                            (mine / "robots").string() +
                            "` (the scenario's folder; no such folder), then robots/ in each folder above it\n"));
    CHECK(has(lost.err, "and among the robot models built into sbs: e-puck, khepera"));
  }
}

TEST_CASE("a shipped scenario in a subfolder is named the same way by every command") {
  const fs::path home = scratch();
  auto r = run(build_sbs(), "run " + paper() + " --scenario e-puck/s1 --time 0.2", home);
  CAPTURE(r.err);
  CHECK(r.out.rfind("scenario S1-e-puck seed 1: ", 0) == 0);
  auto upper = run(build_sbs(), "run " + paper() + " --scenario E-PUCK/S1 --time 0.2", home);
  CHECK(upper.out.rfind("scenario S1-e-puck seed 1: ", 0) == 0);
  auto emu = run(build_sbs(), "emulate --scenario e-puck/s1 --stop-on-eof", home);
  CAPTURE(emu.err);
  CHECK(emu.code == 0);
  CHECK(emu.out.rfind("/dev/pts/", 0) == 0);
  const fs::path json = scratch() / "e-puck.json";
  auto exp = run(build_sbs(),
                 "experiment " + paper() + " --scenarios e-puck --situation S1 --trials 1 --time 5 --jobs 1 --no-coverage --json " +
                     json.string(),
                 home);
  CAPTURE(exp.err);
  CHECK(exp.code != 2);
  CHECK(has(sbs_test::read_file(json.string()), "\"max_wheel_speed_mm_s\": 128.8"));  // the e-puck's, not the Khepera's
  // The studio takes the name from the same search: a broken scenario in $SBS_DATA_DIR is
  // found by its name and its error shown (before any port is opened).
  const fs::path data = scratch() / "studio-data";
  write(data / "scenarios/broken/s1.toml", "time_limit_s = \"soon\"\n");
  auto studio = run(build_sbs(), "studio " + paper() + " --scenario broken/s1 --port 0", home,
                    "SBS_DATA_DIR=" + data.string());
  CAPTURE(studio.err);
  CHECK(studio.code == 1);
  CHECK(has(studio.err, (data / "scenarios/broken/s1.toml").string() + ":1:"));
  CHECK(has(studio.err, "key 'time_limit_s'"));
}

TEST_CASE("a name not found lists each folder looked in, in order") {
  const fs::path home = scratch() / "order";
  const fs::path sbs = copy_sbs(home, true);
  const fs::path data = scratch() / "order-data", scen = scratch() / "order-scenarios";
  fs::create_directories(data / "robots");
  fs::create_directories(scen);
  const std::string env = "SBS_DATA_DIR=" + data.string() + " SBS_SCENARIOS=" + scen.string();
  auto m = run(sbs, "check " + paper() + " --model nosuch", home, env);
  CAPTURE(m.err);
  CHECK(m.code == 2);
  CHECK(has(m.err, "sbs check: --model: no robot model 'nosuch' (give a model's name or a .toml file); "
                   "looked for `nosuch.toml` in:\n"));
  const auto a = at(m.err, "\n  `" + (data / "robots").string() + "` ($SBS_DATA_DIR)\n");
  const auto b = at(m.err, "\n  `" + (home / "share/sbs/robots").string() + "` (the prefix sbs is installed in; no such folder)\n");
  const auto c = at(m.err, "/robots` (the clone sbs was built from; no such folder)\n");
  const auto d = at(m.err, "/robots` (the prefix configured at build time; no such folder)\n");
  const auto e = at(m.err, "\n  and among the robot models built into sbs: e-puck, khepera");
  CHECK(a < b);
  CHECK(b < c);
  CHECK(c < d);
  CHECK(d < e);
  CHECK(e != std::string::npos);
  auto s = run(sbs, "run " + paper() + " --scenario S9", home, env);
  CAPTURE(s.err);
  CHECK(s.code == 2);
  CHECK(has(s.err, "note: `S9` is not a file, nor a shipped scenario; looked for `s9.toml` in:\n  `" + scen.string() +
                       "` ($SBS_SCENARIOS)\n  `" + (data / "scenarios").string() + "` ($SBS_DATA_DIR; no such folder)\n  `" +
                       (home / "share/sbs/scenarios").string() + "` (the prefix sbs is installed in; no such folder)\n"));
  CHECK(has(s.err, "/sim/scenarios` (the clone sbs was built from; no such folder)\n"));
}

TEST_CASE("the search in the library: SBS_DATA_DIR first, then the clone, names not paths") {
  const fs::path root = scratch() / "lib-data";
  for (auto p : {"scenarios/s3.toml", "scenarios/eight-robots/s2.toml", "rules/yamada-saito.sbs"}) write(root / p, "# test\n");
  ::setenv("SBS_DATA_DIR", root.c_str(), 1);
  ::unsetenv("SBS_SCENARIOS");
  const auto scen = sbs::sim::data_folders(data_kind::scenarios), rules = sbs::sim::data_folders(data_kind::rules);
  REQUIRE(scen.size() >= 2);
  CHECK(scen[0].dir == root / "scenarios");
  CHECK(scen[0].why == "$SBS_DATA_DIR");
  CHECK(scen[1].dir == fs::path(SBS_SOURCE_DIR) / "sim/scenarios");  // the test is no PREFIX/bin/sbs
  CHECK(scen[1].why == "the clone sbs was built from");
  CHECK(find_data_file(scen, "s3", data_kind::scenarios) == root / "scenarios/s3.toml");
  CHECK(find_data_file(scen, "S3.toml", data_kind::scenarios) == root / "scenarios/s3.toml");
  CHECK(find_data_file(scen, "eight-robots/s2", data_kind::scenarios) == root / "scenarios/eight-robots/s2.toml");
  CHECK(find_data_file(scen, "s1", data_kind::scenarios) == fs::path(SBS_SOURCE_DIR) / "sim/scenarios/s1.toml");
  CHECK(find_data_file(scen, "e-puck/s1", data_kind::scenarios) == fs::path(SBS_SOURCE_DIR) / "sim/scenarios/e-puck/s1.toml");
  CHECK(find_data_subfolder(scen, "e-puck") == fs::path(SBS_SOURCE_DIR) / "sim/scenarios/e-puck");
  CHECK(find_data_file(rules, "yamada-saito", data_kind::rules) == root / "rules/yamada-saito.sbs");
  CHECK(find_data_file(rules, "s1", data_kind::rules).empty());  // a scenario is no rule file
  CHECK(find_data_file(scen, "s9", data_kind::scenarios).empty());
  CHECK(find_data_file(scen, "", data_kind::scenarios).empty());
  CHECK(find_data_file(scen, "../rules/yamada-saito.sbs", data_kind::scenarios).empty());
  CHECK(find_data_file(scen, (root / "scenarios/s3").string(), data_kind::scenarios).empty());  // names, not paths
  CHECK(find_data_subfolder(scen, "..").empty());
  // The built-in models are the shipped files as they were built.
  for (auto& m : sbs::sim::built_in_models())
    CHECK(m.text == sbs_test::read_file(SBS_SOURCE_DIR + "/robots/" + std::string(m.name) + ".toml"));
  CHECK(sbs::sim::find_robot_model("e-puck")->name == "e-puck");
  CHECK(!sbs::sim::find_robot_model("nosuch"));
  ::unsetenv("SBS_DATA_DIR");
}
