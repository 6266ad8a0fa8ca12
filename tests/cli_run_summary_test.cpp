// `sbs run`'s summary as a user reads it: a swarm's is a few lines of totals whatever its size,
// --verbose (or a small world) gives one block per robot.
#include <doctest/doctest.h>

#include <algorithm>
#include <string>

namespace {

const std::string paper = SBS_SOURCE_DIR + "/rules/yamada-saito.sbs";

sbs_test::cli_result run(const std::string& args) {
  static const auto scratch = sbs_test::make_scratch_dir("sbs_cli_run_summary");
  return sbs_test::run_cli("run " + paper + " " + args, scratch);
}

long lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

}  // namespace

TEST_CASE("swarm-400: the summary is the totals, a few lines; --verbose gives every robot's") {
  auto r = run("--scenario swarm-400 --time 2 --jobs 1");
  CAPTURE(r.out);
  CHECK(r.code == 1);  // the boxes are not at the goal after 2 s: the task failed
  CHECK(lines(r.out) <= 8);
  CHECK(r.out.rfind("scenario swarm-400 seed ", 0) == 0);
  CHECK(r.out.find("\n  400 robots\n") != std::string::npos);
  CHECK(r.out.find("    robot-time in situations: S") != std::string::npos);
  CHECK(r.out.find("    robots in each situation at the end: S") != std::string::npos);
  CHECK(r.out.find("(one block per robot: --verbose)") != std::string::npos);
  CHECK(r.out.find("  r1: ") == std::string::npos);

  auto v = run("--scenario swarm-400 --time 2 --jobs 1 --verbose");
  CHECK(v.code == 1);
  CHECK(lines(v.out) >= 1 + 2 * 400);  // the headline, then per robot its path and its shares
  CHECK(v.out.find("\n  r1: ") != std::string::npos);
  CHECK(v.out.find("\n  r400: ") != std::string::npos);
  CHECK(v.out.substr(0, v.out.find('\n')) == r.out.substr(0, r.out.find('\n')));  // the same run
}

TEST_CASE("a world of up to 8 robots gets one block per robot without --verbose") {
  auto r = run("--scenario " + SBS_SOURCE_DIR + "/sim/scenarios/eight-robots/s2.toml --time 1 --jobs 1");
  CAPTURE(r.out);
  CHECK(r.out.find("\n  r1: ") != std::string::npos);
  CHECK(r.out.find("\n  r8: ") != std::string::npos);
  CHECK(r.out.find("--verbose") == std::string::npos);
}
