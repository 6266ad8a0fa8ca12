// Every subcommand's error paths, run as a user runs them: the real `sbs` binary, one row per
// mistake (bad flag, out-of-range number, missing or unreadable input, unwritable output, a
// full disk), each with the exit code of docs/commands.md and a piece of the message that names the flag
// or the file. Then lint, fmt, diff, experiment and merge as processes on good input.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

using result = sbs_test::cli_result;

std::string slurp(const fs::path& p) { return sbs_test::read_file(p.string()); }

// A scratch folder per test process (removed at exit), holding the fixtures.
const fs::path& scratch() {
  static const fs::path dir = [] {
    auto d = sbs_test::make_scratch_dir("sbs_cli_errors");
    fs::create_directories(d / "dir");
    std::ofstream(d / "empty.toml") << "";
    std::ofstream(d / "no-robots.toml") << "name = \"no robots\"\n[[boxes]]\nkind = \"light\"\n";
    std::ofstream(d / "no-boxes.toml") << "time_limit_s = 1\n[[robots]]\ncount = 1\n";
    std::ofstream(d / "not-json.json") << "this is not JSON\n";
    std::ofstream(d / "overlap.toml") << "[[robots]]\nx_mm = 500\ny_mm = 450\n[[robots]]\nx_mm = 520\ny_mm = 450\n"
                                         "[[boxes]]\nkind = \"light\"\nx_mm = 800\ny_mm = 450\n";
    // A box through the corner's walls: it was run, and "done" at 0.1 s.
    std::ofstream(d / "wall-box.toml") << "[[robots]]\n[[boxes]]\nx_mm = 1099\ny_mm = 899\nangle_deg = 45\n";
    return d;
  }();
  return dir;
}

// Replaces the fixture names in a row's arguments: PAPER, BAD, MISSING, DIR, TMP.
std::string expand(std::string s) {
  const std::vector<std::pair<std::string, std::string>> names{
      {"PAPER", std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs"},
      {"BAD", std::string(SBS_SOURCE_DIR) + "/tests/golden/unknown-names.sbs"},
      {"MISSING", (scratch() / "missing.sbs").string()},
      {"DIR", (scratch() / "dir").string()},
      {"TMP", scratch().string()},
  };
  for (auto& [k, v] : names)
    for (std::size_t at; (at = s.find(k)) != std::string::npos;) s.replace(at, k.size(), v);
  return s;
}

// FIFO in a row's arguments: a named pipe that `yes` feeds without end (a new one per row).
const fs::path& endless_fifo() {
  static const fs::path p = scratch() / "endless.fifo";
  return p;
}

result sbs(const std::string& args) {
  std::string line = expand(args), writer;
  if (auto at = line.find("FIFO"); at != std::string::npos) {
    fs::remove(endless_fifo());
    REQUIRE(::mkfifo(endless_fifo().c_str(), 0600) == 0);
    for (; at != std::string::npos; at = line.find("FIFO")) line.replace(at, 4, endless_fifo().string());
    // The open is inside timeout's bound too, and the writer holds none of the suite's output.
    writer = "(timeout -s KILL 120 sh -c 'exec yes >" + endless_fifo().string() + "' </dev/null >/dev/null 2>&1 &); ";
  }
  auto r = sbs_test::run_cli(line, scratch(), writer);
  if (!writer.empty()) {  // a writer still waiting for a reader (sbs never opened it) is let go
    int fd = ::open(endless_fifo().c_str(), O_RDONLY | O_NONBLOCK);
    if (fd >= 0) ::close(fd);
  }
  return r;
}

struct row {
  const char* args;
  int code;
  const char* err;  // a piece of stderr (fixture names expanded)
};

// No temporary of lang/output_file.hpp may be left beside an output after a failure.
bool temporaries_left() {
  for (auto& e : fs::recursive_directory_iterator(scratch()))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

void check_rows(const std::vector<row>& rows) {
  for (auto& r : rows) {
    auto got = sbs(r.args);
    std::string args = r.args;
    CAPTURE(args);
    CAPTURE(got.err);
    CHECK(got.code == r.code);
    CHECK(got.err.find(expand(r.err)) != std::string::npos);
    // never CLI11's own file text or a bare exception
    CHECK(got.err.find("File does not exist") == std::string::npos);
    CHECK(got.err.find("File is actually a directory") == std::string::npos);
    CHECK(got.err.find("stoi") == std::string::npos);
    CHECK(got.err.find("179769313486231570814527") == std::string::npos);  // DBL_MAX's digits
    // Every message ends its line: the shell prompt or the next message starts on a new one.
    if (!got.err.empty()) CHECK(got.err.back() == '\n');
    CHECK_FALSE(temporaries_left());
  }
}

}  // namespace

TEST_CASE("no subcommand, an unknown one: usage, exit 2") {
  check_rows({
      {"", 2, "subcommand"},
      {"frobnicate", 2, "subcommand"},
  });
}

TEST_CASE("check: bad flag, missing file, a directory, errors") {
  check_rows({
      {"check --frobnicate PAPER", 2, "--frobnicate"},
      {"check", 2, "FILE"},
      {"check MISSING", 2, "MISSING: error: cannot read `MISSING`: No such file or directory [file]"},
      {"check DIR", 2, "DIR: error: cannot read `DIR`: is a directory [file]"},
      {"check PAPER MISSING", 2, "[file]"},
      {"check BAD", 1, ": error: "},
  });
}

TEST_CASE("lint: bad flags and numbers, missing inputs") {
  check_rows({
      {"lint --frobnicate PAPER", 2, "--frobnicate"},
      {"lint PAPER --format xml", 2, "--format"},
      {"lint PAPER --max-cubes 0", 2, "--max-cubes: must be at least 1, got '0'"},
      {"lint PAPER --max-cubes -3", 2, "--max-cubes: must be at least 1"},
      {"lint PAPER --max-cubes x", 2, "--max-cubes: must be a whole number"},
      {"lint PAPER --budget nan", 2, "--budget: must be a number, got 'nan'"},
      {"lint PAPER --budget 0", 2, "--budget: must be from 0.001 to 86400, got '0'"},
      {"lint PAPER --budget inf", 2, "--budget: must be from 0.001 to 86400, got 'inf'"},
      {"lint MISSING", 2, "cannot read `MISSING`: No such file or directory [file]"},
      {"lint DIR", 2, "is a directory [file]"},
      {"lint BAD", 1, ": error: "},
  });
}

TEST_CASE("lint --format sarif|json on a missing file still writes a valid log that records it") {
  auto s = sbs("lint PAPER MISSING --format sarif");
  CHECK(s.code == 2);
  auto j = nlohmann::json::parse(s.out);
  REQUIRE(j["runs"].size() == 1);
  auto& inv = j["runs"][0]["invocations"];
  REQUIRE(inv.size() == 1);
  CHECK(inv[0]["executionSuccessful"] == false);
  REQUIRE(inv[0]["toolExecutionNotifications"].size() == 1);
  auto& n = inv[0]["toolExecutionNotifications"][0];
  CHECK(n["level"] == "error");
  CHECK(n["message"]["text"].get<std::string>().find("No such file or directory") != std::string::npos);
  // absolute paths are file:// URIs (SARIF requires URIs)
  std::string uri = n["locations"][0]["physicalLocation"]["artifactLocation"]["uri"];
  CHECK(uri.rfind("file:///", 0) == 0);
  for (auto& r : j["runs"][0]["results"])
    CHECK(r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"].get<std::string>().rfind("file:///", 0) == 0);

  auto ok = nlohmann::json::parse(sbs("lint PAPER --format sarif").out);
  CHECK(ok["runs"][0]["invocations"][0]["executionSuccessful"] == true);

  auto js = sbs("lint MISSING --format json");
  CHECK(js.code == 2);
  auto jj = nlohmann::json::parse(js.out);
  REQUIRE(jj["diagnostics"].size() == 1);
  CHECK(jj["diagnostics"][0]["code"] == "file");
}

TEST_CASE("every reader stops at its limit, whatever the file: /dev/zero, a FIFO fed without end") {
  check_rows({
      {"check /dev/zero", 2, "cannot read `/dev/zero`: file too large: more than the limit of 8388608 bytes [file]"},
      {"check FIFO", 2, "file too large: more than the limit of 8388608 bytes [file]"},
      {"lint /dev/zero", 2, "file too large"},
      {"lint FIFO", 2, "file too large"},
      {"lint PAPER --runs /dev/zero", 2, "--runs: cannot read '/dev/zero': file too large"},
      {"lint PAPER --runs FIFO", 2, "file too large"},
      {"table /dev/zero", 2, "file too large"},
      {"table FIFO", 2, "file too large"},
      {"explain FIFO --set SBS-1 --state forward-object", 2, "file too large"},
      {"fmt FIFO", 2, "file too large"},
      {"diff PAPER FIFO", 2, "file too large"},
      {"compare /dev/zero PAPER --trials 1", 2, "cannot read `/dev/zero`: file too large"},
      {"compare PAPER FIFO --trials 1", 2, "file too large"},
      {"merge /dev/zero", 2, "cannot read '/dev/zero': file too large"},
      {"merge FIFO", 2, "file too large"},
      {"run PAPER --scenario /dev/zero", 2, "file too large"},
      {"run PAPER --scenario FIFO", 2, "file too large"},
      {"run FIFO --scenario S1", 2, "file too large"},
      {"experiment FIFO --trials 1", 2, "file too large"},
      {"improve FIFO --budget 10", 2, "file too large"},
      {"studio FIFO --port 0", 2, "not a regular file [file]"},
      {"studio PAPER --scenario TMP/no-robots.toml --port 0", 1, "key 'robots': scenario has no robots (add a [[robots]] table)\n"},
      {"studio MISSING --port 0", 2, "MISSING: error: cannot read `MISSING`: No such file or directory [file]"},
      {"studio PAPER --port 0 --host ''", 2, "--host: must name an address"},
      {"compare MISSING PAPER --trials 1", 2, "MISSING: error: cannot read `MISSING`: No such file or directory [file]"},
      {"compare PAPER MISSING --trials 1", 2, "cannot read `MISSING`: No such file or directory [file]"},
      {"studio /dev/zero --port 0", 2, "not a regular file [file]"},
  });
}

TEST_CASE("studio: --speed in its range, --seed parsed as sbs run parses it") {
#define RANGE "--speed: must be 0 (as fast as it goes) or from 0.1 to 1000"
  check_rows({
      {"studio PAPER --port 0 --speed nan", 2, RANGE ", got 'nan'"},
      {"studio PAPER --port 0 --speed 1e-300", 2, RANGE ", got '1e-300'"},
      {"studio PAPER --port 0 --speed 1e-10", 2, RANGE ", got '1e-10'"},
      {"studio PAPER --port 0 --speed -1", 2, RANGE ", got '-1'"},
      {"studio PAPER --port 0 --speed 1001", 2, RANGE ", got '1001'"},
      {"studio PAPER --port 0 --speed fast", 2, RANGE ", got 'fast'"},
      {"studio PAPER --port 0 --seed -1", 2, "--seed: must be at least 0, got '-1'"},
      {"studio PAPER --port 0 --seed 99999999999999999999999", 2, "--seed: must be at most 18446744073709551615"},
      {"studio PAPER --port 0 --seed 1x", 2, "--seed: must be a whole number"},
  });
#undef RANGE
}

TEST_CASE("fmt and diff: missing inputs, bad flags") {
  check_rows({
      {"fmt --frobnicate PAPER", 2, "--frobnicate"},
      {"fmt MISSING", 2, "cannot read `MISSING`: No such file or directory [file]"},
      {"fmt DIR", 2, "is a directory [file]"},
      {"diff PAPER PAPER --max-cubes 0", 2, "--max-cubes: must be at least 1, got '0'"},
      {"diff PAPER", 2, "new"},
      {"diff MISSING PAPER", 2, "cannot read `MISSING`"},
      {"diff PAPER DIR", 2, "DIR"},
  });
}

TEST_CASE("table and explain: missing inputs, unknown set, state, format") {
  check_rows({
      {"table MISSING", 2, "cannot read `MISSING`: No such file or directory [file]"},
      {"table DIR", 2, "is a directory [file]"},
      {"table PAPER --set SBS-9", 2, "no behavior set `SBS-9`"},
      {"table PAPER --format xml", 2, "--format"},
      {"table BAD", 1, ": error: "},
      {"explain MISSING --set SBS-1 --state forward-object", 2, "[file]"},
      {"explain PAPER --set SBS-1", 2, "give --state LIST (one decision: the true states, comma-separated) or --runs RESULTS (how the set's behaviors fared in runs); neither was given"},
      {"explain MISSING --set SBS-1", 2, "neither was given"},  // usage first: before any file is read
      {"explain PAPER --set SBS-1 --state forward-object --runs MISSING", 2, "--state and --runs ask different questions: give one of them, not both"},
      {"explain PAPER --set SBS-1 --runs MISSING", 2, "sbs explain: error: --runs: cannot read 'MISSING'"},
      {"explain PAPER --set SBS-9 --state forward-object", 2, "no behavior set `SBS-9`"},
      {"explain PAPER --set SBS-1 --state nope", 2, "no state `nope`"},
      {"explain PAPER --set SBS-1 --state forward-object --format xml", 2, "--format"},
      {"explain BAD --set SBS-1 --state forward-object", 1, ": error: "},
  });
}

TEST_CASE("run: numbers, inputs, scenarios, outputs checked before the run, a full disk") {
  check_rows({
      {"run PAPER", 2, "give --scenario SCEN or --robot DEVICE"},
      {"run PAPER --scenario S1 --frobnicate", 2, "--frobnicate"},
      {"run PAPER --scenario S9", 2, "note: `S9` is not a file, nor a shipped scenario; looked for `s9.toml` in:\n"},
      {"run PAPER --scenario TMP/wall-box.toml --time 1", 1, "wall-box.toml:2: key 'boxes[0].x_mm': position outside the 1100 x 900 mm table"},
      {"run PAPER --scenario TMP/overlap.toml --time 1", 1, "overlap.toml:4: key 'robots[1]': robot 'r2' overlaps robot 'r1' (robots[0], line 1) at their fixed poses"},
      {"run MISSING --scenario S1", 2, "cannot read `MISSING`: No such file or directory [file]"},
      {"run PAPER --scenario TMP/nope.toml", 2, "cannot read `TMP/nope.toml`: No such file or directory [file]"},
      {"run PAPER --scenario nope", 2, "cannot read `nope`"},
      {"run PAPER --scenario DIR", 2, "is a directory [file]"},
      {"run PAPER --scenario TMP/empty.toml", 1, "scenario has no robots"},
      {"run PAPER --scenario TMP/no-robots.toml", 1, "TMP/no-robots.toml: key 'robots': scenario has no robots"},
      // --physics KEY=VALUE: the key, the value and the step rule, before any run, on every
      // command that runs scenarios.
      {"run PAPER --scenario S1 --physics stepp=1", 2, "--physics stepp=1: unknown key 'stepp'"},
      {"run PAPER --scenario S1 --physics step_s", 2, "--physics: expected KEY=VALUE, got 'step_s'"},
      {"run PAPER --scenario S1 --physics step_s=abc", 2, "--physics step_s=abc: 'abc' is not a number"},
      {"run PAPER --scenario S1 --physics step_s=0", 2, "--physics step_s=0: key 'physics.step_s': 0 is out of range"},
      {"run PAPER --scenario S1 --physics step_s=0.03", 2,
       "--physics step_s=0.03: key 'physics.step_s': the control cycle (0.1 s) must be a whole multiple of step_s (0.03 s)"},
      {"run PAPER --scenario S1 --physics substeps=4", 2, "'substeps' is no longer a key: the Box2D step is step_s"},
      {"run PAPER --scenario S1 --physics robot_mass_g=-3", 2, "key 'physics.robot_mass_g': -3 is out of range"},
      {"experiment PAPER --physics box_friction=x", 2, "--physics box_friction=x: 'x' is not a number"},
      {"experiment PAPER --physics nope=1", 2, "unknown key 'nope'"},
      {"compare PAPER PAPER --physics step_s=0.07", 2, "must be a whole multiple of step_s (0.07 s)"},
      {"improve PAPER --physics nope=1", 2, "unknown key 'nope'"},
      {"studio PAPER --physics nope=1", 2, "unknown key 'nope'"},
      {"run PAPER --scenario S1 --seed -5", 2, "--seed: must be at least 0, got '-5'"},
      {"run PAPER --scenario S1 --seed 99999999999999999999999", 2, "--seed: must be at most 18446744073709551615"},
      {"run PAPER --scenario S1 --seed 1x", 2, "--seed: must be a whole number"},
      {"run PAPER --scenario S1 --time nan", 2, "--time: must be a number"},
      {"run PAPER --scenario S1 --time 0", 2, "--time: must be greater than 0, got '0'"},
      {"run PAPER --scenario S1 --time -10", 2, "--time: must be greater than 0, got '-10'"},
      {"run PAPER --scenario S1 --time inf", 2, "--time: must be at most"},
      {"run PAPER --scenario S1 --trace TMP/no/such/dir/t.csv", 2,
       "sbs run: error: cannot write `TMP/no/such/dir/t.csv`: cannot create a file in `TMP/no/such/dir`: No such file or directory"},
      // A file that exists where no file can be created: the reason is about the folder.
      {"run PAPER --scenario S1 --time 1 --trace /proc/version", 2,
       "cannot write `/proc/version`: cannot create a file in `/proc`: No such file or directory"},
      {"run PAPER --scenario S1 --trace DIR", 2, "cannot write `DIR`: is a directory"},
      {"run PAPER --scenario S1 --svg /proc/x.svg", 2, "cannot write `/proc/x.svg`"},
      {"run PAPER --scenario S1 --html /proc/x.html", 2, "cannot write `/proc/x.html`"},
      {"run PAPER --scenario S1 --time 1 --trace /dev/full", 1, "cannot write `/dev/full`: No space left on device"},
      {"run PAPER --scenario S1 --time 0.5 --svg /dev/full", 1, "cannot write `/dev/full`: No space left on device"},
      {"run PAPER --scenario S1 --time 0.5 --html /dev/full", 1, "cannot write `/dev/full`: No space left on device"},
      {"run PAPER --scenario S1 --robot /dev/null", 2, "--robot"},
      {"run PAPER --robot /dev/does-not-exist --baud 1234", 2, "--baud"},
      {"run PAPER --robot /dev/does-not-exist --trace TMP/no/such/dir/t.csv", 2, "cannot write `TMP/no/such/dir/t.csv`"},
      {"run PAPER --robot /dev/does-not-exist --time-scale 0", 2, "--time-scale: must be greater than 0"},
      {"run PAPER --robot /dev/does-not-exist", 1, "cannot open: No such file or directory\nsbs run: no motor command was sent\n"},
      {"run PAPER --robot /dev/null", 1, "no motor command was sent"},
  });
}

TEST_CASE("run: shipped scenario names, a scenario without boxes said once") {
  auto r = sbs("run PAPER --scenario S1 --time 0.5");
  CAPTURE(r.err);
  CHECK(r.code == 1);  // the task is not done in 0.5 s
  CHECK(r.out.find("scenario S1 seed") == 0);
  auto lower = sbs("run PAPER --scenario s2-to-s3 --time 0.5");
  CHECK(lower.out.find("scenario") == 0);
  auto nb = sbs("run PAPER --scenario TMP/no-boxes.toml");
  CAPTURE(nb.err);
  CHECK(nb.err.find("has no boxes") != std::string::npos);
  CHECK(nb.err.find("has no boxes") == nb.err.rfind("has no boxes"));
}

TEST_CASE("experiment and compare find a file's situations by their (M, T) condition, not their names") {
  // The paper's file with its situations renamed: the same S1 trials, the same results.
  std::string text = slurp(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  for (auto [from, to] : {std::pair<std::string, std::string>{"  S1 = ", "  alone-easy = "}, {"  S2 = ", "  crowd-easy = "},
                          {"  S3 = ", "  crowd-hard = "}, {"  S4 = ", "  alone-hard = "}, {"initial S4", "initial alone-hard"}}) {
    auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  }
  std::ofstream(scratch() / "renamed.sbs") << text;
  auto renamed = sbs("experiment TMP/renamed.sbs --situation S1 --trials 2 --time 60 --jobs 1 --no-coverage");
  auto paper = sbs("experiment PAPER --situation S1 --trials 2 --time 60 --jobs 1 --no-coverage");
  CAPTURE(renamed.err);
  REQUIRE(renamed.code == 0);  // was: "declares no situation S1", exit 1
  REQUIRE(paper.code == 0);
  const auto row = [](const std::string& out) { return out.substr(out.find("\nS1 "), out.find('\n', out.find("\nS1 ") + 1) - out.find("\nS1 ")); };
  CHECK(row(renamed.out) == row(paper.out));
  auto cmp = sbs("compare PAPER TMP/renamed.sbs --situation S1 --trials 2 --time 60 --jobs 1");
  CAPTURE(cmp.err);
  CHECK(cmp.code == 0);
}

TEST_CASE("experiment: shard, numbers, inputs, outputs, a full disk") {
  check_rows({
      {"experiment PAPER --shard 99999999999/2", 2, "--shard: K must be less than N"},
      {"experiment PAPER --shard 2/2", 2, "--shard: K must be less than N"},
      {"experiment PAPER --shard 1/0", 2, "--shard: N of K/N must be from 1 to 1000000"},
      {"experiment PAPER --shard x", 2, "--shard: want K/N"},
      {"experiment PAPER --shard -1/2", 2, "--shard: K of K/N must be at least 0"},
      {"experiment PAPER --time -5", 2, "--time: must be greater than 0, got '-5'"},
      {"experiment PAPER --time 0", 2, "--time: must be greater than 0"},
      {"experiment PAPER --seed -5", 2, "--seed: must be at least 0"},
      {"experiment PAPER --trials 0", 2, "--trials: must be at least 1, got '0'"},
      {"experiment PAPER --jobs -1", 2, "--jobs: must be at least 0"},
      {"experiment PAPER --situation S9", 2, "--situation"},
      {"experiment PAPER --scenarios DIR/nope", 2, "--scenarios"},
      {"experiment MISSING", 2, "cannot read `MISSING`: No such file or directory [file]"},
      {"experiment BAD", 1, ": error: "},
      {"experiment PAPER --json TMP/no/such/dir/x.json", 2, "cannot write `TMP/no/such/dir/x.json`"},
      {"experiment PAPER --svg-dir /proc/x", 2, "/proc/x"},
      {"experiment PAPER --window 60", 2, "--window requires --svg-dir"},
      {"run PAPER --scenario S1 --window 60", 2, "--window requires --svg"},
      {"run PAPER --scenario S1 --svg TMP/w.svg --window 0", 2, "--window: must be greater than 0, got '0'"},
      {"lint PAPER --flap-returns 3", 2, "--flap-returns requires --runs"},
      {"experiment PAPER --situation S1 --trials 1 --time 0.5 --json /dev/full", 1,
       "cannot write `/dev/full`: No space left on device"},
  });
}

TEST_CASE("the flags several commands share: one parser each, the same answer in every command") {
  // Each command with each flag it takes; the row is the command, the flag's value, the exit
  // code and a piece of the message.
  const std::vector<std::string> timed{"run PAPER --scenario S1", "experiment PAPER", "compare PAPER PAPER", "improve PAPER"};
  const std::vector<std::string> seeded{"run PAPER --scenario S1", "experiment PAPER", "compare PAPER PAPER", "improve PAPER",
                                        "studio PAPER --port 0", "emulate --scenario S1"};
  const std::vector<std::string> trialled{"experiment PAPER", "compare PAPER PAPER"};
  const std::vector<std::string> parallel{"run PAPER --scenario S1", "experiment PAPER", "compare PAPER PAPER", "improve PAPER"};
  const std::vector<std::string> sharded{"experiment PAPER", "compare PAPER PAPER", "improve --run-batch PAPER"};
  const std::vector<std::string> physical{"run PAPER --scenario S1", "experiment PAPER", "compare PAPER PAPER", "improve PAPER",
                                          "studio PAPER --port 0"};
  struct value {
    std::string flag;
    int code;
    std::string err;
  };
  const std::vector<std::pair<const std::vector<std::string>*, std::vector<value>>> table{
      {&timed,
       {{"--time nan", 2, "--time: must be a number, got 'nan'"},
        {"--time 0", 2, "--time: must be greater than 0, got '0'"},
        {"--time -5", 2, "--time: must be greater than 0, got '-5'"},
        {"--time inf", 2, "--time: must be at most 1e+09, got 'inf'"},
        {"--time 1e10", 2, "--time: must be at most 1e+09, got '1e10'"}}},
      {&seeded,
       {{"--seed -1", 2, "--seed: must be at least 0, got '-1'"},
        {"--seed 18446744073709551616", 2, "--seed: must be at most 18446744073709551615, got '18446744073709551616'"},
        {"--seed abc", 2, "--seed: must be a whole number, got 'abc'"}}},
      {&trialled,
       {{"--trials 0", 2, "--trials: must be at least 1, got '0'"},
        {"--trials -1", 2, "--trials: must be at least 1, got '-1'"},
        {"--trials 1.5", 2, "--trials: must be a whole number, got '1.5'"}}},
      {&parallel,
       {{"--jobs -1", 2, "--jobs: must be at least 0, got '-1'"},
        {"--jobs 1025", 2, "--jobs: must be at most 1024, got '1025'"},
        {"--jobs x", 2, "--jobs: must be a whole number, got 'x'"}}},
      {&sharded,
       {{"--shard a/b", 2, "--shard: want K/N, two whole numbers with 0 <= K < N (K counts from 0), got 'a/b'"},
        {"--shard 1/b", 2, "--shard: want K/N, two whole numbers with 0 <= K < N (K counts from 0), got '1/b'"},
        {"--shard 3", 2, "--shard: want K/N, two whole numbers with 0 <= K < N (K counts from 0), got '3'"},
        {"--shard 2/2", 2, "--shard: K must be less than N (K counts from 0), got '2/2'"},
        {"--shard 1/0", 2, "--shard: N of K/N must be from 1 to 1000000, got '1/0'"},
        {"--shard -1/2", 2, "--shard: K of K/N must be at least 0, got '-1/2'"}}},
      {&physical,
       {{"--physics nope=1", 2, "--physics nope=1: unknown key 'nope'"},
        {"--physics step_s=abc", 2, "--physics step_s=abc: 'abc' is not a number"},
        {"--physics step_s=0", 2, "--physics step_s=0: key 'physics.step_s': 0 is out of range"},
        // A value the default physics take but the rules do not: their cycle is 100 ms.
        {"--physics control_cycle_s=0.2", 2, "--physics control_cycle_s=0.2: key 'physics.control_cycle_s': the rules' "
                                             "recognizer cycle = 100 ms"}}},
  };
  std::vector<std::string> args, errs;
  std::vector<int> codes;
  for (const auto& [commands, values] : table)
    for (const auto& c : *commands)
      for (const auto& v : values) {
        if (c.rfind("improve --run-batch", 0) == 0 && v.flag.rfind("--shard", 0) != 0) continue;
        args.push_back(c + " " + v.flag);
        codes.push_back(v.code);
        errs.push_back(v.err);
      }
  std::vector<row> rows;
  for (std::size_t i = 0; i < args.size(); ++i) rows.push_back({args[i].c_str(), codes[i], errs[i].c_str()});
  check_rows(rows);
  // --jobs 0 is all cores, and taken by every command that has it.
  for (const std::string c : {"run PAPER --scenario S1 --time 0.2", "experiment PAPER --situation S1 --trials 1 --time 0.2",
                              "compare PAPER PAPER --situation S1 --trials 1 --time 0.2"}) {
    auto got = sbs(c + " --jobs 0");
    CAPTURE(c);
    CAPTURE(got.err);
    CHECK(got.code == (c.rfind("run", 0) == 0 ? 1 : 0));  // a run of 0.2 s does not do its task
  }
}

TEST_CASE("emulate --step: within step_s's own range") {
  check_rows({
      {"emulate --scenario S1 --step 0.009", 2, "--step 0.009 ms is below 0.01 ms, the least physics.step_s"},
      {"emulate --scenario S1 --step nan", 2, "--step: must be a number, got 'nan'"},
  });
}

TEST_CASE("merge: missing, unreadable and wrong parts, outputs") {
  check_rows({
      {"merge", 2, "PART"},
      {"merge MISSING", 2, "cannot read `MISSING`: No such file or directory [file]"},
      {"merge DIR", 2, "is a directory [file]"},
      {"merge TMP/not-json.json", 1, "TMP/not-json.json: not JSON"},
  });
}

TEST_CASE("emulate: numbers, the step bound, scenarios") {
  check_rows({
      {"emulate", 2, "--scenario"},
      {"emulate --scenario S1 --clock 0", 2, "--clock: must be greater than 0, got '0'"},
      {"emulate --scenario S1 --clock -1", 2, "--clock: must be greater than 0"},
      {"emulate --scenario S1 --step 0", 2, "--step: must be greater than 0"},
      {"emulate --scenario S1 --step 1000", 2, "--step 1000 ms is above the scenario's control cycle (100 ms)"},
      {"emulate --scenario S1 --step 0.001", 2, "--step 0.001 ms is below 0.01 ms, the least physics.step_s"},
      {"emulate --scenario S1 --seed -5", 2, "--seed: must be at least 0"},
      {"emulate --scenario nope", 2, "cannot read `nope`"},
      {"emulate --scenario DIR", 2, "is a directory [file]"},
      {"emulate --scenario TMP/empty.toml", 1, "scenario has no robots"},
  });
}

TEST_CASE("good input as processes: lint, fmt, diff, experiment in two shards, merge") {
  auto lint = sbs("lint PAPER --format json");
  CHECK(lint.code == 0);
  CHECK(nlohmann::json::parse(lint.out).contains("coverage"));

  // fmt: a messy copy is rewritten in place, then passes --check
  auto messy = scratch() / "messy.sbs";
  {
    std::ofstream(messy) << slurp(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs") << "\n\n\n";
  }
  CHECK(sbs("fmt --check " + messy.string()).code == 1);
  CHECK(sbs("fmt " + messy.string()).code == 0);
  CHECK(sbs("fmt --check " + messy.string()).code == 0);

  CHECK(sbs("diff PAPER PAPER").code == 0);

  auto a = sbs("experiment PAPER --situation S1 --trials 2 --time 1 --shard 0/2 --json TMP/a.json");
  CAPTURE(a.err);
  CHECK(a.code == 0);
  auto b = sbs("experiment PAPER --situation S1 --trials 2 --time 1 --shard 1/2 --json TMP/b.json");
  CHECK(b.code == 0);
  auto whole = sbs("experiment PAPER --situation S1 --trials 2 --time 1 --json TMP/whole.json");
  CHECK(whole.code == 0);
  auto j = nlohmann::json::parse(slurp(scratch() / "whole.json"));
  REQUIRE(j["situations"].size() == 1);
  CHECK(j["situations"][0]["trials"] == 2);

  auto m = sbs("merge TMP/a.json TMP/b.json --json TMP/merged.json");
  CAPTURE(m.err);
  CHECK(m.code == 0);
  CHECK(m.out == whole.out);
  // Parts are matched by the rules' contents: a copy at another path merges, an edit does not.
  CHECK(j["rules_hash"].get<std::string>().size() == 16);
  std::ofstream(scratch() / "copy.sbs") << slurp(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  std::ofstream(scratch() / "edited.sbs") << slurp(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs") << "\n";
  REQUIRE(sbs("experiment TMP/copy.sbs --situation S1 --trials 2 --time 1 --shard 1/2 --json TMP/b-copy.json").code == 0);
  REQUIRE(sbs("experiment TMP/edited.sbs --situation S1 --trials 2 --time 1 --shard 1/2 --json TMP/b-edited.json").code == 0);
  auto copied = sbs("merge TMP/a.json TMP/b-copy.json");
  CAPTURE(copied.err);
  CHECK(copied.code == 0);
  CHECK(copied.out.substr(copied.out.find('\n')) == whole.out.substr(whole.out.find('\n')));  // all but the path line
  auto edited = sbs("merge TMP/a.json TMP/b-edited.json");
  CHECK(edited.code == 1);
  CHECK(edited.err.find(expand("TMP/b-edited.json: the rules' contents (rules_hash) differs")) != std::string::npos);
  auto one = sbs("merge TMP/a.json");
  CHECK(one.code == 1);
  CHECK(one.err.find("missing shard 1/2 of the batch") != std::string::npos);
  auto full = sbs("merge TMP/a.json TMP/b.json --json /dev/full");
  CHECK(full.code == 1);
  CHECK(full.err.find("cannot write `/dev/full`: No space left on device") != std::string::npos);
  auto nodir = sbs("merge TMP/a.json TMP/b.json --json TMP/no/such/m.json");
  CHECK(nodir.code == 2);
  CHECK(nodir.err.find("cannot write") != std::string::npos);
  CHECK_FALSE(temporaries_left());
}

TEST_CASE("Ctrl-C ends a simulator run with exit 0, as on the robot path (README, Exit codes)") {
  // --watch paces the run in wall time (1800 s), so only the signal can end it here; the
  // handler is installed before the run starts, well within the 3 s.
  std::string cmd = "timeout --preserve-status -s INT 3 " + std::string(SBS_BINARY_DIR) + "/sbs run " +
                    expand("PAPER --scenario S1 --watch --trace TMP/ctrl-c.csv") + " >" +
                    (scratch() / "stdout.txt").string() + " 2>" + (scratch() / "stderr.txt").string();
  int status = std::system(cmd.c_str());
  auto out = slurp(scratch() / "stdout.txt");
  CAPTURE(out);
  CAPTURE(slurp(scratch() / "stderr.txt"));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(out.find("(interrupted)") != std::string::npos);
  // the trace was written (committed) on the way out
  CHECK(slurp(scratch() / "ctrl-c.csv").rfind("time,robot,", 0) == 0);
}

TEST_CASE("standard output on a full disk is an error too (exit 1), for every printing command") {
  for (std::string args : {"table PAPER --format json", "lint PAPER --format sarif", "explain PAPER --set SBS-1 --state forward-object"}) {
    CAPTURE(args);
    std::string cmd = std::string(SBS_BINARY_DIR) + "/sbs " + expand(args) + " >/dev/full 2>" + (scratch() / "stderr.txt").string();
    int status = std::system(cmd.c_str());
    auto err = slurp(scratch() / "stderr.txt");
    CAPTURE(err);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    CHECK(err.find("sbs: error: cannot write") == 0);
    CHECK(err.find("No space left on device") != std::string::npos);
  }
}

TEST_CASE("lint --runs: only runs of FILE itself, and never an empty one") {
  REQUIRE(sbs("run PAPER --scenario S1 --time 3 --trace TMP/runs.csv").code == 1);  // time up
  REQUIRE(sbs("experiment PAPER --situation S1 --trials 1 --time 1 --json TMP/runs.json").code == 0);
  CHECK(sbs("lint PAPER --runs TMP/runs.csv").code == 0);
  CHECK(sbs("lint PAPER --runs TMP/runs.json").code == 0);
  const std::string trace = slurp(scratch() / "runs.csv");
  const std::string header = trace.substr(0, trace.find('\n') + 1);
  std::string renamed = trace;
  renamed.replace(renamed.find("forward-object"), 14, "fwd-object");
  std::ofstream(scratch() / "renamed.csv") << renamed;
  std::ofstream(scratch() / "header-only.csv") << header;
  std::ofstream(scratch() / "empty.csv") << "";
  std::ofstream(scratch() / "edited.sbs") << slurp(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs") << "\n";
  check_rows({
      {"lint PAPER --runs TMP/renamed.csv", 2, "TMP/renamed.csv:1: no column for state 'forward-object'"},
      {"lint PAPER --runs TMP/header-only.csv", 2, "TMP/header-only.csv: an empty run: no robot-cycle to count"},
      {"lint PAPER --runs TMP/empty.csv", 2, "TMP/empty.csv: an empty run"},
      {"lint TMP/edited.sbs --runs TMP/runs.json", 2, "'TMP/runs.json' is a run of other rules (its rules_hash"},
  });
}
