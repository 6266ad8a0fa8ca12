// Every output flag of every command, run as a user runs it (the real `sbs` binary): an empty
// name is a usage error naming the flag; a full disk and a failing write leave the old file
// whole and no temporary; a name near NAME_MAX is written. Then Ctrl-C and SIGTERM in the
// middle of a batch: the temporaries are dropped, the old files kept, exit 1 (README).
#include <doctest/doctest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using result = sbs_test::cli_result;

// A file's bytes; "" when it is not there (an output that must not have been written).
std::string slurp(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec) ? sbs_test::read_file(p.string()) : std::string();
}

const fs::path& scratch() {
  static const fs::path dir = sbs_test::make_scratch_dir("sbs_cli_outputs");
  return dir;
}

std::string expand(std::string s) {
  const std::vector<std::pair<std::string, std::string>> names{
      {"PAPER", std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs"},
      {"TMP", scratch().string()},
  };
  for (auto& [k, v] : names)
    for (std::size_t at; (at = s.find(k)) != std::string::npos;) s.replace(at, k.size(), v);
  return s;
}

std::string sbs_path() { return std::string(SBS_BINARY_DIR) + "/sbs"; }

result sbs(const std::string& args) { return sbs_test::run_cli(expand(args), scratch()); }

// Runs sbs where every write to a regular file fails (RLIMIT_FSIZE 0: EFBIG, with SIGXFSZ
// ignored), as a full disk fails it; stderr goes through a pipe, which the limit spares.
result sbs_writes_fail(const std::string& args) {
  auto err = scratch() / "stderr.txt";
  std::string inner = "trap \"\" XFSZ; ulimit -f 0; timeout -s KILL 120 " + sbs_path() + " " + expand(args) +
                      " </dev/null 2>&1 >/dev/null; echo \"exit=$?\"";
  std::string cmd = "bash -c '" + inner + "' | cat >" + err.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::string text = slurp(err);
  auto at = text.rfind("exit=");
  REQUIRE(at != std::string::npos);
  return {std::stoi(text.substr(at + 5)), "", text.substr(0, at)};
}

bool temporaries_left() {
  for (auto& e : fs::recursive_directory_iterator(scratch()))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

// A row: a command with OUT where the output's name goes, the flag, and its exit code on
// success (a run that does not finish its task in the time given is 1).
struct row {
  std::string args, flag;
  int ok_code;
};

// Fixtures the rows need: a results JSON (merge) and a racing batch (improve --run-batch),
// and a messy copy of the paper's file (fmt).
void make_fixtures() {
  static bool done = false;
  if (done) return;
  REQUIRE(sbs("experiment PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --json TMP/part.json").code == 0);
  REQUIRE(sbs("sweep PAPER --vary tyre_friction=0.4,0.5 --situation S1 --trials 1 --time 0.5 --jobs 1 --json TMP/sweep.json").code == 0);
  // A dispatch that runs nothing leaves its batch in the work folder (and fails: no outcomes).
  REQUIRE(sbs("improve PAPER --situation S1 --budget 14 --held-out 1 --time 0.5 --jobs 1 --dispatch true --shards 1 "
              "--work-dir TMP/wd").code == 1);
  REQUIRE(fs::exists(scratch() / "wd/batch-00001.json"));
  done = true;
}

const std::vector<row>& output_rows() {
  static const std::vector<row> rows{
      {"run PAPER --scenario S1 --time 3 --trace OUT", "--trace", 1},
      {"run PAPER --scenario S1 --time 3 --svg OUT", "--svg", 1},
      {"run PAPER --scenario S1 --time 3 --html OUT", "--html", 1},
      {"experiment PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --json OUT", "--json", 0},
      {"experiment PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --csv OUT", "--csv", 0},
      {"compare PAPER PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --json OUT", "--json", 0},
      {"compare PAPER PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --csv OUT", "--csv", 0},
      {"merge TMP/part.json --json OUT", "--json", 0},
      {"merge TMP/sweep.json --svg OUT", "--svg", 0},
      {"sweep PAPER --vary tyre_friction=0.4,0.5 --situation S1 --trials 1 --time 0.5 --jobs 1 --json OUT", "--json", 0},
      {"sweep PAPER --vary tyre_friction=0.4,0.5 --situation S1 --trials 1 --time 0.5 --jobs 1 --csv OUT", "--csv", 0},
      {"sweep PAPER --vary tyre_friction=0.4,0.5 --situation S1 --trials 1 --time 0.5 --jobs 1 --svg OUT", "--svg", 0},
      {"improve PAPER --situation S1 --budget 14 --held-out 1 --time 0.5 --jobs 1 --out OUT", "--out", 0},
      {"improve PAPER --situation S1 --budget 14 --held-out 1 --time 0.5 --jobs 1 --json OUT", "--json", 0},
      {"improve --run-batch TMP/wd/batch-00001.json --jobs 1 --out OUT", "--out", 0},
      {"generate-docs --bash OUT", "--bash", 0},
      {"generate-docs --zsh OUT", "--zsh", 0},
  };
  return rows;
}

// The folder flags: only the empty name is checked (their files are the rows' kind).
const std::vector<row>& folder_rows() {
  static const std::vector<row> rows{
      {"experiment PAPER --situation S1 --trials 1 --svg-dir OUT", "--svg-dir", 0},
      {"improve PAPER --budget 14 --dispatch true --shards 1 --work-dir OUT", "--work-dir", 0},
      {"generate-docs --man-dir OUT", "--man-dir", 0},
  };
  return rows;
}

std::string with_out(const std::string& args, const std::string& out) {
  std::string s = args;
  s.replace(s.find("OUT"), 3, out);
  return s;
}

}  // namespace

TEST_CASE("the rows cover every output flag of every command, and nothing writes around the writer") {
  // Each output flag is declared with add_output_option (cli/files.hpp); each must have a row.
  std::set<std::pair<std::string, std::string>> covered;
  for (auto* rows : {&output_rows(), &folder_rows()})
    for (auto& r : *rows) covered.insert({r.args.substr(0, r.args.find(' ')), r.flag});
  const std::regex command_re(R"re(command_registration \w+\{"([a-z-]+)")re");
  const std::regex output_re(R"re(add_output_option\(cmd, "(--[a-z-]+)")re");
  const std::regex plain_write_re(R"re(add_option\("--[a-z-]+", [^,]+, "write)re");
  int flags = 0;
  for (auto& e : fs::directory_iterator(fs::path(SBS_SOURCE_DIR) / "cli")) {
    if (e.path().extension() != ".cpp") continue;
    const std::string text = slurp(e.path());
    CAPTURE(e.path().string());
    CHECK_FALSE(std::regex_search(text, plain_write_re));  // an output flag without the empty-name check
    std::smatch cmd;
    if (!std::regex_search(text, cmd, command_re)) continue;
    for (std::sregex_iterator it(text.begin(), text.end(), output_re), end; it != end; ++it, ++flags) {
      CAPTURE((*it)[1].str());
      CHECK(covered.count({cmd[1].str(), (*it)[1].str()}) == 1);
    }
  }
  CHECK(flags == static_cast<int>(covered.size()));
  // One writer: no stream or FILE* opened for writing anywhere else.
  for (const char* dir : {"cli", "lab", "view", "studio", "runtime", "sim", "robot", "lsp", "lang"})
    for (auto& e : fs::recursive_directory_iterator(fs::path(SBS_SOURCE_DIR) / dir)) {
      if (e.path().extension() != ".cpp" && e.path().extension() != ".hpp") continue;
      const std::string text = slurp(e.path());
      CAPTURE(e.path().string());
      CHECK(text.find("ofstream") == std::string::npos);
      CHECK(text.find("fopen(") == std::string::npos);
    }
}

TEST_CASE("every output flag: an empty name is a usage error that names the flag") {
  std::vector<row> rows = output_rows();
  rows.insert(rows.end(), folder_rows().begin(), folder_rows().end());
  for (auto& r : rows) {
    auto got = sbs(with_out(r.args, "''"));
    CAPTURE(r.args);
    CAPTURE(got.err);
    CHECK(got.code == 2);
    CHECK(got.err.find(r.flag + ": needs a ") != std::string::npos);
  }
}

TEST_CASE("every output flag: a full disk is exit 1 with the OS reason") {
  make_fixtures();
  for (auto& r : output_rows()) {
    auto got = sbs(with_out(r.args, "/dev/full"));
    CAPTURE(r.args);
    CAPTURE(got.err);
    CHECK(got.code == 1);
    CHECK(got.err.find("cannot write `/dev/full`: No space left on device") != std::string::npos);
  }
}

TEST_CASE("every output flag, and fmt: a failing write keeps the old file whole and leaves no temporary") {
  make_fixtures();
  auto old = scratch() / "old.out";
  for (auto& r : output_rows()) {
    std::ofstream(old) << "old contents\n";
    auto got = sbs_writes_fail(with_out(r.args, old.string()));
    CAPTURE(r.args);
    CAPTURE(got.err);
    CHECK(got.code == 1);
    CHECK(got.err.find("cannot write `" + old.string() + "`: File too large") != std::string::npos);
    CHECK(slurp(old) == "old contents\n");
    CHECK_FALSE(temporaries_left());
  }
  auto messy = scratch() / "messy.sbs";
  const std::string text = slurp(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs") + "\n\n\n";
  std::ofstream(messy) << text;
  auto got = sbs_writes_fail("fmt " + messy.string());
  CAPTURE(got.err);
  CHECK(got.code == 1);
  CHECK(got.err.find("File too large") != std::string::npos);
  CHECK(slurp(messy) == text);
  CHECK_FALSE(temporaries_left());
}

TEST_CASE("every output flag: a name of 245 characters is written (the temporary's name is shorter)") {
  make_fixtures();
  const auto name = scratch() / std::string(245, 'o');
  for (auto& r : output_rows()) {
    fs::remove(name);
    auto got = sbs(with_out(r.args, name.string()));
    CAPTURE(r.args);
    CAPTURE(got.err);
    CHECK(got.code == r.ok_code);
    CHECK(fs::file_size(name) > 0);
    CHECK_FALSE(temporaries_left());
  }
}

TEST_CASE("fmt writes through a symlink: the target is formatted, the link stays") {
  fs::create_directories(scratch() / "real");
  const std::string text = slurp(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  std::ofstream(scratch() / "real/r.sbs") << text << "\n\n\n";
  fs::remove(scratch() / "link.sbs");
  fs::create_symlink("real/r.sbs", scratch() / "link.sbs");
  CHECK(sbs("fmt TMP/link.sbs").code == 0);
  CHECK(fs::is_symlink(fs::symlink_status(scratch() / "link.sbs")));
  CHECK(sbs("fmt --check TMP/real/r.sbs").code == 0);
}

namespace {

// Starts sbs, waits for a temporary of its outputs to appear in `dir` (the batch has begun;
// its handler is installed before any output is opened) or for an old file there to change
// (a writer that truncates in place), sends `sig` and waits for the end. The batches given
// are far too long to end by themselves before the signal.
result interrupted(const std::string& args, const fs::path& dir, int sig) {
  auto out = scratch() / "stdout.txt", err = scratch() / "stderr.txt";
  std::string cmd = "exec " + sbs_path() + " " + expand(args) + " </dev/null >" + out.string() + " 2>" + err.string();
  pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  bool seen = false;
  int status = 0;
  bool ended = false;
  for (int i = 0; i < 12000 && !seen && !ended; ++i) {  // at most 2 minutes
    for (auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name.find(".tmp-") != std::string::npos || slurp(e.path()) != "old\n") seen = true;
    }
    if (!seen) {
      ended = ::waitpid(pid, &status, WNOHANG) == pid;
      ::usleep(10000);
    }
  }
  CHECK(seen);
  if (!ended) {
    ::kill(pid, seen ? sig : SIGKILL);
    // It must end by itself (the commands' work is far longer: 1e5 s runs, a 600 s dispatch);
    // one that does not within 2 minutes is killed and fails the code check.
    for (int i = 0; i < 12000 && !ended; ++i) {
      ended = ::waitpid(pid, &status, WNOHANG) == pid;
      if (!ended) ::usleep(10000);
    }
    if (!ended) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return {-2, slurp(out), "(did not end within 2 minutes of the signal) " + slurp(err)};
    }
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

}  // namespace

TEST_CASE("Ctrl-C or SIGTERM during a batch: its temporaries dropped, the old files kept, exit 1") {
  struct case_ {
    std::string args;
    std::vector<std::string> outputs;  ///< in TMP/sig, whose change tells that the batch began
    int sig;
    std::vector<std::string> elsewhere = {};  ///< outputs in TMP that must stay old too
  };
  const std::vector<case_> cases{
      {"experiment PAPER --situation S1 --trials 100000 --jobs 1 --json TMP/sig/e.json", {"e.json"}, SIGINT},
      {"experiment PAPER --situation S1 --trials 100000 --jobs 1 --json TMP/sig/e.json", {"e.json"}, SIGTERM},
      {"compare PAPER PAPER --situation S1 --trials 100000 --jobs 1 --json TMP/sig/c.json", {"c.json"}, SIGINT},
      {"sweep PAPER --vary tyre_friction=0.4,0.5 --situation S1 --trials 100000 --jobs 1 --json TMP/sig/s.json --svg TMP/sig/s.svg",
       {"s.json", "s.svg"}, SIGINT},
      {"improve PAPER --situation S1 --budget 10000000 --jobs 1 --out TMP/sig/n.sbs --json TMP/sig/r.json",
       {"n.sbs", "r.json"}, SIGINT},
      {"improve PAPER --situation S1 --budget 10000000 --jobs 1 --out TMP/sig/n.sbs --json TMP/sig/r.json",
       {"n.sbs", "r.json"}, SIGTERM},
  };
  // A worker's batch that cannot end soon (S4: the lone robot never reaches the goal, 1e5 s a run).
  REQUIRE(sbs("improve PAPER --situation S4 --budget 14 --held-out 1 --time 100000 --jobs 1 --dispatch true --shards 1 "
              "--work-dir TMP/wd-long").code == 1);
  REQUIRE(fs::exists(scratch() / "wd-long/batch-00001.json"));
  const std::vector<case_> workers{
      {"improve --run-batch TMP/wd-long/batch-00001.json --shard 0/1 --jobs 1 --out TMP/sig/o.json", {"o.json"}, SIGINT},
      {"improve --run-batch TMP/wd-long/batch-00001.json --shard 0/1 --jobs 1 --out TMP/sig/o.json", {"o.json"}, SIGTERM},
      // The dispatch command runs in its own group: the signal to sbs alone ends it too.
      // Its pid file appearing in TMP/sig (renamed in whole) says the command runs.
      {"improve PAPER --situation S4 --budget 14 --held-out 1 --jobs 1 --shards 1 --work-dir TMP/wd-sig --json TMP/r.json "
       "--dispatch 'sleep 600 & echo $! > TMP/pid.new && mv TMP/pid.new TMP/sig/dispatch.pid; wait'",
       {}, SIGTERM, {"r.json"}},
  };
  std::vector<case_> all = cases;
  all.insert(all.end(), workers.begin(), workers.end());
  for (auto& c : all) {
    fs::remove_all(scratch() / "sig");
    fs::create_directories(scratch() / "sig");
    for (auto& o : c.outputs) std::ofstream(scratch() / "sig" / o) << "old\n";
    for (auto& o : c.elsewhere) std::ofstream(scratch() / o) << "old\n";
    auto got = interrupted(c.args, scratch() / "sig", c.sig);
    CAPTURE(c.args);
    CAPTURE(c.sig);
    CAPTURE(got.err);
    CHECK(got.code == 1);
    CHECK(got.err.find("interrupted (Ctrl-C or SIGTERM) before the batch was done: no file written") != std::string::npos);
    for (auto& o : c.outputs) CHECK(slurp(scratch() / "sig" / o) == "old\n");
    for (auto& o : c.elsewhere) CHECK(slurp(scratch() / o) == "old\n");
    CHECK_FALSE(temporaries_left());
    if (c.args.find("--dispatch 'sleep") != std::string::npos) {
      // The command had started (its pid is written) and is gone: sbs ended its group.
      const std::string pid = slurp(scratch() / "sig" / "dispatch.pid");
      REQUIRE(!pid.empty());
      // Gone, or a zombie nobody reaps (a container's init); polled, the signal is async.
      auto gone = [&] {
        std::ifstream stat("/proc/" + std::to_string(std::stoi(pid)) + "/stat");
        std::string all;
        std::getline(stat, all);
        auto close = all.rfind(')');
        return !stat || (close != std::string::npos && close + 2 < all.size() && all[close + 2] == 'Z');
      };
      bool ended = gone();
      for (int i = 0; i < 500 && !ended; ++i, ::usleep(10000)) ended = gone();
      CHECK(ended);
    }
  }
}
