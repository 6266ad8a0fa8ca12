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
      {"compare PAPER PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --svg OUT", "--svg", 0},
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
    // A command with outputs compares them with its inputs before any work (cli/overwrite_guard.hpp).
    if (std::regex_search(text, output_re)) CHECK(text.find("refuse_overwriting_inputs(cmd)") != std::string::npos);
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

TEST_CASE("every output flag: `-` is refused, not a file named '-' written by surprise") {
  std::vector<row> rows = output_rows();
  rows.insert(rows.end(), folder_rows().begin(), folder_rows().end());
  for (auto& r : rows) {
    fs::remove(scratch() / "-");
    fs::remove("-");  // where run_cli runs sbs
    auto got = sbs(with_out(r.args, "-"));
    CAPTURE(r.args);
    CAPTURE(got.err);
    CHECK(got.code == 2);
    CHECK(got.err.find(r.flag + ": needs a ") != std::string::npos);
    CHECK(got.err.find("got '-' (outputs are files") != std::string::npos);
    CHECK_FALSE(fs::exists(scratch() / "-"));
    CHECK_FALSE(fs::exists("-"));
  }
}

namespace {

// The inputs of the overwrite rows, in TMP/io: a rule file, a scenario that includes a file and
// names a robot model file, a scenario folder, a results part, a racing batch, a language page.
void make_inputs() {
  static bool done = false;
  if (done) return;
  make_fixtures();
  const fs::path io = scratch() / "io";
  fs::create_directories(io / "scen");
  fs::create_directories(io / "d");
  const std::string paper = slurp(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  std::ofstream(io / "r.sbs") << paper;
  std::ofstream(io / "d/S1.svg") << paper;  // a rule file where --svg-dir d writes its S1 plot
  std::ofstream(io / "d/keep.sbs") << paper;  // a rule file in that folder under a name it never writes
  std::ofstream(io / "inc.toml") << slurp(std::string(SBS_SOURCE_DIR) + "/sim/scenarios/base.toml");
  std::ofstream(io / "m.toml") << slurp(std::string(SBS_SOURCE_DIR) + "/robots/khepera.toml");
  std::ofstream(io / "sc.toml") << "include = \"inc.toml\"\nmodel = \"m.toml\"\n[[robots]]\nx_mm = 380\ny_mm = 450\n"
                                   "heading_deg = 0\n[[boxes]]\nkind = \"light\"\nx_mm = 500\ny_mm = 450\n";
  for (auto& e : fs::directory_iterator(fs::path(SBS_SOURCE_DIR) / "sim/scenarios"))
    if (e.is_regular_file()) fs::copy_file(e.path(), io / "scen" / e.path().filename(), fs::copy_options::overwrite_existing);
  fs::copy_file(scratch() / "part.json", io / "part.json", fs::copy_options::overwrite_existing);
  fs::copy_file(scratch() / "wd/batch-00001.json", io / "batch.json", fs::copy_options::overwrite_existing);
  std::ofstream(io / "language.md") << slurp(std::string(SBS_SOURCE_DIR) + "/rules/README.md");
  fs::create_directories(io / "man/man5");
  std::ofstream(io / "man/man5/sbs.5") << "the language page, kept where --man-dir would write sbs.5\n";
  fs::create_directories(io / "wd");
  fs::copy_file(scratch() / "wd/batch-00001.json", io / "wd/batch-00001.json", fs::copy_options::overwrite_existing);
  done = true;
}

// A row: a command whose output flag (OUT) names the input IN (a file in TMP/io), the input's
// name in the message ("the rule file FILE").
struct overwrite_row {
  std::string args, flag, input, named;
};

const std::vector<overwrite_row>& overwrite_rows() {
  static const std::vector<overwrite_row> rows{
      {"run TMP/io/r.sbs --scenario S1 --time 3 --trace OUT", "--trace", "r.sbs", "the rule file FILE"},
      {"run PAPER --scenario TMP/io/sc.toml --time 3 --svg OUT", "--svg", "sc.toml", "the scenario --scenario"},
      {"run PAPER --scenario TMP/io/sc.toml --time 3 --html OUT", "--html", "inc.toml", "a file the scenario --scenario reads"},
      {"run PAPER --scenario TMP/io/sc.toml --time 3 --trace OUT", "--trace", "m.toml", "a file the scenario --scenario reads"},
      {"run TMP/io/r.sbs --robot /dev/does-not-exist --trace OUT", "--trace", "r.sbs", "the rule file FILE"},
      {"run PAPER --robot /dev/does-not-exist --model TMP/io/m.toml --trace OUT", "--trace", "m.toml", "the robot model --model"},
      {"experiment TMP/io/r.sbs --situation S1 --trials 1 --time 0.5 --jobs 1 --json OUT", "--json", "r.sbs", "the rule file FILE"},
      {"experiment TMP/io/r.sbs --situation S1 --trials 1 --time 0.5 --jobs 1 --csv OUT", "--csv", "r.sbs", "the rule file FILE"},
      {"experiment PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --scenarios TMP/io/scen --csv OUT", "--csv",
       "scen/s1.toml", "a file the batch reads from --scenarios"},
      {"experiment PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --scenarios TMP/io/scen --json OUT", "--json",
       "scen/base.toml", "a file the batch reads from --scenarios"},
      {"compare TMP/io/r.sbs PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --json OUT", "--json", "r.sbs", "the first file A"},
      {"compare PAPER TMP/io/r.sbs --situation S1 --trials 1 --time 0.5 --jobs 1 --csv OUT", "--csv", "r.sbs", "the second file B"},
      {"compare PAPER PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --scenarios TMP/io/scen --csv OUT", "--csv",
       "scen/s1.toml", "a file the batch reads from --scenarios"},
      {"merge TMP/part.json TMP/io/part.json --json OUT", "--json", "part.json", "the part PART"},
      {"improve TMP/io/r.sbs --situation S1 --budget 14 --held-out 1 --time 0.5 --jobs 1 --out OUT", "--out", "r.sbs",
       "the rule file FILE"},
      {"improve TMP/io/r.sbs --situation S1 --budget 14 --held-out 1 --time 0.5 --jobs 1 --json OUT", "--json", "r.sbs",
       "the rule file FILE"},
      {"improve PAPER --situation S1 --budget 14 --held-out 1 --time 0.5 --jobs 1 --scenarios TMP/io/scen --json OUT",
       "--json", "scen/s1.toml", "a file the search reads from --scenarios"},
      {"improve --run-batch TMP/io/batch.json --jobs 1 --out OUT", "--out", "batch.json", "the batch --run-batch"},
      {"generate-docs --language TMP/io/language.md --bash OUT", "--bash", "language.md",
       "the language page --language"},
      {"generate-docs --language TMP/io/language.md --zsh OUT", "--zsh", "language.md",
       "the language page --language"},
  };
  return rows;
}

// Two output flags of one command on one file (OUT twice): the command and the two flags.
struct twice_row {
  std::string args, first, second;
};

const std::vector<twice_row>& twice_rows() {
  static const std::vector<twice_row> rows{
      {"run PAPER --scenario S1 --time 3 --trace OUT --svg OUT", "--trace", "--svg"},
      {"run PAPER --scenario S1 --time 3 --html OUT --trace OUT", "--html", "--trace"},
      {"run PAPER --scenario S1 --time 3 --svg OUT --html OUT", "--svg", "--html"},
      {"experiment PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --json OUT --csv OUT", "--json", "--csv"},
      {"compare PAPER PAPER --situation S1 --trials 1 --time 0.5 --jobs 1 --csv OUT --json OUT", "--csv", "--json"},
      {"improve PAPER --situation S1 --budget 14 --held-out 1 --time 0.5 --jobs 1 --out OUT --json OUT", "--out", "--json"},
      {"generate-docs --bash OUT --zsh OUT", "--bash", "--zsh"},
  };
  return rows;
}

}  // namespace

TEST_CASE("every output flag: the same file as an input is refused before any work, exit 2, the input kept") {
  make_inputs();
  const fs::path io = scratch() / "io";
  for (auto& r : overwrite_rows()) {
    const fs::path in = io / r.input;
    const std::string before = slurp(in);
    REQUIRE(!before.empty());
    // The input by its name, through `./` and `..`, a symlink, a hard link.
    fs::remove(io / "link");
    fs::remove(io / "hard");
    fs::create_symlink(fs::absolute(in), io / "link");
    fs::create_hard_link(in, io / "hard");
    for (const std::string& out : {in.string(), (io / "." / r.input).string(), (io / "scen/.." / r.input).string(),
                                  (io / "link").string(), (io / "hard").string()}) {
      auto got = sbs(with_out(r.args, out));
      CAPTURE(r.args);
      CAPTURE(out);
      CAPTURE(got.err);
      CHECK(got.code == 2);
      CHECK(got.err.find(r.flag + ": `" + out + "` is " + r.named) != std::string::npos);
      CHECK(got.err.find("refusing to overwrite an input\n") != std::string::npos);
      CHECK(got.out.empty());  // before any work: no table, no summary
      CHECK(slurp(in) == before);
      CHECK(fs::is_symlink(fs::symlink_status(io / "link")));
    }
  }
  CHECK_FALSE(temporaries_left());
}

TEST_CASE("two output flags on one file: refused before any work, exit 2, naming both") {
  make_inputs();
  const fs::path io = scratch() / "io";
  for (auto& r : twice_rows()) {
    std::ofstream(io / "both.out") << "old\n";
    fs::remove(io / "both-link");
    fs::create_symlink("both.out", io / "both-link");
    fs::remove(io / "new.out");
    // The same name twice; by name and through a symlink; a file not there yet, by two spellings.
    for (const auto& [one, two] : std::vector<std::pair<fs::path, fs::path>>{
             {io / "both.out", io / "both.out"}, {io / "both.out", io / "both-link"}, {io / "new.out", io / "d/../new.out"}}) {
      std::string args = r.args;
      args.replace(args.find("OUT"), 3, one.string());
      args.replace(args.find("OUT"), 3, two.string());
      auto got = sbs(args);
      CAPTURE(args);
      CAPTURE(got.err);
      CHECK(got.code == 2);
      CHECK(got.err.find("is also the output ") != std::string::npos);
      CHECK(got.err.find(r.first) != std::string::npos);
      CHECK(got.err.find(r.second) != std::string::npos);
      CHECK(got.err.find("refusing to write two outputs to one file\n") != std::string::npos);
      CHECK(got.out.empty());
      CHECK(slurp(io / "both.out") == "old\n");
      CHECK_FALSE(fs::exists(io / "new.out"));
    }
  }
  CHECK_FALSE(temporaries_left());
}

TEST_CASE("a folder output: refused only where it would write over an input or another output") {
  make_inputs();
  const fs::path io = scratch() / "io";
  const std::string paper = slurp(std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs");
  struct folder_case {
    std::string args;
    int code;
    std::string err;  ///< a piece of stderr; "" for a command that must run
  };
  // d/S1.svg holds rules; d/keep.sbs too; man/man5/sbs.5 is the language page.
  fs::remove(io / "d/S1-link.svg");
  const std::vector<folder_case> cases{
      {"experiment TMP/io/d/S1.svg --situation S1 --trials 1 --time 0.5 --jobs 1 --svg-dir TMP/io/d", 2,
       "--svg-dir: `TMP/io/d/S1.svg` is the rule file FILE; refusing to overwrite an input"},
      {"experiment TMP/io/d/./S1.svg --situation S1 --trials 1 --time 0.5 --jobs 1 --svg-dir TMP/io/d/../d", 2,
       "is the rule file FILE; refusing to overwrite an input"},
      {"experiment TMP/io/d/keep.sbs --situation S1 --trials 1 --time 0.5 --jobs 1 --json TMP/io/d/S1.html --svg-dir TMP/io/d",
       2, "--svg-dir: `TMP/io/d/S1.html` is also the output --json; refusing to write two outputs to one file"},
      // Files it does not write (S1.svg in a batch of S2, keep.sbs) are no conflict: the batch runs.
      {"experiment TMP/io/d/keep.sbs --situation S2 --trials 1 --time 0.5 --jobs 1 --json TMP/io/d/S3.svg --svg-dir TMP/io/d",
       0, ""},
      {"generate-docs --language TMP/io/man/man5/sbs.5 --man-dir TMP/io/man", 2,
       "--man-dir: `TMP/io/man/man5/sbs.5` is the language page --language; refusing to overwrite an input"},
      {"improve TMP/io/wd/batch-00001.json --situation S1 --budget 14 --held-out 1 --time 0.5 --jobs 1 --dispatch true "
       "--shards 1 --work-dir TMP/io/wd",
       2, "--work-dir: `TMP/io/wd/batch-00001.json` is the rule file FILE; refusing to overwrite an input"},
  };
  for (auto& c : cases) {
    const std::string s1 = slurp(io / "d/S1.svg"), man = slurp(io / "man/man5/sbs.5"), batch = slurp(io / "wd/batch-00001.json");
    auto got = sbs(c.args);
    CAPTURE(c.args);
    CAPTURE(got.err);
    CHECK(got.code == c.code);
    if (!c.err.empty()) CHECK(got.err.find(expand(c.err)) != std::string::npos);
    CHECK(slurp(io / "d/S1.svg") == s1);
    CHECK(slurp(io / "d/keep.sbs") == paper);
    CHECK(slurp(io / "man/man5/sbs.5") == man);
    CHECK(slurp(io / "wd/batch-00001.json") == batch);
  }
  // Through a symlink in the folder: d/S1.svg -> the rule file elsewhere.
  fs::create_directories(io / "d2");
  fs::remove(io / "d2/S1.svg");
  fs::create_symlink(fs::absolute(io / "r.sbs"), io / "d2/S1.svg");
  auto got = sbs("experiment TMP/io/r.sbs --situation S1 --trials 1 --time 0.5 --jobs 1 --svg-dir TMP/io/d2");
  CAPTURE(got.err);
  CHECK(got.code == 2);
  CHECK(got.err.find("--svg-dir: `" + (io / "d2/S1.svg").string() + "` is the rule file FILE") != std::string::npos);
  CHECK(slurp(io / "r.sbs") == paper);
  CHECK_FALSE(temporaries_left());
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
