#include "summary_svg.hpp"

#include "svg_canvas.hpp"
#include "xml_escape.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <string>
#include <utility>
#include <vector>

#include "lab/experiment_report.hpp"

namespace sbs::sim {
namespace {

constexpr double width = 760, label_w = 110, plot_w = 520, row_h = 22, panel_gap = 46;  // px
const char* const bar_colour = "#4c72b0";
const char* const dot_colour = "#dd8452";

// An axis under a panel from 0 to hi at y, labels with `unit`.
void axis(svg_canvas& k, double x0, double y, double hi, const char* unit, double scale_to = 0) {
  const double step = round_step(std::max(hi, 1e-6) / 6);
  std::vector<std::pair<double, std::string>> ticks;
  for (int q = 0; q * step <= hi + 1e-9; ++q) {
    const double v = q * step;
    ticks.emplace_back(x0 + v / hi * plot_w, fmt::format("{:g}{}", scale_to > 0 ? v * scale_to : v, unit));
  }
  k.axis(y, x0, x0 + plot_w, ticks, " font-size=\"10\"");
}

}  // namespace

void write_summary_svg(std::ostream& out, const experiment_data& d, const std::string& title) {
  const auto sums = summarize(d);
  const double x0 = label_w;
  fmt::memory_buffer b;
  svg_canvas k{b};
  double y = 30;
  // Panel 1: success with its interval.
  k.put("<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">success per situation, 95% Wilson interval</text>\n", y);
  y += 12;
  for (const auto& s : sums) {
    const double cy = y + row_h / 2;
    k.put("<g class=\"success\" data-situation=\"{}\">\n", xml_escape(s.name));
    k.put("<text x=\"10\" y=\"{:.1f}\">{} {}/{}</text>\n", cy + 4, xml_escape(s.name), s.successes, s.trials);
    k.put("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n", x0, y + 4,
                   s.success_rate * plot_w, row_h - 8, bar_colour);
    k.put("<line class=\"interval\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000\" stroke-width=\"1.5\"/>\n",
                   x0 + s.ci_low * plot_w, cy, x0 + s.ci_high * plot_w, cy);
    for (double v : {s.ci_low, s.ci_high})
      k.put("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#000\" stroke-width=\"1.5\"/>\n",
                     x0 + v * plot_w, cy - 5, cy + 5);
    k.put("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{:.0f}% ({:.0f}-{:.0f}%)</text>\n", x0 + plot_w + 8, cy + 4,
                   100 * s.success_rate, 100 * s.ci_low, 100 * s.ci_high);
    k.put("</g>\n");
    y += row_h;
  }
  axis(k, x0, y + 2, 1, "%", 100);
  y += panel_gap;

  // Panel 2: time to success, a dot per successful trial, the median as a bar.
  double t_hi = 1;
  for (const auto& t : d.trials) t_hi = std::max(t_hi, std::max(t.end_s, t.success_s));
  k.put("<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">time to success (a dot per successful trial, | the median)</text>\n", y);
  y += 12;
  for (const auto& s : sums) {
    const double cy = y + row_h / 2;
    int failed = 0;
    k.put("<g class=\"times\" data-situation=\"{}\">\n", xml_escape(s.name));
    k.put("<text x=\"10\" y=\"{:.1f}\">{}</text>\n", cy + 4, xml_escape(s.name));
    for (const auto& t : d.trials) {
      if (t.situation != s.name) continue;
      if (!t.success) {
        ++failed;
        continue;
      }
      // spread the dots over the row by trial index, so equal times stay visible
      const double jitter = ((t.index * 7) % 11 - 5) * 1.2;
      k.put("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.5\" fill=\"{}\" fill-opacity=\"0.7\"/>\n",
                     x0 + t.success_s / t_hi * plot_w, cy + jitter, dot_colour);
    }
    if (s.median_s)
      k.put("<line class=\"median\" x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#000\" stroke-width=\"2\"/>\n",
                     x0 + *s.median_s / t_hi * plot_w, cy - 9, cy + 9);
    k.put("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{}{}</text>\n", x0 + plot_w + 8, cy + 4,
                   s.median_s ? fmt::format("median {:.0f} s", *s.median_s) : std::string("no success"),
                   failed ? fmt::format(", {} failed", failed) : std::string());
    k.put("</g>\n");
    y += row_h;
  }
  axis(k, x0, y + 2, t_hi, " s");
  y += panel_gap;

  // Panel 3: the changes, the slowest robot's delay (a bar), each robot's (small dots).
  if (!d.transitions.empty()) {
    double c_hi = 1;
    for (const auto& c : d.transitions)
      for (const auto& [name, s] : c.robot_seconds) c_hi = std::max(c_hi, s);
    k.put("<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">situation changes: time to recognize the new situation (bar: the slowest robot, dots: each robot)</text>\n", y);
    y += 12;
    for (const auto& c : d.transitions) {
      const double cy = y + row_h / 2;
      k.change_row(cy, c.from, c.to, x0 + plot_w + 8,
                   c.recognized ? fmt::format("{:.1f} s", c.seconds) : std::string("not recognized"), [&] {
                     if (c.recognized)
                       k.put("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" fill-opacity=\"0.5\"/>\n",
                             x0, y + 6, std::max(c.seconds, 0.0) / c_hi * plot_w, row_h - 12, bar_colour);
                     for (const auto& [name, s] : c.robot_seconds)
                       if (s >= 0)
                         k.put("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.5\" fill=\"{}\"/>\n", x0 + s / c_hi * plot_w,
                               cy, dot_colour);
                   });
      y += row_h;
    }
    axis(k, x0, y + 2, c_hi, " s");
    y += panel_gap;
  }
  out << svg_open(width, y, title)
      << fmt::format("<text x=\"{:.1f}\" y=\"16\" text-anchor=\"end\" font-size=\"11\" fill=\"#555\">{}</text>\n",
                     width - 10, xml_escape(title));
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
  out << "</svg>\n";
}

}  // namespace sbs::sim
