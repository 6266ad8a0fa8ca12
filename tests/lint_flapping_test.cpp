// Flapping from runs (lang/lint_flapping.*, sbs lint --runs TRACES): situations that return
// within t_M more than N times and behaviors that alternate cycle by cycle for more than k
// cycles are found, with their robots, counts, inputs and states; runs that do not flap give
// nothing; the findings come out in text, JSON and SARIF, from files and folders of traces.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "lang/compile.hpp"
#include "lang/lint_flapping.hpp"
#include "lang/run_coverage.hpp"
#include "lang_test_util.hpp"

using namespace sbs;
namespace fs = std::filesystem;

namespace {

const compiled_rules& paper() {
  static const compiled_rules rules = [] {
    auto out = compile_file(test::paper_path());
    REQUIRE(out.rules);
    return std::move(*out.rules);
  }();
  return rules;
}

// A trace CSV of the paper's rules as `sbs run --trace` writes it (runtime/trace.hpp's columns);
// rows given as (time s, robot, x, y, situation, behavior, M, T, true states).
class trace_text {
 public:
  trace_text() {
    out_ << "time,robot,x,y,heading,situation,behavior,action,M,T";
    for (const auto& s : paper().model.states) out_ << ',' << s.name;
    out_ << ",selected,pause,command_left_mm_s,command_right_mm_s\n";
  }
  void row(double t, const std::string& robot, double x, double y, const std::string& sit, const std::string& beh,
           bool M, bool T, const std::set<std::string>& states = {}) {
    out_ << t << ',' << robot << ',' << x << ',' << y << ",0," << sit << ',' << beh << ",go-ahead," << M << ',' << T;
    for (const auto& s : paper().model.states) out_ << ',' << (states.count(s.name) ? 1 : 0);
    out_ << ",1,0,300,300\n";
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

// Robots r1 and r2 side by side (100 mm apart) for `seconds` at 1 row a second; each robot's
// situation at time t from `situation_at`, T set in S2 (the paper's S2 = M and T, S3 = M and not T).
std::string two_robots(double seconds, const std::function<std::string(double)>& situation_at) {
  trace_text tr;
  for (int t = 0; t < seconds; ++t)
    for (int r = 0; r < 2; ++r) {
      const std::string sit = situation_at(t);
      tr.row(t, r ? "r2" : "r1", 500 + 100 * r, 400, sit, "B-1", true, sit == "S2", {"forward-object"});
    }
  return tr.str();
}

diagnostics findings(const std::vector<std::string>& csvs, const flapping_options& o = {}) {
  std::vector<run_trace> traces;
  for (std::size_t i = 0; i < csvs.size(); ++i)
    traces.push_back(read_run_trace(csvs[i], paper(), "t" + std::to_string(i) + ".csv"));
  return flapping_diagnostics(paper(), traces, o);
}

}  // namespace

TEST_CASE("situations that return within t_M more than N times flap; longer stays and fewer returns do not") {
  // S3, then S2 for 40 s, back to S3 for 60 s, and again: a return every 50 s on average, each
  // stay far shorter than the paper's t_M = 300 s.
  auto flapping = [](double t) { return static_cast<int>(t) % 100 < 60 ? "S3" : "S2"; };
  const auto ds = findings({two_robots(1000, flapping)});
  REQUIRE(ds.size() == 1);
  const auto& d = ds[0];
  CHECK(d.code == "flapping");
  CHECK(d.severity == severity::warning);
  CHECK(d.subject == "S2");
  CHECK(d.pos.line == paper().model.situations[static_cast<std::size_t>(paper().model.find_situation("S2"))].pos.line);
  REQUIRE(d.notes.size() == 1);
  CHECK(d.notes[0].message == "S3 is declared here");
  INFO(d.message);
  // 19 changes each (S3 -> S2 at 60, 160, ..., 960; back at 100, ..., 900): 18 returns a robot.
  CHECK(d.message.find("2 robots") != std::string::npos);
  CHECK(d.message.find("r1 18 times, r2 18") != std::string::npos);
  CHECK(d.message.find("(36 in all; stays 40.0 to 60.0 s") != std::string::npos);
  CHECK(d.message.find("t_M (300 s)") != std::string::npos);
  // T is the input that flipped: rose into S2, fell into S3; the other robot was 100 mm away.
  CHECK(d.message.find("into S2 (20 changes): T rose at 20, another robot within 150 mm at 20") != std::string::npos);
  CHECK(d.message.find("into S3 (18 changes): T fell at 18") != std::string::npos);
  CHECK(d.message.find("holding forward-object") != std::string::npos);
  CHECK(d.message.find("M rose") == std::string::npos);

  // The same changes with stays of t_M or longer: no return is quick, nothing flaps.
  auto slow = [](double t) { return static_cast<int>(t) % 700 < 350 ? "S3" : "S2"; };
  CHECK(findings({two_robots(3000, slow)}).empty());
  // Each short stay between two changes is a return, either way: S3 -> S2 -> S3 -> S2 is two,
  // not more than N = 2; one more change makes three.
  auto twice = [](double t) { return t < 100 || (t >= 140 && t < 200) ? "S3" : "S2"; };
  CHECK(findings({two_robots(400, twice)}).empty());
  auto thrice = [](double t) { return t < 100 || (t >= 140 && t < 200) || t >= 240 ? "S3" : "S2"; };
  REQUIRE(findings({two_robots(400, thrice)}).size() == 1);
  CHECK(findings({two_robots(400, thrice)}, {3, 10, 150}).empty());
  // Robots far apart: none near at the changes.
  trace_text far;
  for (int t = 0; t < 400; ++t)
    for (int r = 0; r < 2; ++r)
      far.row(t, r ? "r2" : "r1", 100 + 800 * r, 400, thrice(t), "B-1", true, std::string(thrice(t)) == "S2");
  const auto apart = findings({far.str()});
  REQUIRE(apart.size() == 1);
  CHECK(apart[0].message.find("another robot within 150 mm at 0") != std::string::npos);
}

TEST_CASE("a batch's many flapping robots: the six that returned most are named, the rest counted") {
  auto flapping = [](double t) { return static_cast<int>(t) % 100 < 60 ? "S3" : "S2"; };
  auto fewer = [](double t) { return t < 500 && static_cast<int>(t) % 100 < 60 ? "S3" : t < 500 ? "S2" : "S3"; };
  // Eight robots: those of t0..t2 return 18 times, those of t3 only 4 times.
  const auto ds = findings({two_robots(1000, flapping), two_robots(1000, flapping), two_robots(1000, flapping),
                            two_robots(1000, fewer)});
  REQUIRE(ds.size() == 1);
  const auto& m = ds[0].message;
  INFO(m);
  CHECK(m.find("8 robots") != std::string::npos);
  CHECK(m.find("r1 (t0.csv) 18 times, r2 (t0.csv) 18, r1 (t1.csv) 18") != std::string::npos);
  CHECK(m.find("r2 (t2.csv) 18 and 2 more robots (") != std::string::npos);
  CHECK(m.find("t3.csv") == std::string::npos);
}

TEST_CASE("behaviors that alternate cycle by cycle for more than k cycles oscillate") {
  // r1 in S3 alternates B-14, B-15 for 12 cycles (more than k = 10) with forward-robot; r2 for
  // exactly 10 (not more); both in S3 for the whole run, so nothing flaps.
  trace_text tr;
  for (int q = 0; q < 40; ++q) {
    const double t = q * 0.1;
    tr.row(t, "r1", 100, 100, "S3", q >= 5 && q < 17 ? (q % 2 ? "B-15" : "B-14") : "B-1", true, false, {"forward-robot"});
    tr.row(t, "r2", 900, 100, "S3", q >= 5 && q < 15 ? (q % 2 ? "B-15" : "B-14") : "B-1", true, false);
  }
  const auto ds = findings({tr.str()});
  REQUIRE(ds.size() == 1);
  const auto& d = ds[0];
  CHECK(d.code == "oscillation");
  CHECK(d.subject == "B-14");
  CHECK(d.pos.line == paper().model.behaviors[static_cast<std::size_t>(paper().model.find_behavior("B-14"))].pos.line);
  INFO(d.message);
  CHECK(d.message.find("B-14 and B-15 alternate cycle by cycle") != std::string::npos);
  CHECK(d.message.find("1 time by r1 12 cycles") != std::string::npos);
  CHECK(d.message.find("r2") == std::string::npos);
  CHECK(d.message.find("r1 at 0.5 s") != std::string::npos);
  CHECK(d.message.find("in S3 (12 cycles)") != std::string::npos);
  CHECK(d.message.find("holding forward-robot (12 of 12)") != std::string::npos);
  CHECK(findings({tr.str()}, {2, 12, 150}).empty());  // not more than k = 12
  CHECK(findings({tr.str()}, {2, 9, 150}).size() == 1);  // r2's 10 now count too
  CHECK(findings({tr.str()}, {2, 9, 150})[0].message.find("2 times by r1 12 cycles, r2 10") != std::string::npos);
}

TEST_CASE("a trace that is not one of these rules' is refused with its place") {
  trace_text tr;
  tr.row(0, "r1", 1, 1, "S9", "B-1", true, false);
  CHECK_THROWS_WITH_AS(read_run_trace(tr.str(), paper(), "bad.csv"), doctest::Contains("bad.csv:2: situation 'S9'"), coverage_error);
  trace_text beh;
  beh.row(0, "r1", 1, 1, "S1", "B-99", true, false);
  CHECK_THROWS_WITH_AS(read_run_trace(beh.str(), paper(), "b.csv"), doctest::Contains("b.csv:2: behavior 'B-99'"), coverage_error);
  trace_text back;
  back.row(2, "r1", 1, 1, "S1", "B-1", true, false);
  back.row(1, "r1", 1, 1, "S1", "B-1", true, false);
  CHECK_THROWS_WITH_AS(read_run_trace(back.str(), paper(), "c.csv"), doctest::Contains("c.csv:3: time 1 s is before"), coverage_error);
  CHECK_THROWS_AS(read_run_trace("time,robot\n", paper(), "d.csv"), coverage_error);
}

TEST_CASE("sbs lint --runs: the paper's S3 run flaps between S2 and S3 on T, in text, JSON and SARIF") {
  const auto dir = sbs_test::make_scratch_dir("sbs_lint_flapping");
  const std::string rules = test::paper_path();
  // The paper's failing S3 trial (docs: 1800 s, four robots), its trace in a folder.
  fs::create_directories(dir / "runs");
  auto run = sbs_test::run_cli("run " + rules + " --scenario " + std::string(SBS_SOURCE_DIR) +
                                   "/sim/scenarios/s3.toml --seed 1 --trace " + (dir / "runs" / "s3-1.csv").string(),
                               dir);
  REQUIRE(run.code == 1);  // time up: the box is not at the goal
  auto text = sbs_test::run_cli("lint " + rules + " --runs " + (dir / "runs").string(), dir);
  CHECK(text.code == 0);  // warnings only
  INFO(text.err);
  CHECK(text.err.find("warning: S2 and S3 flap: 4 robots") != std::string::npos);
  CHECK(text.err.find("into S2") != std::string::npos);
  CHECK(text.err.find("T rose at") != std::string::npos);
  CHECK(text.err.find("[flapping]") != std::string::npos);
  CHECK(sbs_test::run_cli("lint " + rules + " --werror --runs " + (dir / "runs").string(), dir).code == 1);

  auto json = sbs_test::run_cli("lint " + rules + " --format json --runs " + (dir / "runs" / "s3-1.csv").string(), dir);
  REQUIRE(json.code == 0);
  auto j = nlohmann::json::parse(json.out);
  int flaps = 0;
  for (const auto& d : j["diagnostics"])
    if (d["code"] == "flapping") {
      ++flaps;
      CHECK(d["subject"] == "S2");
      CHECK(d["severity"] == "warning");
    }
  CHECK(flaps == 1);
  auto sarif = sbs_test::run_cli("lint " + rules + " --format sarif --runs " + (dir / "runs").string(), dir);
  REQUIRE(sarif.code == 0);
  auto s = nlohmann::json::parse(sarif.out);
  int results = 0;
  for (const auto& r : s["runs"][0]["results"]) results += r["ruleId"] == "flapping";
  CHECK(results == 1);

  // sbs explain --runs: the set's flapping situations (SBS-3 is S3's), none for SBS-1.
  auto explain3 = sbs_test::run_cli("explain " + rules + " --set SBS-3 --runs " + (dir / "runs").string(), dir);
  CHECK(explain3.code == 0);
  CHECK(explain3.out.find("flapping: S2 and S3 flap: 4 robots") != std::string::npos);
  auto explain1 = sbs_test::run_cli("explain " + rules + " --set SBS-1 --runs " + (dir / "runs").string(), dir);
  CHECK(explain1.code == 0);
  CHECK(explain1.out.find("flapping:") == std::string::npos);
  auto explain_json = sbs_test::run_cli("explain " + rules + " --set SBS-2 --format json --runs " + (dir / "runs").string(), dir);
  REQUIRE(explain_json.code == 0);
  auto ej = nlohmann::json::parse(explain_json.out);
  REQUIRE(ej["flapping"].size() == 1);
  CHECK(ej["flapping"][0]["code"] == "flapping");

  // A run that does not flap: 60 s of S1 from its fixed start, no finding of either kind.
  auto calm = sbs_test::run_cli("run " + rules + " --scenario " + std::string(SBS_SOURCE_DIR) +
                                    "/tests/scenarios/s1-fixed.toml --trace " + (dir / "s1.csv").string(),
                                dir);
  REQUIRE(fs::exists(dir / "s1.csv"));
  auto quiet = sbs_test::run_cli("lint " + rules + " --runs " + (dir / "s1.csv").string(), dir);
  CHECK(quiet.err.find("[flapping]") == std::string::npos);
  CHECK(quiet.err.find("[oscillation]") == std::string::npos);

  // A folder without runs, and the thresholds without --runs, are usage errors.
  fs::create_directories(dir / "empty");
  auto empty = sbs_test::run_cli("lint " + rules + " --runs " + (dir / "empty").string(), dir);
  CHECK(empty.code == 2);
  CHECK(empty.err.find("holds no trace (.csv) and no results (.json)") != std::string::npos);
  CHECK(sbs_test::run_cli("lint " + rules + " --flap-returns 3", dir).code == 2);
  CHECK(sbs_test::run_cli("lint " + rules + " --runs " + (dir / "s1.csv").string() + " --flap-cycles 1", dir).code == 2);
}

TEST_CASE("sbs lint --runs: an experiment's JSON names the S2/S3 flapping from its histories; S1 and old results do not") {
  const auto dir = sbs_test::make_scratch_dir("sbs_lint_flapping_batch");
  const std::string rules = test::paper_path();
  auto batch = [&](const std::string& situation, const fs::path& out) {
    auto r = sbs_test::run_cli("experiment " + rules + " --situation " + situation + " --trials 3 --seed 1 --json " + out.string(), dir);
    REQUIRE(fs::exists(out));
    std::ifstream in(out);
    return nlohmann::json::parse(in);
  };
  fs::create_directories(dir / "runs");
  const auto s3 = batch("S3", dir / "runs" / "s3.json");
  // Every trial record carries each robot's changes, the first at its first cycle.
  REQUIRE(s3["trial_results"].size() == 3);
  for (const auto& t : s3["trial_results"]) {
    REQUIRE(t.contains("changes"));
    CHECK(t["changes"].size() == 4);
    const auto r1 = t["changes"]["r1"].get<std::string>();  // "0.6 S4 265 -; 6.9 S3 290 h; ..."
    CHECK(r1.find(" S4 ") != std::string::npos);
  }
  auto text = sbs_test::run_cli("lint " + rules + " --runs " + (dir / "runs" / "s3.json").string(), dir);
  INFO(text.err);
  CHECK(text.code == 0);
  CHECK(text.err.find("warning: S2 and S3 flap: ") != std::string::npos);
  CHECK(text.err.find("(s3.json S3 #0)") != std::string::npos);
  // The input that flipped comes from the situations' definitions: S3 = M and not T, S2 = M and T.
  CHECK(text.err.find("into S2 (") != std::string::npos);
  CHECK(text.err.find("T rose at") != std::string::npos);
  CHECK(text.err.find("T fell at") != std::string::npos);
  CHECK(text.err.find("M rose") == std::string::npos);
  CHECK(text.err.find("another robot within 150 mm at") != std::string::npos);
  CHECK(text.err.find("at the heavy box at") != std::string::npos);
  CHECK(text.err.find("need traces (sbs run --trace)") != std::string::npos);
  // A folder of them reads the same; JSON output has the one S2/S3 finding (these trials also
  // have a robot that flaps between S1 and S4, its own finding).
  auto json = sbs_test::run_cli("lint " + rules + " --format json --runs " + (dir / "runs").string(), dir);
  REQUIRE(json.code == 0);
  const auto found = nlohmann::json::parse(json.out);
  int flaps = 0;
  for (const auto& d : found["diagnostics"])
    flaps += d["code"] == "flapping" && d["message"].get<std::string>().rfind("S2 and S3 flap", 0) == 0;
  CHECK(flaps == 1);

  // An S1 batch (one robot alone) does not flap.
  batch("S1", dir / "s1.json");
  auto quiet = sbs_test::run_cli("lint " + rules + " --runs " + (dir / "s1.json").string(), dir);
  CHECK(quiet.code == 0);
  CHECK(quiet.err.find("[flapping]") == std::string::npos);

  // Results of the older shape (no histories) are read for their coverage, with a note.
  auto old = s3;
  for (auto& t : old["trial_results"]) t.erase("changes");
  { std::ofstream(dir / "old.json") << old.dump(2) << "\n"; }
  auto older = sbs_test::run_cli("lint " + rules + " --runs " + (dir / "old.json").string(), dir);
  CHECK(older.code == 0);
  CHECK(older.err.find("holds no situation changes") != std::string::npos);
  CHECK(older.err.find("[flapping]") == std::string::npos);

  // A history that cannot be read is refused with its place.
  auto bad = s3;
  bad["trial_results"][1]["changes"]["r2"] = "0 S3 90";
  { std::ofstream(dir / "bad.json") << bad.dump(2) << "\n"; }
  auto refused = sbs_test::run_cli("lint " + rules + " --runs " + (dir / "bad.json").string(), dir);
  CHECK(refused.code == 2);
  CHECK(refused.err.find("trial S3 1: changes of 'r2': change '0 S3 90' is not 'TIME SITUATION NEAR BOX'") != std::string::npos);
}
