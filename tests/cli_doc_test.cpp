// The docs' examples are run and their output compared, so they cannot drift (issue 22).
// An example is a fenced block whose first line starts with `$ build/sbs `, in README.md,
// rules/README.md or docs/*.md. In it, each `$ build/sbs ARGS` line is run (from a scratch folder that links the
// source tree's rules/, sim/, tests/; stdout and stderr together) and the lines up to the
// next `$` line or the block's end are its expected output, exactly, except: a line `...`
// stands for any number of lines, and a line ending in `...` for any line that starts with
// the text before it. Blank lines between commands are not compared. In such a block a
// `$ python3 ARGS` line is run too, in the same folder (the analysis examples read what the
// `sbs` lines before them wrote).
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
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

struct example {
  std::string where;  // file:line
  std::string program;  // "sbs" or "python3"
  std::string args;
  std::vector<std::string> expected;
};

std::vector<example> examples_in(const fs::path& file) {
  std::vector<example> out;
  auto lines = lines_of(slurp(file));
  const std::string prompt = "$ build/sbs ", python = "$ python3 ";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind("```", 0) != 0 || i + 1 >= lines.size() || lines[i + 1].rfind(prompt, 0) != 0) continue;
    std::size_t j = i + 1;
    for (; j < lines.size() && lines[j].rfind("```", 0) != 0; ++j) {
      const bool is_sbs = lines[j].rfind(prompt, 0) == 0, is_python = lines[j].rfind(python, 0) == 0;
      if (is_sbs || is_python) {
        out.push_back({fs::relative(file, SBS_SOURCE_DIR).string() + ":" + std::to_string(j + 1),
                       is_sbs ? "sbs" : "python3", lines[j].substr((is_sbs ? prompt : python).size()), {}});
      } else if (!out.empty()) {
        out.back().expected.push_back(lines[j]);
      }
    }
    i = j;
  }
  for (auto& e : out)
    while (!e.expected.empty() && e.expected.back().empty()) e.expected.pop_back();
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

}  // namespace

TEST_CASE("every `$ build/sbs` example in README.md and docs/*.md prints what the docs say") {
  std::vector<fs::path> files{fs::path(SBS_SOURCE_DIR) / "README.md", fs::path(SBS_SOURCE_DIR) / "rules/README.md"};
  for (auto& e : fs::directory_iterator(fs::path(SBS_SOURCE_DIR) / "docs"))
    if (e.path().extension() == ".md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::size_t count = 0;
  for (auto& f : files)
    for (auto& ex : examples_in(f)) {
      ++count;
      auto out = scratch() / "out.txt";
      // Debian's python3, where python3-pandas is (script/bootstrap --test), before any other on PATH.
      const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const std::string program = ex.program == "sbs" ? std::string(SBS_BINARY_DIR) + "/sbs" : python;
      std::string cmd = "cd " + scratch().string() + " && " + program + " " + ex.args + " </dev/null >" + out.string() +
                        " 2>&1";
      std::system(cmd.c_str());
      auto got = lines_of(slurp(out));
      CAPTURE(ex.where);
      CAPTURE(ex.args);
      std::string got_text = slurp(out);
      CAPTURE(got_text);
      CHECK(matches(ex.expected, 0, got, 0));
    }
  // README's three and rules/README's one at least: a test that finds none checks nothing.
  CHECK(count >= 4);
}
