// The docs' examples are run and their output compared, so they cannot drift. Each of
// README.md, rules/README.md and docs/*.md is read top to bottom, in a scratch folder that
// links the source tree's rules/, sim/, tests/, docs/:
// - A fenced block whose info string has `file=NAME` (```` ```sbs file=my-s1.sbs ````) is
//   written to NAME, as a reader saves it; a later block of the same name replaces it.
// - A fenced block whose first line starts with `$ build/sbs ` or `$ curl ` is an example:
//   each `$ build/sbs ARGS`, `$ python3 ARGS` or `$ curl ARGS` line is run (stdout and
//   stderr together) and the lines up to the next `$` line or the block's end are its
//   expected output, exactly, except: a line `...` stands for any number of lines, and a
//   line ending in `...` for any line that starts with the text before it. Blank lines
//   between commands are not compared.
// - A command ending in ` &` runs in the background (a server: `sbs studio`); its expected
//   lines are what it has printed so far. While one runs, every command is tried again until
//   its output matches (the server needs a moment to start, a save a quiet second to be
//   taken), up to a minute: that limit only keeps a broken example from hanging the suite.
//   `$ kill %1` stops the background command (SIGTERM) and waits for it; so does the end of
//   the file.
#include <doctest/doctest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One thing a doc asks the reader to do: save a file, or run a command and see its output.
struct step {
  std::string where;    // file:line
  std::string program;  // "sbs", "python3", "curl", "kill" or "write" (a file block)
  std::string args;     // the command's arguments, or the file's name
  std::vector<std::string> expected;  // the output, or the file's lines
  bool background = false;
};

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

std::vector<step> steps_in(const fs::path& file) {
  std::vector<step> out;
  auto lines = lines_of(slurp(file));
  const std::string where = fs::relative(file, SBS_SOURCE_DIR).string() + ":";
  const std::vector<std::pair<std::string, std::string>> prompts{
      {"$ build/sbs ", "sbs"}, {"$ python3 ", "python3"}, {"$ curl ", "curl"}, {"$ kill ", "kill"}};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!starts_with(lines[i], "```")) continue;
    std::size_t end = i + 1;
    while (end < lines.size() && !starts_with(lines[end], "```")) ++end;
    const std::string info = lines[i].substr(3);
    if (auto at = info.find("file="); at != std::string::npos) {
      auto name = info.substr(at + 5, info.find(' ', at) == std::string::npos ? std::string::npos : info.find(' ', at) - at - 5);
      out.push_back({where + std::to_string(i + 1), "write", name, {lines.begin() + i + 1, lines.begin() + end}});
    } else if (i + 1 < end && (starts_with(lines[i + 1], "$ build/sbs ") || starts_with(lines[i + 1], "$ curl "))) {
      bool in_example = false;
      for (std::size_t j = i + 1; j < end; ++j) {
        auto prompt = std::find_if(prompts.begin(), prompts.end(), [&](auto& p) { return starts_with(lines[j], p.first); });
        if (prompt != prompts.end()) {
          step s{where + std::to_string(j + 1), prompt->second, lines[j].substr(prompt->first.size()), {}};
          if (s.args.size() > 2 && s.args.compare(s.args.size() - 2, 2, " &") == 0) {
            s.background = true;
            s.args.resize(s.args.size() - 2);
          }
          out.push_back(s);
          in_example = true;
        } else if (in_example) {
          out.back().expected.push_back(lines[j]);
        }
      }
      for (auto& s : out)
        if (s.program != "write")
          while (!s.expected.empty() && s.expected.back().empty()) s.expected.pop_back();
    }
    i = end;
  }
  return out;
}

// Does `got` match `want` with `...` wildcards (see the file's comment)?
bool matches(const std::vector<std::string>& want, std::size_t w, const std::vector<std::string>& got, std::size_t g) {
  if (w == want.size()) return g == got.size();
  if (want[w] == "...") {
    for (std::size_t k = g; k <= got.size(); ++k)
      if (matches(want, w + 1, got, k)) return true;
    return false;
  }
  if (g == got.size()) return false;
  const std::string& pat = want[w];
  bool ok = pat.size() > 3 && pat.compare(pat.size() - 3, 3, "...") == 0
                ? got[g].rfind(pat.substr(0, pat.size() - 3), 0) == 0
                : got[g] == pat;
  return ok && matches(want, w + 1, got, g + 1);
}

fs::path scratch() {
  static const fs::path dir = [] {
    auto d = fs::temp_directory_path() / ("sbs_doc_test_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    for (const char* sub : {"rules", "sim", "tests", "docs"}) fs::create_directory_symlink(fs::path(SBS_SOURCE_DIR) / sub, d / sub);
    std::atexit([] { fs::remove_all(fs::temp_directory_path() / ("sbs_doc_test_" + std::to_string(::getpid()))); });
    return d;
  }();
  return dir;
}

std::string program_path(const std::string& program) {
  if (program == "sbs") return std::string(SBS_BINARY_DIR) + "/sbs";
  // Debian's python3, where python3-pandas is (script/bootstrap --test), before any other on PATH.
  if (program == "python3") return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  return program;
}

/// A command started with ` &`: its process and the file its output goes to.
struct background_job {
  pid_t pid = -1;
  fs::path output;
  void stop() {
    if (pid <= 0) return;
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    pid = -1;
  }
};

background_job start(const step& s, std::size_t n) {
  background_job job;
  job.output = scratch() / ("background_" + std::to_string(n) + ".txt");
  const std::string cmd = "cd " + scratch().string() + " && exec " + program_path(s.program) + " " + s.args +
                          " </dev/null >" + job.output.string() + " 2>&1";
  job.pid = ::fork();
  if (job.pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return job;
}

}  // namespace

TEST_CASE("every example in README.md, rules/README.md and docs/*.md prints what the docs say") {
  std::vector<fs::path> files{fs::path(SBS_SOURCE_DIR) / "README.md", fs::path(SBS_SOURCE_DIR) / "rules/README.md"};
  for (auto& e : fs::directory_iterator(fs::path(SBS_SOURCE_DIR) / "docs"))
    if (e.path().extension() == ".md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::size_t count = 0, tutorial = 0;
  for (auto& f : files) {
    background_job job;
    std::size_t jobs = 0;
    for (auto& s : steps_in(f)) {
      CAPTURE(s.where);
      CAPTURE(s.args);
      if (s.program == "write") {
        std::ofstream out(scratch() / s.args, std::ios::binary);
        for (auto& l : s.expected) out << l << '\n';
        CHECK(out.good());
        continue;
      }
      ++count;
      if (f.filename() == "tutorial.md") ++tutorial;
      if (s.program == "kill") {
        CHECK(s.args == "%1");
        CHECK(job.pid > 0);
        job.stop();
        continue;
      }
      if (s.background) {
        REQUIRE(job.pid <= 0);  // one server at a time
        job = start(s, ++jobs);
      }
      auto out = s.background ? job.output : scratch() / "out.txt";
      // In braces, so that the redirections hold for a whole pipeline (`curl ... | jq ...`).
      const std::string cmd = "cd " + scratch().string() + " && { " + program_path(s.program) + " " + s.args +
                              "; } </dev/null >" + out.string() + " 2>&1";
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      bool ok = false;
      std::string got_text;
      for (;;) {
        if (!s.background) std::system(cmd.c_str());
        got_text = slurp(out);
        ok = matches(s.expected, 0, lines_of(got_text), 0);
        if (ok || job.pid <= 0 || std::chrono::steady_clock::now() > deadline) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
      CAPTURE(got_text);
      CHECK(ok);
    }
    job.stop();
  }
  // README's, rules/README's and the tutorial's: a test that finds none checks nothing.
  CHECK(count >= 10);
  CHECK(tutorial >= 8);
}
