// The batch's summary figure (view/summary_svg.*, sbs experiment --svg-dir DIR/summary.svg) and
// the comparison's (view/compare_svg.*, sbs compare --svg):
// each situation's success bar and Wilson interval, a dot per successful trial with the
// median, each change's slowest and per-robot recognition times, drawn to scale.
#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "lab/experiment.hpp"
#include "view/summary_svg.hpp"
#include "svg_test_util.hpp"

#include <nlohmann/json.hpp>

using namespace sbs;
using svg_test::attribute;
using svg_test::number;

namespace {


std::size_t count(const std::string& s, const std::string& what, std::size_t from, std::size_t to) {
  std::size_t n = 0;
  for (auto p = s.find(what, from); p != std::string::npos && p < to; p = s.find(what, p + 1)) ++n;
  return n;
}

// The element group `<g class="KIND" data-ATTR="NAME">` ... `</g>`: its start and end.
std::pair<std::size_t, std::size_t> group(const std::string& svg, const std::string& kind, const std::string& attr,
                                          const std::string& name) {
  const auto a = svg.find("<g class=\"" + kind + "\" data-" + attr + "=\"" + name + "\">");
  REQUIRE(a != std::string::npos);
  return {a, svg.find("</g>", a)};
}

sim::trial_result trial(const std::string& sit, int index, bool success, double s) {
  sim::trial_result t;
  t.situation = sit;
  t.index = index;
  t.success = success;
  t.success_s = success ? s : -1;
  t.end_s = success ? s : 600;
  return t;
}

}  // namespace

TEST_CASE("the summary draws success with its interval, the times to success and the changes to scale") {
  sim::experiment_data d;
  d.config.situations = {"S1", "S3"};
  // S1: 3 of 4 (at 100, 200, 300 s), S3: 0 of 4 (each ran out at 600 s).
  d.trials = {trial("S1", 0, true, 100), trial("S1", 1, true, 200), trial("S1", 2, false, 0), trial("S1", 3, true, 300)};
  for (int i = 0; i < 4; ++i) d.trials.push_back(trial("S3", i, false, 0));
  sim::transition_result seen;
  seen.from = "S1", seen.to = "S3", seen.recognized = true, seen.seconds = 80;
  seen.robot_seconds = {{"r1", 20}, {"r2", 80}};
  sim::transition_result missed;
  missed.from = "S3", missed.to = "S1", missed.recognized = false, missed.robot_seconds = {{"r1", 40}, {"r2", -1}};
  d.transitions = {seen, missed};
  std::ostringstream o;
  sim::write_summary_svg(o, d, "test <batch>");
  const std::string svg = o.str();
  CHECK(svg.find("<title>test &lt;batch&gt;</title>") != std::string::npos);

  // Success: the bar is 3/4 of the axis, the interval's ends are Wilson's.
  auto [s1, s1_end] = group(svg, "success", "situation", "S1");
  auto [s3, s3_end] = group(svg, "success", "situation", "S3");
  const auto bar = svg.find("<rect ", s1);
  const auto panel_axis = svg.find("<line ", s3_end);  // 0 to 100% under the last row
  const double x0 = number(svg, panel_axis, "x1"), full = number(svg, panel_axis, "x2") - x0;
  CHECK(number(svg, bar, "x") == x0);
  CHECK(number(svg, bar, "width") / full == doctest::Approx(0.75).epsilon(1e-3));
  const auto [lo, hi] = sim::wilson_interval(3, 4);
  const auto interval = svg.find("<line class=\"interval\"", s1);
  CHECK((number(svg, interval, "x1") - x0) / full == doctest::Approx(lo).epsilon(1e-3));
  CHECK((number(svg, interval, "x2") - x0) / full == doctest::Approx(hi).epsilon(1e-3));
  CHECK(svg.find("S1 3/4", s1) < s1_end);
  CHECK(number(svg, svg.find("<rect ", s3), "width") == 0);
  CHECK(svg.find("S3 0/4", s3) < s3_end);

  // Times: a dot per success, the median (200 s) at 200/600 of the axis (the longest run: 600 s).
  auto [t1, t1_end] = group(svg, "times", "situation", "S1");
  CHECK(count(svg, "<circle ", t1, t1_end) == 3);
  CHECK((number(svg, svg.find("<line class=\"median\"", t1), "x1") - x0) / full == doctest::Approx(200.0 / 600).epsilon(1e-3));
  CHECK(svg.find("1 failed", t1) < t1_end);
  auto [t3, t3_end] = group(svg, "times", "situation", "S3");
  CHECK(count(svg, "<circle ", t3, t3_end) == 0);
  CHECK(svg.find("no success, 4 failed", t3) < t3_end);

  // Changes: the slowest robot as a bar (80 of the axis' 80 s), a dot per robot that recognized it.
  auto [c1, c1_end] = group(svg, "change", "change", "S1-to-S3");
  CHECK(number(svg, svg.find("<rect ", c1), "width") / full == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(count(svg, "<circle ", c1, c1_end) == 2);
  auto [c2, c2_end] = group(svg, "change", "change", "S3-to-S1");
  CHECK(count(svg, "<rect ", c2, c2_end) == 0);
  CHECK(count(svg, "<circle ", c2, c2_end) == 1);
  CHECK(svg.find("not recognized", c2) < c2_end);
}

TEST_CASE("sbs experiment --svg-dir writes summary.svg beside the plots") {
  const auto dir = sbs_test::make_scratch_dir("sbs_summary_svg");
  auto r = sbs_test::run_cli("experiment " + std::string(SBS_SOURCE_DIR) +
                                 "/rules/yamada-saito.sbs --situation S1 --trials 2 --time 5 --jobs 1 --svg-dir " +
                                 (dir / "plots").string(),
                             dir);
  CHECK(r.code == 0);
  REQUIRE(std::filesystem::exists(dir / "plots" / "summary.svg"));
  const std::string svg = sbs_test::read_file((dir / "plots" / "summary.svg").string());
  CHECK(svg.find("data-situation=\"S1\"") != std::string::npos);
  CHECK(svg.find("S1 0/2") != std::string::npos);  // 5 s is too short to bring the box home
  CHECK(svg.find("class=\"change\"") == std::string::npos);  // one situation: no changes run
}

TEST_CASE("sbs compare --svg: both files side by side, the paired difference where the JSON has it") {
  const auto dir = sbs_test::make_scratch_dir("sbs_compare_svg");
  const std::string src = SBS_SOURCE_DIR;
  // S1 for 200 s: the paper's file and steady-push, 4 trials on the same worlds.
  auto r = sbs_test::run_cli("compare " + src + "/rules/yamada-saito.sbs " + src +
                                 "/rules/steady-push.sbs --situation S1 --trials 4 --time 200 --jobs 1 --json " +
                                 (dir / "c.json").string() + " --svg " + (dir / "c.svg").string(),
                             dir);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(sbs_test::read_file((dir / "c.json").string()));
  const std::string svg = sbs_test::read_file((dir / "c.svg").string());
  auto [rates, rates_end] = group(svg, "rates", "situation", "S1");
  // A's and B's bars to the rates of the JSON, on the 0-100% axis under the panel.
  const auto rate_axis = svg.find("<line ", rates_end);
  const double x0 = number(svg, rate_axis, "x1"), full = number(svg, rate_axis, "x2") - x0;
  const auto& s1 = j["situations"][0];
  CHECK(number(svg, svg.find("<rect class=\"a\"", rates), "width") / full == doctest::Approx(s1["a"]["success_rate"].get<double>()).epsilon(1e-3));
  CHECK(number(svg, svg.find("<rect class=\"b\"", rates), "width") / full == doctest::Approx(s1["b"]["success_rate"].get<double>()).epsilon(1e-3));
  // The difference's dot and interval on the -100..100% axis.
  auto [diff, diff_end] = group(svg, "difference", "situation", "S1");
  const auto diff_axis = svg.find("<line ", svg.find("stroke-dasharray", diff_end) + 1);
  const double d0 = number(svg, diff_axis, "x1"), dw = number(svg, diff_axis, "x2") - d0;
  auto at = [&](double v) { return d0 + (v + 1) / 2 * dw; };
  CHECK(number(svg, svg.find("<circle ", diff), "cx") == doctest::Approx(at(s1["difference"].get<double>())).epsilon(1e-3));
  const auto whisker = svg.find("<line ", diff);
  CHECK(number(svg, whisker, "x1") == doctest::Approx(at(s1["interval"][0].get<double>())).epsilon(1e-3));
  CHECK(number(svg, whisker, "x2") == doctest::Approx(at(s1["interval"][1].get<double>())).epsilon(1e-3));
  CHECK(svg.find(s1["verdict"].get<std::string>(), diff) < diff_end);
}
