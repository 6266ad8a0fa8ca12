// The simulator's scaling figure (view/scaling_svg.*, bench_sim_bench --curve-svg): the points
// at their place on log-log axes with their values, the lines broken at a gap, each gap marked
// on the axis with its reason under the figure, the legend, the axes' labels and the caption,
// all from given numbers.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "view/scaling_svg.hpp"
#include "view/text_extent.hpp"
#include "svg_test_util.hpp"

using namespace sbs;
using svg_test::attribute;
using svg_test::number;

namespace {


std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// The group `<g class="KIND" data-series="NAME" data-robots="N"`: its start and end.
std::pair<std::size_t, std::size_t> group(const std::string& svg, const std::string& kind, const std::string& series, int robots) {
  const auto a = svg.find("<g class=\"" + kind + "\" data-series=\"" + series + "\" data-robots=\"" + std::to_string(robots) + "\"");
  REQUIRE_MESSAGE(a != std::string::npos, kind << " " << series << " " << robots);
  return {a, svg.find("</g>", a)};
}

// The centre of a point's marker (its circle, or its square's middle).
std::pair<double, double> centre(const std::string& svg, const std::string& series, int robots) {
  const auto [a, end] = group(svg, "point", series, robots);
  const auto c = svg.find("<circle ", a);
  if (c < end) return {number(svg, c, "cx"), number(svg, c, "cy")};
  const auto r = svg.find("<rect ", a);
  REQUIRE(r < end);
  return {number(svg, r, "x") + 4, number(svg, r, "y") + 4};
}

// Coordinates are written to 0.1 px.
bool near(double a, double b) { return std::abs(a - b) < 0.15; }

// The x of the horizontal axis's tick labelled `label`.
double tick_x(const std::string& svg, const std::string& label) {
  const auto axis = svg.find("<g class=\"x-axis\">");
  REQUIRE(axis != std::string::npos);
  const auto t = svg.find(">" + label + "</text>", axis);
  REQUIRE(t < svg.find("</g>", axis));
  return number(svg, svg.rfind("<text ", t), "x");
}

sim::scaling_figure figure() {
  sim::scaling_figure f;
  f.title = "Simulated robot-seconds per CPU second";
  f.y_label = "robot-seconds simulated per CPU second";
  f.series = {{"sbs, wander", {{4, 20000, ""}, {400, 15200, ""}, {100000, 4700, ""}}},
              {"Enki <wander>", {{4, 18000, ""}, {400, 1000, ""}, {100000, -1, "one cycle took 25.8 s at 10,000"}}},
              {"sbs, rules", {{4, 25000, ""}, {400, -1, "skipped"}, {100000, 5000, ""}}}};
  f.caption = {"bench_sim_bench --only curve --curve-svg x.svg", "commit abc123"};
  return f;
}

std::string draw(const sim::scaling_figure& f) {
  std::ostringstream o;
  sim::write_scaling_svg(o, f);
  return o.str();
}

}  // namespace

TEST_CASE("the scaling figure puts each point at its place on log-log axes, with its value") {
  const std::string svg = draw(figure());
  CHECK(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0) == 0);
  CHECK(svg.find("<title>Simulated robot-seconds per CPU second</title>") != std::string::npos);
  CHECK(svg.find(">robot-seconds simulated per CPU second</text>") != std::string::npos);
  CHECK(svg.find(">robots in the world (log scale)</text>") != std::string::npos);
  // Whole decades: 1 to 100,000 robots; 100 to 100,000 robot-s/s (a decade under the slowest
  // point, 1,000, for the gaps' marks).
  const double x1 = tick_x(svg, "1"), x100 = tick_x(svg, "100"), x1000 = tick_x(svg, "1,000");
  CHECK(tick_x(svg, "100,000") - x1 == doctest::Approx(5 * (x100 - x1) / 2));
  const double decade_x = x1000 - x100;
  auto [sx4, sy4] = centre(svg, "sbs, wander", 4);
  auto [sx400, sy400] = centre(svg, "sbs, wander", 400);
  auto [sx1e5, sy1e5] = centre(svg, "sbs, wander", 100000);
  CHECK(near(sx4, x1 + std::log10(4.0) * decade_x));
  CHECK(near(sx400, x100 + std::log10(4.0) * decade_x));
  CHECK(near(sx1e5, x1 + 5 * decade_x));
  const auto y_axis = svg.find("<g class=\"y-axis\">"), y_end = svg.find("</g>", y_axis);
  CHECK(svg.find(">100</text>", y_axis) < y_end);
  CHECK(svg.find(">100,000</text>", y_axis) < y_end);
  CHECK(svg.find(">10</text>", y_axis) > y_end);
  CHECK(svg.find(">1,000,000</text>", y_axis) > y_end);
  // Upward is faster, by the log of the ratio.
  auto [ex400, ey400] = centre(svg, "Enki &lt;wander&gt;", 400);
  CHECK(near(ex400, sx400));
  const double decade_y = (ey400 - sy400) / std::log10(15.2);
  CHECK(decade_y > 0);
  CHECK(near(sy4 - sy1e5, -std::log10(20000.0 / 4700) * decade_y));
  auto [ex4, ey4] = centre(svg, "Enki &lt;wander&gt;", 4);
  CHECK(near(ey4 - sy4, std::log10(20000.0 / 18000) * decade_y));
  // Each point's value, rounded to 3 digits.
  for (const char* v : {">20,000</text>", ">15,200</text>", ">4,700</text>", ">18,000</text>", ">25,000</text>", ">5,000</text>"})
    CHECK_MESSAGE(count(svg, v) == 1, v);
  CHECK(count(svg, "<g class=\"point\"") == 7);
  // A legend entry per line, with the name escaped.
  for (const char* s : {"sbs, wander", "Enki &lt;wander&gt;", "sbs, rules"}) {
    const auto l = svg.find(std::string("<g class=\"legend\" data-series=\"") + s + "\">");
    REQUIRE(l != std::string::npos);
    CHECK(svg.find(std::string(">") + s + "</text>", l) < svg.find("</g>", l));
  }
  // The caption, under everything else.
  const auto cap = svg.find(">bench_sim_bench --only curve --curve-svg x.svg</text>");
  REQUIRE(cap != std::string::npos);
  CHECK(svg.find(">commit abc123</text>") > cap);
}

TEST_CASE("a size not measured is marked on the axis, explained under the figure, and breaks its line") {
  const std::string svg = draw(figure());
  auto [a, end] = group(svg, "missing", "Enki &lt;wander&gt;", 100000);
  CHECK(svg.find(">(1)</text>", a) < end);
  CHECK(svg.find(">(1) Enki &lt;wander&gt; at 100,000 robots: not measured: one cycle took 25.8 s at 10,000</text>") !=
        std::string::npos);
  auto [b, b_end] = group(svg, "missing", "sbs, rules", 400);
  CHECK(svg.find(">(2)</text>", b) < b_end);
  CHECK(svg.find(">(2) sbs, rules at 400 robots: not measured: skipped</text>") != std::string::npos);
  // The mark (the third line's hollow triangle) sits at its size, no point drawn there.
  const auto triangle = svg.find("<polygon ", b);
  REQUIRE(triangle < b_end);
  CHECK(near(std::stod(attribute(svg, triangle, "points")), centre(svg, "sbs, wander", 400).first));
  CHECK(attribute(svg, triangle, "fill") == "#fff");
  CHECK(svg.find("<g class=\"point\" data-series=\"sbs, rules\" data-robots=\"400\"") == std::string::npos);
  CHECK(svg.find(">hollow, on the axis: not measured (see below)</text>") != std::string::npos);
  CHECK(draw(sim::scaling_figure{"t", "y", {{"one", {{4, 10, ""}}}}, {}}).find("not measured") == std::string::npos);
  // Lines: sbs wander whole; Enki ends before its gap; the rules' line is broken in two.
  CHECK(count(svg, "<polyline class=\"line\" data-series=\"sbs, wander\"") == 1);
  CHECK(count(svg, "<polyline class=\"line\" data-series=\"Enki &lt;wander&gt;\"") == 1);
  CHECK(count(svg, "<polyline class=\"line\" data-series=\"sbs, rules\"") == 2);
  const auto enki_line = svg.find("<polyline class=\"line\" data-series=\"Enki &lt;wander&gt;\"");
  const std::string enki_points = attribute(svg, enki_line, "points");
  CHECK(std::count(enki_points.begin(), enki_points.end(), ',') == 2);
}

TEST_CASE("long reasons and captions wrap inside the figure, every word kept") {
  auto f = figure();
  std::string words;
  for (int i = 0; i < 60; ++i) words += fmt::format("word{} ", i);
  f.series[1].points[2].missing = words;
  f.caption.push_back(words);
  const std::string svg = draw(f);
  const double width = number(svg, 0, "width");
  std::string caption_text;
  std::size_t caption_lines = 0;
  for (auto p = svg.find("<text "); p != std::string::npos; p = svg.find("<text ", p + 1)) {
    const auto open_end = svg.find('>', p), close = svg.find("</text>", p);
    const std::string text = svg.substr(open_end + 1, close - open_end - 1);
    CHECK_MESSAGE(number(svg, p, "x") + sim::estimated_text_width_px(text, 11) <= width, text);
    if (svg.substr(p, open_end - p).find("class=\"caption\"") != std::string::npos && text.rfind("word", 0) == 0) {
      caption_text += text + " ";
      ++caption_lines;
    }
  }
  CHECK(caption_lines >= 2);
  CHECK(caption_text == words);
}

TEST_CASE("a scaling figure refuses what it cannot draw") {
  auto f = figure();
  f.series[0].points[0].robots = 0;
  CHECK_THROWS_AS(draw(f), std::invalid_argument);
  sim::scaling_figure none;
  none.series = {{"Enki", {{4, -1, "too slow"}}}};
  CHECK_THROWS_AS(draw(none), std::invalid_argument);
  auto many = figure();
  while (many.series.size() < 7) many.series.push_back(many.series[0]);
  CHECK_THROWS_AS(draw(many), std::invalid_argument);
}
