// `sbs experiment` on a rule file whose situations are not named S1..S4: they are matched to
// the paper's global situations by their (M, T) condition, so the batch is the paper's.
#include <doctest/doctest.h>

#include <memory>

#include "lang_test_util.hpp"
#include "lab/experiment.hpp"
#include "sim/scenario.hpp"

using namespace sbs;

namespace {
// The paper's file with its situations renamed (the names say what each one is).
std::string renamed_text() {
  auto text = test::read_text(test::paper_path());
  for (auto [from, to] : {std::pair{"S1 = not M and T", "alone-easy = not M and T"},
                          std::pair{"S2 = M and T", "crowd-easy = M and T"},
                          std::pair{"S3 = M and not T", "crowd-hard = M and not T"},
                          std::pair{"S4 = not M and not T", "alone-hard = not M and not T"},
                          std::pair{"initial S4", "initial alone-hard"}}) {
    auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, std::string(from).size(), to);
  }
  return text;
}
}  // namespace

TEST_CASE("the paper's situations map to a file's own names by (M, T)") {
  auto out = compile_source(renamed_text(), "renamed.sbs");
  REQUIRE(out.rules);
  auto& m = out.rules->model;
  CHECK(sim::rule_situation(m, "S1") == "alone-easy");
  CHECK(sim::rule_situation(m, "S2") == "crowd-easy");
  CHECK(sim::rule_situation(m, "S3") == "crowd-hard");
  CHECK(sim::rule_situation(m, "S4") == "alone-hard");
  CHECK(sim::rule_situation(m, "S1-to-S3") == "S1-to-S3");  // not a situation: kept
  auto by = sim::behaviors_by_situation(*out.rules);
  REQUIRE(by.count("S3") == 1);  // keyed by the paper's names, as the report looks them up
  CHECK(by.at("S3").size() == 15);  // SBS-3: B-1..B-5 and B-10..B-19
}

TEST_CASE("a renamed file runs the same trial and the same change as the paper's file") {
  auto paper = compile_file(test::paper_path());
  auto renamed = compile_source(renamed_text(), "renamed.sbs");
  REQUIRE(paper.rules);
  REQUIRE(renamed.rules);
  auto dir = std::string(SBS_SOURCE_DIR) + "/sim/scenarios";
  auto s3 = sim::load_scenario(sim::situation_scenario_path(dir, "S3"));
  auto a = sim::run_trial(*paper.rules, s3, "S3", 0, 1, 60);
  auto b = sim::run_trial(*renamed.rules, s3, "S3", 0, 1, 60);
  CHECK(a.situation == "S3");
  CHECK(b.situation == "S3");
  CHECK(b.seed == a.seed);
  CHECK(b.end_s == a.end_s);
  // Time spent recognizing the true situation: measured under the file's own name.
  CHECK(a.true_s > 0);
  CHECK(b.true_s == a.true_s);
  auto change = sim::load_scenario(sim::transition_scenario_path(dir, "S1", "S3"));
  auto ca = sim::run_transition(*paper.rules, change, "S1", "S3", 1);
  auto cb = sim::run_transition(*renamed.rules, change, "S1", "S3", 1);
  CHECK(ca.recognized);
  CHECK(cb.recognized == ca.recognized);
  CHECK(cb.seconds == ca.seconds);
  CHECK(cb.robot_seconds == ca.robot_seconds);
}
