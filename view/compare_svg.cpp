#include "compare_svg.hpp"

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

constexpr double width = 1000, label_w = 110, plot_w = 460, row_h = 18, panel_gap = 44;  // px
const char* const side_colour[] = {"#4c72b0", "#dd8452"};  // A, B

const situation_summary* find(const std::vector<situation_summary>& v, const std::string& name) {
  for (const auto& s : v)
    if (s.name == name) return &s;
  return nullptr;
}

// Ticks under a panel at y: `lo`..`hi` as percent (rates, differences) or seconds.
void axis(svg_canvas& k, double y, double lo, double hi, double step, const char* unit, double factor) {
  auto X = [&](double v) { return label_w + (v - lo) / (hi - lo) * plot_w; };
  std::vector<std::pair<double, std::string>> ticks;
  for (double v = lo; v <= hi + 1e-9; v += step)
    ticks.emplace_back(X(v), fmt::format("{:g}{}", std::round(v * factor * 10) / 10, unit));
  k.axis(y, X(lo), X(hi), ticks, " font-size=\"10\"");
}

}  // namespace

void write_comparison_svg(std::ostream& out, const experiment_data& a, const experiment_data& b, const comparison& cmp) {
  const auto sa = summarize(a), sb = summarize(b);
  fmt::memory_buffer buf;
  svg_canvas k{buf};
  double y = 30;
  auto rate_x = [](double v) { return label_w + v * plot_w; };
  k.put("<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">success per situation, 95% Wilson interval: "
                     "<tspan fill=\"{}\">A {}</tspan>, <tspan fill=\"{}\">B {}</tspan></text>\n",
                 y, side_colour[0], xml_escape(cmp.a_file), side_colour[1], xml_escape(cmp.b_file));
  y += 10;
  for (const auto& s : cmp.situations) {
    k.put("<g class=\"rates\" data-situation=\"{}\">\n", xml_escape(s.name));
    k.put("<text x=\"10\" y=\"{:.1f}\">{}</text>\n", y + row_h + 4, xml_escape(s.name));
    for (int side = 0; side < 2; ++side) {
      const auto* sum = find(side ? sb : sa, s.name);
      if (!sum) continue;
      const double cy = y + row_h / 2 + side * row_h;
      k.put("<rect class=\"{}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n",
                     side ? "b" : "a", label_w, cy - 6, sum->success_rate * plot_w, 12.0, side_colour[side]);
      k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000\" stroke-width=\"1.2\"/>\n",
                     rate_x(sum->ci_low), cy, rate_x(sum->ci_high), cy);
      k.put("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{} {}/{} {:.0f}% ({:.0f}-{:.0f}%)</text>\n",
                     label_w + plot_w + 8, cy + 4, side ? "B" : "A", sum->successes, sum->trials, 100 * sum->success_rate,
                     100 * sum->ci_low, 100 * sum->ci_high);
    }
    k.put("</g>\n");
    y += 2 * row_h + 6;
  }
  axis(k, y, 0, 1, 0.2, "%", 100);
  y += panel_gap;

  // The paired difference: a dot at B - A, its interval, 0 marked.
  auto diff_x = [](double v) { return label_w + (v + 1) / 2 * plot_w; };
  k.put("<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">paired difference B - A, 95% interval (Newcombe), McNemar's p</text>\n", y);
  y += 10;
  const double top = y;
  for (const auto& s : cmp.situations) {
    const double cy = y + row_h / 2;
    k.put("<g class=\"difference\" data-situation=\"{}\">\n", xml_escape(s.name));
    k.put("<text x=\"10\" y=\"{:.1f}\">{}</text>\n", cy + 4, xml_escape(s.name));
    k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000\" stroke-width=\"1.5\"/>\n",
                   diff_x(s.low), cy, diff_x(s.high), cy);
    k.put("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"#000\"/>\n", diff_x(s.difference), cy);
    k.put("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{:+.0f}% ({:+.0f} to {:+.0f}%), p = {:.3g}{}</text>\n",
                   label_w + plot_w + 8, cy + 4, 100 * s.difference, 100 * s.low, 100 * s.high, s.p_value,
                   s.verdict.empty() ? "" : ", " + xml_escape(s.verdict));
    k.put("</g>\n");
    y += row_h;
  }
  k.put("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#999\" stroke-dasharray=\"3 2\"/>\n",
                 diff_x(0), top, y);
  axis(k, y, -1, 1, 0.5, "%", 100);
  y += panel_gap;

  // The changes: each side's slowest robot, s.
  if (!cmp.changes.empty()) {
    double hi = 1;
    for (const auto& c : cmp.changes) hi = std::max({hi, c.a_s, c.b_s});
    const double step = round_step(hi / 6);
    hi = std::ceil(hi / step) * step;
    k.put("<text x=\"10\" y=\"{:.1f}\" font-weight=\"bold\">situation changes: the slowest robot's time to recognize, s</text>\n", y);
    y += 10;
    for (const auto& c : cmp.changes) {
      const double cy = y + row_h / 2;
      std::string said;
      for (int side = 0; side < 2; ++side) {
        const bool ok = side ? c.b : c.a;
        said += fmt::format("{}{} {}", side ? ", " : "", side ? "B" : "A",
                            ok ? fmt::format("{:.1f} s", side ? c.b_s : c.a_s) : std::string("not recognized"));
      }
      k.change_row(cy, c.from, c.to, label_w + plot_w + 8, said, [&] {
        for (int side = 0; side < 2; ++side) {
          const double s = side ? c.b_s : c.a_s;
          if ((side ? c.b : c.a) && s >= 0)
            k.put("<circle class=\"{}\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\"/>\n", side ? "b" : "a",
                  label_w + s / hi * plot_w, cy, side_colour[side]);
        }
      });
      y += row_h;
    }
    axis(k, y, 0, hi, step, " s", 1);
    y += panel_gap;
  }
  out << svg_open(width, y, cmp.a_file + " vs " + cmp.b_file);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  out << "</svg>\n";
}

}  // namespace sbs::sim
