// lint on real files: the paper's rules (what docs/lint.md quotes) and the golden files of
// tests/golden/lint, whose `# expect: CODE SUBJECT` comments list exactly what lint must find.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "lang/lint.hpp"

using namespace sbs;

namespace {
std::set<std::pair<std::string, std::string>> found(const lint_result& r) {
  std::set<std::pair<std::string, std::string>> s;
  for (auto& d : r.diagnostics) s.insert({d.code, d.subject});
  return s;
}
}  // namespace

TEST_CASE("the paper's SBS-3: B-14 never wins, B-18 and B-19 take it") {
  std::string path = std::string(SBS_SOURCE_DIR) + "/rules/yamada-saito.sbs";
  auto r = lint_source(sbs_test::read_file(path), path);
  CHECK_FALSE(has_errors(r.diagnostics));
  const diagnostic* b14 = nullptr;
  for (auto& d : r.diagnostics)
    if (d.code == "dead-rule" && d.subject == "B-14") b14 = &d;
  REQUIRE(b14);
  CHECK(b14->message.rfind("B-14 never wins in SBS-3: one of B-18 and B-19 always applies and ranks above it", 0) == 0);
  // Its states go to every behavior that wins one of them, B-18 and B-19 among them.
  CHECK(b14->message.find("; its states go to ") != std::string::npos);
  CHECK(b14->notes.size() >= 2);
  CHECK(b14->pos.line > 0);
  REQUIRE(r.coverage.size() == 4);
  // 16 states: exactly one of the four light states and no-light (the light groups cover all
  // eight sensors), robot(g) excludes robot-leaving(g) for forward and back (3 ways each),
  // and 7 free states (4 objects, no-rotation, left-robot, right-robot): 128 * 5 * 3 * 3.
  for (auto& c : r.coverage) CHECK(c.feasible == 128u * 5 * 3 * 3);
  MESSAGE("paper findings: " << r.diagnostics.size());
  for (auto& d : r.diagnostics) MESSAGE(d.code << " " << d.subject << ": " << d.message);
}

TEST_CASE("golden lint files: exactly the expected findings") {
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(std::string(SBS_SOURCE_DIR) + "/tests/golden/lint")) {
    if (e.path().extension() != ".sbs") continue;
    ++files;
    auto text = sbs_test::read_file(e.path().string());
    std::set<std::pair<std::string, std::string>> expected;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);)
      if (line.rfind("# expect: ", 0) == 0) {
        std::istringstream w(line.substr(10));
        std::string code, subject;
        w >> code >> subject;
        expected.insert({code, subject});
      }
    auto r = lint_source(text, e.path().filename().string());
    INFO(e.path().filename().string());
    for (auto& d : r.diagnostics) INFO(d.code << " " << d.subject << ": " << d.message);
    CHECK(found(r) == expected);
    for (auto& d : r.diagnostics) {
      CHECK(d.pos.known());
      CHECK_FALSE(d.subject.empty());
      CHECK(d.file == e.path().filename().string());
    }
  }
  CHECK(files >= 3);
}
