#include "situation_timeline_svg.hpp"

#include "run_marks.hpp"
#include "situation_colours.hpp"
#include "svg_canvas.hpp"
#include "text_extent.hpp"
#include "xml_escape.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace sbs::sim {
namespace {

constexpr double strip_h = 12, strip_gap = 4;  // px
constexpr double marks_h = 14;                  // event labels above the strips, px
constexpr double axis_h = 26;                   // ticks and their labels under them, px
constexpr double more_h = 16;                   // "and N more robots", px

std::size_t strips(std::size_t robots) { return std::min(robots, timeline_max_strips); }

}  // namespace

double situation_timeline_height(std::size_t robots) {
  return marks_h + static_cast<double>(strips(robots)) * (strip_h + strip_gap) + axis_h +
         (robots > timeline_max_strips ? more_h : 0);
}

void append_situation_timeline(fmt::memory_buffer& b, const scenario& s, const run_result& r,
                               const timeline_frame& at) {
  svg_canvas svg{b};
  const double end_s = std::max(r.end_s, 1e-6);
  const double cycle_s = s.physics.robot.control_cycle_s;
  auto T = [&](double t) { return at.left + std::clamp(t / end_s, 0.0, 1.0) * at.width; };
  const std::size_t n = strips(r.robot_paths.size());
  const double top = at.top + marks_h;
  const double bottom = top + static_cast<double>(n) * (strip_h + strip_gap) - strip_gap;
  svg.put("<g class=\"timeline\" font-size=\"10\">\n");
  for (std::size_t i = 0; i < n; ++i) {
    const auto& path = r.robot_paths[i];
    const double y = top + static_cast<double>(i) * (strip_h + strip_gap);
    std::string name = i < r.robots.size() ? r.robots[i].name : fmt::format("r{}", i + 1);
    svg.put("<g class=\"strip\" data-robot=\"{}\">\n", xml_escape(name));
    svg.put("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", at.left - 4,
                   y + strip_h - 2, xml_escape(name));
    std::string changes;  // one path of short strokes, one per change
    for (std::size_t k = 0; k < path.size();) {
      std::size_t e = k;
      while (e + 1 < path.size() && path[e + 1].situation == path[k].situation) ++e;
      const double t0 = path[k].time_s, t1 = e + 1 < path.size() ? path[e + 1].time_s : path[e].time_s + cycle_s;
      const int sit = path[k].situation;
      svg.put("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.2f}\" height=\"{}\" fill=\"{}\"/>\n", T(t0), y,
                     std::max(T(t1) - T(t0), 0.2), strip_h, sit < 0 ? "#dddddd" : situation_colour(sit));
      if (k > 0) changes += fmt::format("M{:.1f} {:.1f}v{}", T(t0), y - 2, strip_h + 4);
      k = e + 1;
    }
    if (!changes.empty())
      svg.put("<path class=\"changes\" d=\"{}\" stroke=\"#000\" stroke-width=\"0.8\"/>\n", changes);
    svg.put("</g>\n");
  }
  // the axis: 0 s to the end, round ticks
  const double axis_y = bottom + 4;
  const double step = round_step(std::max(end_s, 1e-3) / 8);  // at most about 8 ticks
  std::vector<std::pair<double, std::string>> ticks;
  for (int q = 0; q * step <= end_s + 1e-9; ++q) ticks.emplace_back(T(q * step), fmt::format("{:g} s", q * step));
  svg.axis(axis_y, T(0), T(end_s), ticks);
  // the events: a dashed line across every strip, labelled above them (right of the line, or
  // left of it when the label would run past the strips' end)
  for (const auto& m : run_marks(s, r)) {
    const bool left = T(m.time_s) + 2 + estimated_text_width_px(m.label, 10) > at.left + at.width;
    svg.put(
                   "<g class=\"event\"><line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#000\" "
                   "stroke-width=\"1.2\" stroke-dasharray=\"3 2\"/><text x=\"{3:.1f}\" y=\"{4:.1f}\"{5}>{6}</text></g>\n",
                   T(m.time_s), at.top + 2, axis_y, T(m.time_s) + (left ? -2 : 2), at.top + 10,
                   left ? " text-anchor=\"end\"" : "", xml_escape(m.label));
  }
  if (r.robot_paths.size() > n)
    svg.put("<text x=\"{:.1f}\" y=\"{:.1f}\">and {} more robots (the first {} shown)</text>\n", at.left,
                   axis_y + axis_h + 8, r.robot_paths.size() - n, n);
  svg.put("</g>\n");
}

}  // namespace sbs::sim
