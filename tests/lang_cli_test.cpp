// `sbs check`, `sbs table`, `sbs explain` as a user runs them: exit codes, output shapes.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lang_test_util.hpp"

namespace {
struct result {
  int code;
  std::string out, err;
};

result sbs_run(const std::string& args) {
  auto dir = std::filesystem::temp_directory_path();
  auto out = (dir / "sbs_lang_cli_out.txt").string(), err = (dir / "sbs_lang_cli_err.txt").string();
  std::string cmd = std::string(SBS_BINARY_DIR) + "/sbs " + args + " >" + out + " 2>" + err;
  int status = std::system(cmd.c_str());
  int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return {code, sbs::test::read_text(out), sbs::test::read_text(err)};
}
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
