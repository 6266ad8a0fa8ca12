// `sbs check`, `sbs table`, `sbs explain` as a user runs them: exit codes, output shapes.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lang_test_util.hpp"

namespace {
using result = sbs::test::cli_result;
std::filesystem::path scratch_dir() { return sbs::test::scratch_dir("sbs_lang_cli"); }
result sbs_run(const std::string& args) { return sbs::test::run_sbs(args, "sbs_lang_cli"); }
std::string paper() { return sbs::test::paper_path(); }
std::string golden(const std::string& name) {
  return std::string(SBS_SOURCE_DIR) + "/tests/golden/" + name;
}
}  // namespace

TEST_CASE("sbs check: 0 on the paper, 1 on errors (GCC style on stderr), 2 on usage") {
  auto ok = sbs_run("check " + paper());
  CHECK(ok.code == 0);
  CHECK(ok.err.empty());
  CHECK(ok.out.empty());
  auto bad = sbs_run("check " + paper() + " " + golden("unknown-names.sbs"));
  CHECK(bad.code == 1);
  CHECK(bad.err.find(golden("unknown-names.sbs") + ":") == 0);
  CHECK(bad.err.find(": error: ") != std::string::npos);
  CHECK(bad.err.find("^\n") != std::string::npos);
  CHECK(sbs_run("check /nonexistent.sbs").code == 2);
  CHECK(sbs_run("check --frobnicate " + paper()).code == 2);
  CHECK(sbs_run("check").code == 2);
}

TEST_CASE("sbs check: push-group naming no group is an error at file:line:col, with did-you-mean") {
  auto text = sbs::test::read_text(paper());
  text.replace(text.find("  right   = 5\n"), 14, "  right   = 5\n  front = 1 2 3 4\n");
  auto with = [&](const std::string& group) {
    auto t = text;
    t.replace(t.find("  cycle = 100 ms\n"), 17, "  cycle = 100 ms\n  push-group = " + group + "\n");
    auto path = (std::filesystem::temp_directory_path() / ("sbs_push_group_" + group + ".sbs")).string();
    std::ofstream(path, std::ios::binary) << t;
    return path;
  };
  auto line = std::to_string(std::count(text.begin(), text.begin() + text.find("  cycle = 100 ms\n"), '\n') + 2);
  auto good = with("front");
  CHECK(sbs_run("check " + good).code == 0);
  auto bad_path = with("frnt");
  auto bad = sbs_run("check " + bad_path);
  CHECK(bad.code == 1);
  CHECK(bad.err.find(bad_path + ":" + line + ":16: error: unknown sensor group `frnt`; did you mean `front`?") == 0);
  std::remove(good.c_str());
  std::remove(bad_path.c_str());
}

TEST_CASE("sbs table: text, csv, json; one set or all") {
  auto t = sbs_run("table " + paper() + " --set SBS-2");
  CHECK(t.code == 0);
  CHECK(t.out.find("sbs SBS-2") == 0);
  CHECK(t.out.find("-> B-8 -> turn-right") != std::string::npos);
  auto all = sbs_run("table " + paper());
  CHECK(all.out.find("sbs SBS-4") != std::string::npos);
  auto csv = sbs_run("table " + paper() + " --set SBS-1 --format csv");
  CHECK(csv.code == 0);
  CHECK(csv.out.find("set,behavior,action,conditions\n") == 0);
  CHECK(csv.out.find("SBS-1,B-3,push-clockwise,") != std::string::npos);
  auto js = sbs_run("table " + paper() + " --format json");
  REQUIRE(js.code == 0);
  auto j = nlohmann::json::parse(js.out);
  REQUIRE(j["sets"].size() == 4);
  CHECK(j["sets"][2]["name"] == "SBS-3");
  CHECK(j["sets"][2]["members"].size() == 15);
  CHECK(j["sets"][2]["members"][0]["id"] == "B-1");
  CHECK(j["sets"][2]["rows"].size() > 0);
  CHECK(sbs_run("table " + paper() + " --set SBS-9").code == 2);
  CHECK(sbs_run("table " + paper() + " --format xml").code == 2);
  CHECK(sbs_run("table " + golden("unknown-names.sbs")).code == 1);
}

TEST_CASE("sbs explain --format json: feasible, winner, action, applicable (ranked)") {
  auto r = sbs_run("explain " + paper() + " --set SBS-2 --state forward-object,forward-light,left-object --format json");
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["feasible"] == true);
  CHECK(j["winner"] == "B-8");
  CHECK(j["action"] == "turn-right");
  CHECK(j["applicable"] == nlohmann::json::array({"B-8", "B-4"}));

  auto none = nlohmann::json::parse(
      sbs_run("explain " + paper() + " --set SBS-1 --state left-object,no-light --format json").out);
  CHECK(none["winner"].is_null());
  CHECK(none["action"] == "go-ahead");
  CHECK(none["applicable"].empty());

  auto inf = nlohmann::json::parse(
      sbs_run("explain " + paper() + " --set SBS-1 --state forward-light,left-light --format json").out);
  CHECK(inf["feasible"] == false);
}

TEST_CASE("sbs explain text: why each other behavior lost; infeasible states said") {
  auto r = sbs_run("explain " + paper() +
                   " --set SBS-3 --state forward-object,forward-robot,forward-light,back-robot-leaving");
  REQUIRE(r.code == 0);
  // B-4, B-16, B-17, B-19 all have 2 propositions: B-4 wins by number; B-14 has 1.
  CHECK(r.out.find("B-19") != std::string::npos);
  CHECK(r.out.find("loses to B-4: same number of propositions (2) but a larger number (17 > 4)") != std::string::npos);
  CHECK(r.out.find("loses to B-4: fewer propositions (1 < 2)") != std::string::npos);  // B-14
  CHECK(r.out.find("winner: B-4 -> push-straight") != std::string::npos);
  auto inf = sbs_run("explain " + paper() + " --set SBS-1 --state forward-object");
  CHECK(inf.out.find("infeasible") != std::string::npos);
  CHECK(sbs_run("explain " + paper() + " --set SBS-1 --state forwrd-object").code == 2);
  CHECK(sbs_run("explain " + paper() + " --set SBS-1 --state forwrd-object").err.find("did you mean `forward-object`") != std::string::npos);
  CHECK(sbs_run("explain " + paper() + " --state forward-object").code == 2);
}

namespace {
// A copy of the paper's file under the temp dir with `from` replaced by `to`.
std::string paper_copy(const std::string& name, const std::string& from = "", const std::string& to = "") {
  auto text = sbs::test::read_text(paper());
  if (!from.empty()) {
    auto at = text.find(from);
    REQUIRE_MESSAGE(at != std::string::npos, from);
    text.replace(at, from.size(), to);
  }
  auto path = (scratch_dir() / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}
}  // namespace

TEST_CASE("sbs diff: changed definitions are reported and exit 1; 0 only when nothing differs") {
  auto same = sbs_run("diff " + paper() + " " + paper_copy("sbs_diff_same.sbs"));
  CHECK(same.code == 0);
  CHECK(same.out.empty());
  auto act = sbs_run("diff " + paper() + " " +
                     paper_copy("sbs_diff_action.sbs", "then turn(180 deg)", "then turn(90 deg)"));
  CHECK(act.code == 1);
  CHECK(act.out == "action direction-change: stop() for 300 ms then turn(180 deg) -> "
                   "stop() for 300 ms then turn(90 deg)\n");
  auto par = sbs_run("diff " + paper() + " " + paper_copy("sbs_diff_param.sbs", "t_M   = 300 s", "t_M   = 60 s") +
                     " --format json");
  CHECK(par.code == 1);
  auto j = nlohmann::json::parse(par.out);
  CHECK(j["changed"] == true);
  REQUIRE(j["definitions"].size() == 1);
  CHECK(j["definitions"][0] == nlohmann::json{{"kind", "parameter"}, {"name", "t_M"}, {"before", "300 s"}, {"after", "60 s"}});
}

TEST_CASE("sbs diff on a file with errors: its diagnostics with the source line, exit 1") {
  auto bad = paper_copy("sbs_diff_bad.sbs", "default go-ahead", "default go-ahed");
  auto r = sbs_run("diff " + paper() + " " + bad);
  CHECK(r.code == 1);
  CHECK(r.err.find("unknown action `go-ahed`") != std::string::npos);
  CHECK(r.err.find("default go-ahed\n") != std::string::npos);  // the source line is echoed
  CHECK(sbs_run("diff " + paper() + " /nonexistent.sbs").code == 2);
}

TEST_CASE("sbs fmt --check: every shipped rule file is in the canonical layout; a messy one is named, exit 1") {
  for (auto& e : std::filesystem::directory_iterator(std::string(SBS_SOURCE_DIR) + "/rules")) {
    if (e.path().extension() != ".sbs") continue;
    CAPTURE(e.path().string());
    auto r = sbs_run("fmt --check " + e.path().string());
    CHECK(r.code == 0);
    CHECK(r.out.empty());
  }
  auto messy = (scratch_dir() / "sbs_fmt_messy.sbs").string();
  std::filesystem::copy_file(std::string(SBS_SOURCE_DIR) + "/tests/fmt/messy-sections.in.sbs", messy,
                             std::filesystem::copy_options::overwrite_existing);
  auto before = sbs::test::read_text(messy);
  auto r = sbs_run("fmt --check " + messy);
  CHECK(r.code == 1);
  CHECK(r.out == messy + "\n");
  CHECK(sbs::test::read_text(messy) == before);  // --check writes nothing
  CHECK(sbs_run("fmt " + messy).code == 0);
  CHECK(sbs::test::read_text(messy) ==
        sbs::test::read_text(std::string(SBS_SOURCE_DIR) + "/tests/fmt/messy-sections.out.sbs"));
  CHECK(sbs_run("fmt --check " + messy).code == 0);
}

TEST_CASE("the version comes from CMake's project(VERSION), everywhere it is printed, with the commit") {
  auto cmake = sbs::test::read_text(std::string(SBS_SOURCE_DIR) + "/CMakeLists.txt");
  auto at = cmake.find("VERSION ", cmake.find("project("));
  REQUIRE(at != std::string::npos);
  auto version = cmake.substr(at + 8, cmake.find_first_of(")\n ", at + 8) - (at + 8));
  // The commit the tree is at, as git gives it ("unknown" where it gives none): what --version says.
  auto commit_file = scratch_dir() / "commit.txt";
  std::string git = "git -C " + std::string(SBS_SOURCE_DIR) + " rev-parse --short=12 HEAD >" + commit_file.string() + " 2>/dev/null";
  std::string commit = std::system(git.c_str()) == 0 ? sbs::test::read_text(commit_file.string()) : "unknown\n";
  if (commit.empty()) commit = "unknown\n";
  commit.pop_back();
  CHECK(commit.size() >= 7);
  CHECK(sbs_run("--version").out == "sbs " + version + " (commit " + commit + ")\n");
  CHECK(sbs_run("version").out == "sbs " + version + " (commit " + commit + ")\n");
  auto sarif = sbs_run("lint --format sarif " + paper());
  auto j = nlohmann::json::parse(sarif.out);
  CHECK(j["runs"][0]["tool"]["driver"]["version"] == version);
}

TEST_CASE("the build's commit file: the checkout's commit, \"unknown\" outside one, rewritten only on a change") {
  auto dir = scratch_dir() / "not_a_checkout";
  std::filesystem::create_directories(dir);
  auto out = scratch_dir() / "commit.cpp";
  std::filesystem::remove(out);
  auto generate = [&](const std::filesystem::path& source) {
    std::string cmd = "cmake -DSOURCE_DIR=" + source.string() + " -DOUT=" + out.string() + " -P " +
                      std::string(SBS_SOURCE_DIR) + "/cmake/build_commit.cmake";
    return std::system(cmd.c_str());
  };
  // /tmp is no git checkout (a folder inside one is not the checkout either).
  REQUIRE(generate(dir) == 0);
  CHECK(sbs::test::read_text(out.string()).find("build_commit = \"unknown\";") != std::string::npos);
  auto written = std::filesystem::last_write_time(out);
  std::filesystem::last_write_time(out, written - std::chrono::hours(1));
  REQUIRE(generate(dir) == 0);  // same commit: the file is left alone, so nothing recompiles
  CHECK(std::filesystem::last_write_time(out) == written - std::chrono::hours(1));
  REQUIRE(generate(std::filesystem::path(SBS_SOURCE_DIR) / "lang") == 0);  // a folder of the checkout
  CHECK(sbs::test::read_text(out.string()).find("build_commit = \"unknown\";") != std::string::npos);
}

TEST_CASE("fmt and lint read files through the one reader: a directory is said to be one, exit 2") {
  auto dir = std::filesystem::temp_directory_path().string();
  for (std::string cmd : {"fmt ", "lint "}) {
    auto r = sbs_run(cmd + dir);
    CHECK(r.code == 2);
    CHECK(r.err.find("is a directory") != std::string::npos);
  }
}
