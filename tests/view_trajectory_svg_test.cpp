// The trajectory plot (view/trajectory_svg.*, view/situation_timeline_svg.*): a long run stays
// small and legible (thinned within the drawing's resolution, every robot's path drawn to its
// last pose, trails fading with age or a window), the box's path whole, and under the table a
// strip per robot with its situations, changes and the scenario's events.
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lang/compile.hpp"
#include "lang_test_util.hpp"
#include "sim/runner.hpp"
#include "sim/scenario.hpp"
#include "view/path_simplify.hpp"
#include "view/text_extent.hpp"
#include "view/trajectory_svg.hpp"
#include "svg_test_util.hpp"

using namespace sbs;
using svg_test::attribute;

namespace {

sim::run_result run_with_paths(const std::string& scenario_file, double seconds, std::uint64_t seed) {
  auto out = compile_file(test::paper_path());
  REQUIRE(out.rules);
  sim::run_options o;
  o.keep_paths = true;
  o.time_limit_s = seconds;
  return sim::run_scenario(*out.rules, sim::load_scenario(scenario_file), seed, o);
}

std::string plot(const sim::scenario& s, const sim::run_result& r, const sim::trajectory_style& style = {}) {
  std::ostringstream o;
  sim::write_trajectory_svg(o, s, r, style);
  return o.str();
}

std::string scenario_file(const std::string& name) { return std::string(SBS_SOURCE_DIR) + "/sim/scenarios/" + name; }

// The value of attribute `name` in the element that starts at `at`.

std::vector<sim::plot_point> parse_points(const std::string& text) {
  std::vector<sim::plot_point> pts;
  std::istringstream in(text);
  double x, y;
  char comma;
  while (in >> x >> comma >> y) pts.push_back({x, y});
  return pts;
}

// Every element `<TAG ... class="CLASS"` between `from` and `to`, by position.
std::vector<std::size_t> elements(const std::string& svg, const std::string& start, std::size_t from = 0,
                                  std::size_t to = std::string::npos) {
  std::vector<std::size_t> at;
  for (auto p = svg.find(start, from); p != std::string::npos && p < to; p = svg.find(start, p + 1)) at.push_back(p);
  return at;
}

// One robot's trail group: its polylines, with their stroke-opacity (1 when not given).
struct trail_piece {
  std::vector<sim::plot_point> points;
  double opacity = 1;
};
std::vector<trail_piece> trail_of(const std::string& svg, const std::string& robot) {
  const auto g = svg.find("<g class=\"trail\" data-robot=\"" + robot + "\"");
  REQUIRE(g != std::string::npos);
  const auto end = svg.find("</g>", g);
  std::vector<trail_piece> pieces;
  for (auto p : elements(svg, "<polyline", g, end)) {
    trail_piece t{parse_points(attribute(svg, p, "points"))};
    const auto close = svg.find('>', p);
    const auto o = svg.find("stroke-opacity=\"", p);
    if (o != std::string::npos && o < close) t.opacity = std::stod(svg.substr(o + 16));
    pieces.push_back(std::move(t));
  }
  return pieces;
}

// A <text>'s estimated box, px: its anchor, font and content as the SVG gives them.
struct text_box {
  std::string text;
  double x0, x1, y0, y1;
};
std::vector<text_box> text_boxes(const std::string& svg) {
  const auto timeline = svg.find("<g class=\"timeline\"");  // its texts are 10 px, the rest 12 px
  std::vector<text_box> out;
  for (auto p : elements(svg, "<text ")) {
    const auto close = svg.find('>', p);
    auto has = [&](const std::string& a) {
      const auto at = svg.find(" " + a + "=\"", p);
      return at != std::string::npos && at < close;
    };
    std::string text = svg.substr(close + 1, svg.find("</text>", close) - close - 1);
    for (const std::string e : {"&lt;", "&gt;", "&amp;", "&quot;"})
      for (auto q = text.find(e); q != std::string::npos; q = text.find(e, q + 1)) text.replace(q, e.size(), "x");
    const double size = has("font-size") ? std::stod(attribute(svg, p, "font-size")) : timeline != std::string::npos && p > timeline ? 10 : 12;
    const double w = sim::estimated_text_width_px(text, size, has("font-weight"));
    const double x = std::stod(attribute(svg, p, "x")), y = std::stod(attribute(svg, p, "y"));
    const std::string anchor = has("text-anchor") ? attribute(svg, p, "text-anchor") : "start";
    const double x0 = anchor == "end" ? x - w : anchor == "middle" ? x - w / 2 : x;
    out.push_back({text, x0, x0 + w, y - size, y + 0.3 * size});
  }
  return out;
}

double distance_to_segment(const sim::plot_point& p, const sim::plot_point& a, const sim::plot_point& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0;
  u = std::max(0.0, std::min(1.0, u));
  return std::hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy);
}

}  // namespace

TEST_CASE("simplify_polyline keeps the ends and every dropped point within the tolerance") {
  std::vector<sim::plot_point> pts;
  for (int i = 0; i <= 1000; ++i) pts.push_back({i * 0.1, std::sin(i * 0.01) * 20 + (i % 2) * 0.3});
  const auto kept = sim::simplify_polyline(pts, 0.5);
  REQUIRE(kept.size() >= 2);
  CHECK(kept.front() == 0);
  CHECK(kept.back() == pts.size() - 1);
  CHECK(kept.size() < pts.size() / 10);  // a smooth curve with 0.3 px of jitter
  for (std::size_t i = 0, s = 0; i < pts.size(); ++i) {
    while (s + 1 < kept.size() && kept[s + 1] < i) ++s;
    const std::size_t b = s + 1 < kept.size() ? kept[s + 1] : kept[s];
    CHECK(distance_to_segment(pts[i], pts[kept[s]], pts[b]) <= 0.5 + 1e-9);
  }
  CHECK(sim::simplify_polyline({}, 0.5).empty());
  CHECK(sim::simplify_polyline({{1, 1}}, 0.5) == std::vector<std::size_t>{0});
}

TEST_CASE("an 1800 s run of four robots stays under 300 KB, drawn to every robot's last pose") {
  // The paper's S3 trial that fails: 1800 s of four robots (sbs run ... --scenario s3 --seed 1).
  const auto scen = sim::load_scenario(scenario_file("s3.toml"));
  const auto r = run_with_paths(scenario_file("s3.toml"), 1800, 1);
  REQUIRE(r.end_s == doctest::Approx(1800).epsilon(1e-3));
  REQUIRE(r.robot_paths.size() == 4);
  const std::string svg = plot(scen, r);
  MESSAGE("S3 1800 s plot: " << svg.size() / 1000 << " KB");
  CHECK(svg.size() < 300000);

  // The drawing's transform from the table's rectangle: x px = left + x mm * scale.
  const auto table = svg.find("<rect ");
  const double left = std::stod(attribute(svg, table, "x")), top = std::stod(attribute(svg, table, "y"));
  const double scale = std::stod(attribute(svg, table, "width")) / scen.arena.width_mm;
  auto px = [&](const sim::pose& p) {
    return sim::plot_point{left + p.x_mm * scale, top + (scen.arena.height_mm - p.y_mm) * scale};
  };
  const auto ends = elements(svg, "<circle class=\"robot-end\"");
  REQUIRE(ends.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CAPTURE(i);
    const auto& path = r.robot_paths[i];
    const auto pieces = trail_of(svg, r.robots[i].name);
    REQUIRE(!pieces.empty());
    // The last piece ends at the robot's last pose, in full, where its end mark is.
    const auto last = pieces.back().points.back(), want = px(path.back().where);
    CHECK(std::abs(last[0] - want[0]) <= 0.06);
    CHECK(std::abs(last[1] - want[1]) <= 0.06);
    CHECK(pieces.back().opacity == 1);
    CHECK(std::stod(attribute(svg, ends[i], "cx")) == doctest::Approx(want[0]).epsilon(1e-3));
    CHECK(std::stod(attribute(svg, ends[i], "cy")) == doctest::Approx(want[1]).epsilon(1e-3));
    // Every point of the path lies within the resolution (plus the 0.05 px of rounding) of
    // the drawn line: thinned, nothing lost.
    std::vector<std::pair<sim::plot_point, sim::plot_point>> segments;
    for (const auto& piece : pieces)
      for (std::size_t q = 0; q + 1 < piece.points.size(); ++q) segments.push_back({piece.points[q], piece.points[q + 1]});
    std::size_t far = 0;
    for (std::size_t q = 0; q < path.size(); q += 7) {
      double best = 1e9;
      for (const auto& [a, b] : segments) best = std::min(best, distance_to_segment(px(path[q].where), a, b));
      far += best > sim::trajectory_tolerance_px + 0.08;
    }
    CHECK(far == 0);
    // Faded by age: the oldest part faint, more than one band in between.
    std::map<double, int> opacities;
    for (const auto& piece : pieces) ++opacities[piece.opacity];
    CHECK(opacities.size() >= 3);
    CHECK(opacities.begin()->first < 0.2);
  }
  // The box's path bold from its start to its end, over the trails.
  const auto box = svg.find("<polyline class=\"box-path\"");
  REQUIRE(box != std::string::npos);
  CHECK(box > svg.find("<g class=\"trail\""));
  CHECK(std::stod(attribute(svg, box, "stroke-width")) >= 3);
  const auto bp = parse_points(attribute(svg, box, "points"));
  REQUIRE(bp.size() >= 2);
  CHECK(std::hypot(bp.front()[0] - px(r.box_paths[0].front().where)[0], bp.front()[1] - px(r.box_paths[0].front().where)[1]) <= 0.1);
  CHECK(std::hypot(bp.back()[0] - px(r.box_paths[0].back().where)[0], bp.back()[1] - px(r.box_paths[0].back().where)[1]) <= 0.1);

  // --window 120: the last 120 s in full, everything before faint, nothing in between.
  const std::string windowed = plot(scen, r, {120, ""});
  for (std::size_t i = 0; i < 4; ++i) {
    std::map<double, int> opacities;
    for (const auto& piece : trail_of(windowed, r.robots[i].name)) ++opacities[piece.opacity];
    CHECK(opacities.size() == 2);
    CHECK(opacities.count(1) == 1);
  }
  CHECK(windowed.find("the last 120 s in full, faint before") != std::string::npos);
}

TEST_CASE("the timeline has a strip per robot, a mark at each change and the scenario's events") {
  // S4 -> S2: at 120 s the heavy box goes, two light boxes and a robot come.
  const auto scen = sim::load_scenario(scenario_file("s4-to-s2.toml"));
  const auto r = run_with_paths(scenario_file("s4-to-s2.toml"), 200, 7);
  const std::string svg = plot(scen, r);
  const auto timeline = svg.find("<g class=\"timeline\"");
  REQUIRE(timeline != std::string::npos);
  REQUIRE(r.robot_paths.size() == 2);
  for (std::size_t i = 0; i < r.robot_paths.size(); ++i) {
    CAPTURE(i);
    const auto& path = r.robot_paths[i];
    std::size_t changes = 0;
    for (std::size_t q = 1; q < path.size(); ++q) changes += path[q].situation != path[q - 1].situation;
    const auto strip = svg.find("<g class=\"strip\" data-robot=\"" + r.robots[i].name + "\"", timeline);
    REQUIRE(strip != std::string::npos);
    const auto end = svg.find("</g>", strip);
    // One coloured run per stretch in one situation, one mark per change.
    CHECK(elements(svg, "<rect ", strip, end).size() == changes + 1);
    const auto marks = svg.find("<path class=\"changes\"", strip);
    if (changes == 0) {
      CHECK((marks == std::string::npos || marks > end));
    } else {
      REQUIRE(marks < end);
      CHECK(elements(svg, "M", marks, svg.find("/>", marks)).size() == changes);
    }
  }
  // The robot added at 120 s starts its strip there: its first run begins at 120 / 200 of the width.
  const auto first = svg.find("<g class=\"strip\" data-robot=\"" + r.robots[0].name + "\"", timeline);
  const double x0 = std::stod(attribute(svg, svg.find("<rect ", first), "x"));
  const auto second = svg.find("<g class=\"strip\" data-robot=\"" + r.robots[1].name + "\"", timeline);
  const double x1 = std::stod(attribute(svg, svg.find("<rect ", second), "x"));
  const auto table = svg.find("<rect ");
  const double width = std::stod(attribute(svg, table, "width"));
  CHECK((x1 - x0) / width == doctest::Approx(r.robot_paths[1].front().time_s / r.end_s).epsilon(0.01));
  // Every event before the end marked across the strips, labelled; a time axis in seconds.
  // (events at one time share a mark: here all four at 120 s).
  std::set<double> times;
  std::size_t events = 0;
  for (const auto& e : scen.events)
    if (e.time_s <= r.end_s) times.insert(e.time_s), ++events;
  REQUIRE(events >= 3);
  CHECK(elements(svg, "<g class=\"event\">", timeline).size() == times.size());
  const auto label = svg.find("<g class=\"event\">", timeline);
  const auto text = svg.substr(label, svg.find("</g>", label) - label);
  CHECK(text.find("+" + r.robots[1].name) != std::string::npos);
  CHECK(text.find("-box") != std::string::npos);
  CHECK(text.find("+box") != std::string::npos);
  CHECK(svg.find(">0 s</text>", timeline) != std::string::npos);
  CHECK(svg.find(">100 s</text>", timeline) != std::string::npos);
}

TEST_CASE("every text of the plot, the legend's rows too, lies inside its picture, at any table's width") {
  // The paper's S3 over 1800 s (a 1100 mm table), a robot added and boxes swapped at 120 s of
  // 121 (the events' label by the end), a table of 500 mm and one of 11 m: the legend in rows
  // under the table, within the width.
  const std::string dir = std::string(SBS_SOURCE_DIR) + "/sim/scenarios";
  struct plot_case {
    std::string what;
    sim::scenario scen;
    double seconds;
    std::string caption;
  };
  std::vector<plot_case> cases;
  cases.push_back({"S3 1800 s", sim::load_scenario(scenario_file("s3.toml")), 1800, "S3 - yamada-saito.sbs - seed 1"});
  cases.push_back({"S4 to S2", sim::load_scenario(scenario_file("s4-to-s2.toml")), 121, ""});  // its events near the end
  cases.push_back({"500 mm", sim::parse_scenario("include = \"base.toml\"\nname = \"small table\"\n[arena]\nwidth_mm = 500\n"
                                                 "height_mm = 400\n[lamp]\nx_mm = 600\ny_mm = 200\n[placement]\n"
                                                 "box_goal_clearance_mm = 60\n[[robots]]\n[[boxes]]\nkind = \"light\"\n",
                                                 "small.toml", dir),
                   20, "small table - yamada-saito.sbs - trial 3, seed 12345"});
  cases.push_back({"swarm-400", sim::load_scenario(scenario_file("swarm-400.toml")), 2, ""});
  auto rules = compile_file(test::paper_path());
  REQUIRE(rules.rules);
  for (const auto& c : cases) {
    CAPTURE(c.what);
    sim::run_options o;
    o.keep_paths = true;
    o.time_limit_s = c.seconds;
    const auto r = sim::run_scenario(*rules.rules, c.scen, 1, o);
    const std::string svg = plot(c.scen, r, {0, c.caption});
    const auto root = svg.find("<svg ");
    const std::string view_box = attribute(svg, root, "viewBox");
    double vx, vy, vw, vh;
    std::istringstream(view_box) >> vx >> vy >> vw >> vh;
    CHECK(vx == 0);
    CHECK(vy == 0);
    CHECK(vw == std::stod(attribute(svg, root, "width")));
    CHECK(vh == std::stod(attribute(svg, root, "height")));
    const auto legend = svg.find("<g class=\"legend\">");
    REQUIRE(legend != std::string::npos);
    const auto legend_end = svg.find("</g>", legend);
    std::vector<text_box> in_legend;
    std::size_t texts = 0;
    const auto boxes = text_boxes(svg);
    const auto at = elements(svg, "<text ");
    for (std::size_t q = 0; q < boxes.size(); ++q) {
      const auto& t = boxes[q];
      CAPTURE(t.text);
      CHECK(t.x0 >= 0);
      CHECK(t.x1 <= vw);
      CHECK(t.y0 >= 0);
      CHECK(t.y1 <= vh);
      if (at[q] > legend && at[q] < legend_end) in_legend.push_back(t);
      ++texts;
    }
    REQUIRE(in_legend.size() >= 9);  // what the run came to, four situations, trail, box, start, end
    CHECK(in_legend.front().text.find("boxes at the goal") != std::string::npos);
    // The legend's texts do not run into one another.
    for (std::size_t i = 0; i < in_legend.size(); ++i)
      for (std::size_t j = i + 1; j < in_legend.size(); ++j) {
        const auto &a = in_legend[i], &b = in_legend[j];
        CAPTURE(a.text);
        CAPTURE(b.text);
        CHECK((a.x1 <= b.x0 || b.x1 <= a.x0 || a.y1 <= b.y0 || b.y1 <= a.y0));
      }
    MESSAGE(c.what << ": " << vw << " x " << vh << " px, " << texts << " texts");
  }
}
