// `--model NAME|FILE` on sbs check, lint and table as a user runs them: thresholds in mm on each
// robot, speeds beyond a robot's top speed in text, JSON and SARIF, bad --model values.
#include <doctest/doctest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lang_test_util.hpp"

namespace {
using result = sbs::test::cli_result;
std::filesystem::path scratch_dir() { return sbs::test::scratch_dir("sbs_model_cli"); }
result sbs_run(const std::string& args) { return sbs::test::run_sbs(args, "sbs_model_cli"); }

std::string write(const std::string& name, const std::string& text) {
  auto p = scratch_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// A small file with proximity thresholds in mm (line 4 and 5) and a 300 mm/s drive (line 7).
std::string mm_file(const std::string& presence = "50 mm") {
  return write("mm-" + std::to_string(presence.size()) + presence.substr(0, 2) + ".sbs",
               "sensors { forward = 1 2 3 4 }\n"
               "states { a = object(forward) }\n"
               "recognizer {\n"
               "  object-threshold = 20 mm\n"
               "  presence-threshold = " + presence + "\n"
               "}\n"
               "actions { go = drive(300 mm/s, 300 mm/s)  halt = stop() }\n"
               "situations { S1 = M -> A-1  S2 = not M -> A-1 }\n"
               "sbs A-1 { B-1: if a then halt }\n"
               "default go\n");
}
bool has(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }
}  // namespace

TEST_CASE("sbs check: each mm threshold on each shipped model, or on --model's") {
  const auto f = mm_file();
  auto all = sbs_run("check " + f);
  CHECK(all.code == 0);
  CHECK(all.out.empty());
  CHECK(has(all.err, f + ":4:22: note: `object-threshold = 20 mm` is a raw reading of 450 on the khepera"));
  CHECK(has(all.err, f + ":4:22: note: `object-threshold = 20 mm` is a raw reading of 613 on the e-puck"));
  CHECK(has(all.err, f + ":5:24: note: `presence-threshold = 50 mm` is a raw reading of 150 on the khepera"));
  CHECK(has(all.err, "raw reading of 31 on the e-puck"));
  CHECK(has(all.err, "[proximity-level]"));
  auto one = sbs_run("check " + f + " --model e-puck");
  CHECK(one.code == 0);
  CHECK(has(one.err, "613 on the e-puck"));
  CHECK_FALSE(has(one.err, "khepera"));
  auto by_file = sbs_run("check " + f + " --model " + std::string(SBS_SOURCE_DIR) + "/robots/khepera.toml");
  CHECK(by_file.code == 0);
  CHECK(has(by_file.err, "450 on the khepera"));
  // The paper's file (raw numbers) prints nothing, as before.
  auto paper = sbs_run("check " + sbs::test::paper_path() + " --model e-puck");
  CHECK(paper.code == 0);
  CHECK(paper.err.empty());
}

TEST_CASE("sbs check: a distance beyond a curve: a warning on a shipped model, an error on --model's") {
  const auto f = mm_file("80 mm");  // the Khepera reads 100 at 80 mm, the e-puck 0 from 70 mm
  auto all = sbs_run("check " + f);
  CHECK(all.code == 0);
  CHECK(has(all.err, f + ":5:24: warning: `presence-threshold = 80 mm` is beyond the e-puck's proximity curve, which reads 0 from 70 mm"));
  CHECK(has(all.err, "[proximity-range]"));
  CHECK(has(all.err, "raw reading of 100 on the khepera"));
  auto epuck = sbs_run("check " + f + " --model e-puck");
  CHECK(epuck.code == 1);
  CHECK(has(epuck.err, f + ":5:24: error: `presence-threshold = 80 mm` is beyond the e-puck's"));
  CHECK(sbs_run("check " + f + " --model khepera").code == 0);
  // lint on that robot: the same error.
  auto lint = sbs_run("lint " + f + " --model e-puck");
  CHECK(lint.code == 1);
  CHECK(has(lint.err, f + ":5:24: error: "));
}

TEST_CASE("--model: a name that is no model is usage (2), a broken model file is an error (1)") {
  const auto f = mm_file();
  for (const char* cmd : {"check", "lint", "table"}) {
    CAPTURE(cmd);
    auto none = sbs_run(std::string(cmd) + " " + f + " --model nosuch");
    CHECK(none.code == 2);
    CHECK(has(none.err, std::string("sbs ") + cmd + ": --model: no robot model 'nosuch'"));
    auto missing = sbs_run(std::string(cmd) + " " + f + " --model " + (scratch_dir() / "missing.toml").string());
    CHECK(missing.code == 2);
    CHECK(has(missing.err, "missing.toml"));
  }
  const auto bad = write("bad.toml", "name = \"bad\"\n[body]\ndiameter_mm = \"wide\"\n");
  auto broken = sbs_run("check " + f + " --model " + bad);
  CHECK(broken.code == 1);
  CHECK(has(broken.err, bad + ":"));
  CHECK(sbs_run("lint " + f + " --model " + bad).code == 1);
}

TEST_CASE("sbs lint --model: speeds above the robot's top speed, in text, JSON and SARIF") {
  const auto paper = sbs::test::paper_path();
  // The Khepera (the default) runs the paper's 300 mm/s: no such warning.
  auto k = sbs_run("lint " + paper);
  CHECK(k.code == 0);
  CHECK_FALSE(has(k.err, "[speed-limit]"));
  auto e = sbs_run("lint " + paper + " --model e-puck");
  CHECK(e.code == 0);  // a warning
  CHECK(has(e.err, ": warning: `go-ahead` drives a wheel at 300 mm/s, above the e-puck's top speed of 128.8 mm/s: it runs at 128.8 mm/s there [speed-limit]"));
  CHECK(has(e.err, paper + ":"));
  CHECK(sbs_run("lint " + paper + " --model e-puck --werror").code == 1);
  // Every finding the Khepera's run had is still there, in file order.
  auto json = nlohmann::json::parse(sbs_run("lint " + paper + " --model e-puck --format json").out);
  auto base = nlohmann::json::parse(sbs_run("lint " + paper + " --format json").out);
  int speeds = 0, line = 0;
  for (auto& d : json["diagnostics"]) {
    CHECK(d["line"].get<int>() >= line);
    line = d["line"].get<int>();
    if (d["code"] != "speed-limit") continue;
    ++speeds;
    CHECK(d["severity"] == "warning");
    CHECK(d["file"] == paper);
    CHECK(d["line"].get<int>() > 0);
    CHECK(d["column"].get<int>() > 0);
    CHECK(has(d["message"].get<std::string>(), "128.8 mm/s"));
    CHECK(d["subject"].is_string());
  }
  CHECK(speeds > 0);
  CHECK(json["diagnostics"].size() == base["diagnostics"].size() + static_cast<std::size_t>(speeds));
  CHECK(json["coverage"] == base["coverage"]);
  auto sarif = nlohmann::json::parse(sbs_run("lint " + paper + " --model e-puck --format sarif").out);
  auto& run = sarif["runs"][0];
  int in_sarif = 0;
  for (auto& r : run["results"])
    if (r["ruleId"] == "speed-limit") {
      ++in_sarif;
      CHECK(r["level"] == "warning");
      CHECK(run["tool"]["driver"]["rules"][r["ruleIndex"].get<std::size_t>()]["id"] == "speed-limit");
      CHECK(r["locations"][0]["physicalLocation"]["region"]["startLine"].get<int>() > 0);
    }
  CHECK(in_sarif == speeds);
}

TEST_CASE("sbs lint and check: a raw threshold no reading reaches, with its place, in text, JSON and SARIF") {
  const auto f = write("unreachable.sbs",
                       "sensors { forward = 1 2 3 4 }\n"
                       "states { a = object(forward) }\n"
                       "recognizer {\n"
                       "  object-threshold = 99999\n"
                       "}\n"
                       "actions { go = drive(100 mm/s, 100 mm/s) }\n"
                       "situations { S1 = M -> A-1  S2 = not M -> A-1 }\n"
                       "sbs A-1 { B-1: if a then go }\n"
                       "default go\n");
  auto t = sbs_run("lint " + f);
  CHECK(t.code == 0);  // a warning
  CHECK(has(t.err, f + ":4:22: warning: `object-threshold = 99999` is above the khepera's largest reading, 1023"));
  CHECK(has(t.err, "[sensor-range]"));
  CHECK(sbs_run("lint " + f + " --werror").code == 1);
  auto j = nlohmann::json::parse(sbs_run("lint " + f + " --format json").out);
  int found = 0;
  for (auto& d : j["diagnostics"])
    if (d["code"] == "sensor-range") {
      ++found;
      CHECK(d["line"] == 4);
      CHECK(d["column"] == 22);
      CHECK(d["subject"] == "object-threshold");
    }
  CHECK(found == 1);
  auto sarif = nlohmann::json::parse(sbs_run("lint " + f + " --format sarif").out);
  auto& run = sarif["runs"][0];
  found = 0;
  for (auto& r : run["results"])
    if (r["ruleId"] == "sensor-range") {
      ++found;
      CHECK(run["tool"]["driver"]["rules"][r["ruleIndex"].get<std::size_t>()]["id"] == "sensor-range");
      CHECK(r["locations"][0]["physicalLocation"]["region"]["startLine"] == 4);
    }
  CHECK(found == 1);
  // The e-puck's 4095 is no nearer; check says it for each shipped model.
  CHECK(has(sbs_run("lint " + f + " --model e-puck").err, "above the e-puck's largest reading, 4095"));
  auto c = sbs_run("check " + f);
  CHECK(has(c.err, "khepera's largest reading, 1023"));
  CHECK(has(c.err, "e-puck's largest reading, 4095"));
}

TEST_CASE("sbs table: thresholds in mm, with --model their raw values; raw files as before") {
  const auto f = mm_file();
  auto t = sbs_run("table " + f);
  CHECK(t.code == 0);
  CHECK(t.out.find("recognizer thresholds in mm (--model shows a robot's raw readings):\n"
                   "  object-threshold = 20 mm\n  presence-threshold = 50 mm\n\nsbs A-1") == 0);
  auto e = sbs_run("table " + f + " --model e-puck");
  CHECK(has(e.out, "  object-threshold = 20 mm (e-puck: 613)\n  presence-threshold = 50 mm (e-puck: 31)\n"));
  auto j = nlohmann::json::parse(sbs_run("table " + f + " --model khepera --format json").out);
  REQUIRE(j["thresholds"].size() == 2);
  CHECK(j["thresholds"][0]["parameter"] == "object-threshold");
  CHECK(j["thresholds"][0]["mm"] == 20);
  CHECK(j["thresholds"][0]["raw"] == 450);
  CHECK(j["thresholds"][0]["model"] == "khepera");
  // A file without mm: no thresholds block, whatever the model.
  auto paper = sbs_run("table " + sbs::test::paper_path());
  CHECK(paper.out.find("sbs SBS-1") == 0);
  CHECK(sbs_run("table " + sbs::test::paper_path() + " --model e-puck").out == paper.out);
  CHECK_FALSE(nlohmann::json::parse(sbs_run("table " + sbs::test::paper_path() + " --format json").out).contains("thresholds"));
}
