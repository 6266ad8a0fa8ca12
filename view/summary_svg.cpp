#include "summary_svg.hpp"

#include "xml_escape.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <iterator>

#include "lab/experiment_report.hpp"

namespace sbs::sim {
namespace {

constexpr double width = 760, label_w = 110, plot_w = 520, row_h = 22, panel_gap = 46;  // px
const char* const bar_colour = "#4c72b0";
const char* const dot_colour = "#dd8452";

// A round step (1, 2 or 5 times a power of ten) giving at most about 6 ticks up to `hi`.
double tick_step(double hi) {
  const double raw = std::max(hi, 1e-6) / 6;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

// An axis under a panel from 0 to hi at y, labels with `unit`.
void axis(fmt::memory_buffer& b, double x0, double y, double hi, const char* unit, double scale_to = 0) {
  auto it = std::back_inserter(b);
  fmt::format_to(it, "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#333\"/>\n", x0, y, x0 + plot_w, y);
  const double step = tick_step(hi);
  for (int q = 0; q * step <= hi + 1e-9; ++q) {
    const double v = q * step, x = x0 + v / hi * plot_w;
    fmt::format_to(it, "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#333\"/>\n", x, y, y + 4);
    fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\" font-size=\"10\">{:g}{}</text>\n", x, y + 15,
                   scale_to > 0 ? v * scale_to : v, unit);
  }
}

}  // namespace

void write_summary_svg(std::ostream& out, const experiment_data& d, const std::string& title) {
  const auto sums = summarize(d);
  const double x0 = label_w;
  fmt::memory_buffer b;
  auto it = std::back_inserter(b);
  double y = 30;
  // Panel 1: success with its interval.
  fmt::format_to(it, "<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">success per situation, 95% Wilson interval</text>\n", y);
  y += 12;
  for (const auto& s : sums) {
    const double cy = y + row_h / 2;
    fmt::format_to(it, "<g class=\"success\" data-situation=\"{}\">\n", xml_escape(s.name));
    fmt::format_to(it, "<text x=\"10\" y=\"{:.1f}\">{} {}/{}</text>\n", cy + 4, xml_escape(s.name), s.successes, s.trials);
    fmt::format_to(it, "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n", x0, y + 4,
                   s.success_rate * plot_w, row_h - 8, bar_colour);
    fmt::format_to(it, "<line class=\"interval\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000\" stroke-width=\"1.5\"/>\n",
                   x0 + s.ci_low * plot_w, cy, x0 + s.ci_high * plot_w, cy);
    for (double v : {s.ci_low, s.ci_high})
      fmt::format_to(it, "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#000\" stroke-width=\"1.5\"/>\n",
                     x0 + v * plot_w, cy - 5, cy + 5);
    fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{:.0f}% ({:.0f}-{:.0f}%)</text>\n", x0 + plot_w + 8, cy + 4,
                   100 * s.success_rate, 100 * s.ci_low, 100 * s.ci_high);
    fmt::format_to(it, "</g>\n");
    y += row_h;
  }
  axis(b, x0, y + 2, 1, "%", 100);
  y += panel_gap;

  // Panel 2: time to success, a dot per successful trial, the median as a bar.
  double t_hi = 1;
  for (const auto& t : d.trials) t_hi = std::max(t_hi, std::max(t.end_s, t.success_s));
  fmt::format_to(it, "<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">time to success (a dot per successful trial, | the median)</text>\n", y);
  y += 12;
  for (const auto& s : sums) {
    const double cy = y + row_h / 2;
    int failed = 0;
    fmt::format_to(it, "<g class=\"times\" data-situation=\"{}\">\n", xml_escape(s.name));
    fmt::format_to(it, "<text x=\"10\" y=\"{:.1f}\">{}</text>\n", cy + 4, xml_escape(s.name));
    for (const auto& t : d.trials) {
      if (t.situation != s.name) continue;
      if (!t.success) {
        ++failed;
        continue;
      }
      // spread the dots over the row by trial index, so equal times stay visible
      const double jitter = ((t.index * 7) % 11 - 5) * 1.2;
      fmt::format_to(it, "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.5\" fill=\"{}\" fill-opacity=\"0.7\"/>\n",
                     x0 + t.success_s / t_hi * plot_w, cy + jitter, dot_colour);
    }
    if (s.median_s)
      fmt::format_to(it, "<line class=\"median\" x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#000\" stroke-width=\"2\"/>\n",
                     x0 + *s.median_s / t_hi * plot_w, cy - 9, cy + 9);
    fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{}{}</text>\n", x0 + plot_w + 8, cy + 4,
                   s.median_s ? fmt::format("median {:.0f} s", *s.median_s) : std::string("no success"),
                   failed ? fmt::format(", {} failed", failed) : std::string());
    fmt::format_to(it, "</g>\n");
    y += row_h;
  }
  axis(b, x0, y + 2, t_hi, " s");
  y += panel_gap;

  // Panel 3: the changes, the slowest robot's delay (a bar), each robot's (small dots).
  if (!d.transitions.empty()) {
    double c_hi = 1;
    for (const auto& c : d.transitions)
      for (const auto& [name, s] : c.robot_seconds) c_hi = std::max(c_hi, s);
    fmt::format_to(it, "<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">situation changes: time to recognize the new situation (bar: the slowest robot, dots: each robot)</text>\n", y);
    y += 12;
    for (const auto& c : d.transitions) {
      const double cy = y + row_h / 2;
      fmt::format_to(it, "<g class=\"change\" data-change=\"{}-to-{}\">\n", xml_escape(c.from), xml_escape(c.to));
      fmt::format_to(it, "<text x=\"10\" y=\"{:.1f}\">{} -&gt; {}</text>\n", cy + 4, xml_escape(c.from), xml_escape(c.to));
      if (c.recognized)
        fmt::format_to(it, "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" fill-opacity=\"0.5\"/>\n", x0, y + 6,
                       std::max(c.seconds, 0.0) / c_hi * plot_w, row_h - 12, bar_colour);
      for (const auto& [name, s] : c.robot_seconds)
        if (s >= 0)
          fmt::format_to(it, "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.5\" fill=\"{}\"/>\n", x0 + s / c_hi * plot_w, cy, dot_colour);
      fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{}</text>\n", x0 + plot_w + 8, cy + 4,
                     c.recognized ? fmt::format("{:.1f} s", c.seconds) : std::string("not recognized"));
      fmt::format_to(it, "</g>\n");
      y += row_h;
    }
    axis(b, x0, y + 2, c_hi, " s");
    y += panel_gap;
  }
  const std::string head = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<title>{}</title>\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n"
      "<text x=\"{:.1f}\" y=\"16\" text-anchor=\"end\" font-size=\"11\" fill=\"#555\">{}</text>\n",
      width, y, xml_escape(title), width - 10, xml_escape(title));
  out << head;
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
  out << "</svg>\n";
}

}  // namespace sbs::sim
