#include "scaling_svg.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "svg_canvas.hpp"
#include "text_extent.hpp"
#include "xml_escape.hpp"

namespace sbs::sim {
namespace {

constexpr double left = 90, top = 56, plot_w = 460, plot_h = 320, legend_gap = 24, line_h = 16;  // px
const char* const colour[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

/// `n` with thousands separators ("100,000").
std::string grouped(long long n) {
  const std::string digits = fmt::format("{}", n < 0 ? -n : n);
  std::string s = n < 0 ? "-" : "";
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) s += ',';
    s += digits[i];
  }
  return s;
}

/// `v` (> 0) to 3 significant digits, with thousands separators ("15,200", "4.7", "0.0472").
std::string readable(double v) {
  if (v < 1000) return fmt::format("{:.3g}", v);
  const double step = std::pow(10.0, std::floor(std::log10(v)) - 2);
  return grouped(std::llround(std::round(v / step) * step));
}

/// The label of the decade 10^d: "0.01", "1", "1,000".
std::string decade(double d) { return d < 0 ? fmt::format("{:g}", std::pow(10.0, d)) : grouped(std::llround(std::pow(10.0, d))); }

/// A marker at (x, y): circle, square, triangle, diamond, ... by line.
void marker(svg_canvas& k, std::size_t series, double x, double y, const char* fill) {
  const char* c = colour[series];
  switch (series % 3) {
    case 0: k.put("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\" stroke=\"{}\"/>\n", x, y, fill, c); break;
    case 1: k.put("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"8\" height=\"8\" fill=\"{}\" stroke=\"{}\"/>\n", x - 4, y - 4, fill, c); break;
    default:
      k.put("<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"{}\" stroke=\"{}\"/>\n", x, y - 5, x + 5, y + 4,
            x - 5, y + 4, fill, c);
  }
}

}  // namespace

void write_scaling_svg(std::ostream& out, const scaling_figure& f) {
  if (f.series.size() > std::size(colour)) throw std::invalid_argument("a scaling figure draws at most 6 lines");
  double n_lo = 1e300, n_hi = 0, v_lo = 1e300, v_hi = 0;
  for (const auto& s : f.series)
    for (const auto& p : s.points) {
      if (p.robots <= 0) throw std::invalid_argument(fmt::format("{}: a size of {} robots", s.name, p.robots));
      n_lo = std::min(n_lo, static_cast<double>(p.robots)), n_hi = std::max(n_hi, static_cast<double>(p.robots));
      if (p.speed > 0) v_lo = std::min(v_lo, p.speed), v_hi = std::max(v_hi, p.speed);
    }
  if (v_hi <= 0) throw std::invalid_argument("a scaling figure needs a measured point");
  // Whole decades on both axes, at least one each.
  const double x_lo = std::floor(std::log10(n_lo)), x_hi = std::max(x_lo + 1, std::ceil(std::log10(n_hi)));
  const double y_lo = std::floor(std::log10(v_lo)), y_hi = std::max(y_lo + 1, std::ceil(std::log10(v_hi)));
  auto X = [&](double n) { return left + (std::log10(n) - x_lo) / (x_hi - x_lo) * plot_w; };
  auto Y = [&](double v) { return top + plot_h - (std::log10(v) - y_lo) / (y_hi - y_lo) * plot_h; };
  const double bottom = top + plot_h, right = left + plot_w;

  fmt::memory_buffer buf;
  svg_canvas k{buf};
  k.text(10, 24, f.title, "start", " font-weight=\"bold\"");
  // The vertical axis: a line, each decade's tick, label and grid line.
  k.put("<g class=\"y-axis\">\n");
  k.put("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#333\"/>\n", left, top, bottom);
  for (double d = y_lo; d <= y_hi + 1e-9; ++d) {
    const double y = Y(std::pow(10.0, d));
    k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n", left, y, right, y);
    k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#333\"/>\n", left - 4, y, left, y);
    k.text(left - 7, y + 4, decade(d), "end", " font-size=\"10\"");
  }
  k.put("<text x=\"16\" y=\"{:.1f}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {:.1f})\">{}</text>\n", top + plot_h / 2,
        top + plot_h / 2, xml_escape(f.y_label));
  k.put("</g>\n");
  // The horizontal axis: robots, each decade.
  std::vector<std::pair<double, std::string>> ticks;
  for (double d = x_lo; d <= x_hi + 1e-9; ++d) {
    const double x = X(std::pow(10.0, d));
    ticks.emplace_back(x, decade(d));
    k.put("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#ddd\"/>\n", x, top, bottom);
  }
  k.put("<g class=\"x-axis\">\n");
  k.axis(bottom, left, right, ticks, " font-size=\"10\"");
  k.text(left + plot_w / 2, bottom + 34, "robots in the world (log scale)", "middle");
  k.put("</g>\n");

  // The lines (broken where a size is missing), the points with their values, the gaps.
  std::vector<std::string> notes;
  std::vector<int> missing_at_size;  // robots of each gap drawn so far: gaps at one size stack up
  for (std::size_t si = 0; si < f.series.size(); ++si) {
    const auto& s = f.series[si];
    const std::string name = xml_escape(s.name);
    std::vector<std::string> runs(1);
    for (const auto& p : s.points) {
      if (p.speed > 0)
        runs.back() += fmt::format("{}{:.1f},{:.1f}", runs.back().empty() ? "" : " ", X(p.robots), Y(p.speed));
      else if (!runs.back().empty())
        runs.emplace_back();
    }
    for (const auto& r : runs)
      if (!r.empty())
        k.put("<polyline class=\"line\" data-series=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>\n",
              name, r, colour[si]);
    for (const auto& p : s.points) {
      const double x = X(p.robots);
      if (p.speed > 0) {
        const double y = Y(p.speed);
        k.put("<g class=\"point\" data-series=\"{}\" data-robots=\"{}\" data-speed=\"{:.6g}\">\n", name, p.robots, p.speed);
        k.put("<title>{}, {} robots: {} robot-s/s</title>\n", name, grouped(p.robots), readable(p.speed));
        marker(k, si, x, y, colour[si]);
        // Values above the even lines' points, below the odd ones', so that close lines stay legible.
        k.text(x + 6, si % 2 ? y + 15 : y - 8, readable(p.speed), "start", fmt::format(" font-size=\"9\" fill=\"{}\"", colour[si]));
        k.put("</g>\n");
        continue;
      }
      const int below = static_cast<int>(std::count(missing_at_size.begin(), missing_at_size.end(), p.robots));
      missing_at_size.push_back(p.robots);
      notes.push_back(fmt::format("{} at {} robots: not measured{}{}", s.name, grouped(p.robots), p.missing.empty() ? "" : ": ",
                                  p.missing));
      const double y = bottom - 10 - 14 * below;
      k.put("<g class=\"missing\" data-series=\"{}\" data-robots=\"{}\">\n", name, p.robots);
      k.put("<title>{}</title>\n", xml_escape(notes.back()));
      marker(k, si, x, y, "#fff");
      k.text(x - 7, y + 4, fmt::format("not measured ({})", notes.size()), "end", fmt::format(" font-size=\"9\" fill=\"{}\"", colour[si]));
      k.put("</g>\n");
    }
  }

  // The legend, right of the plot.
  double legend_w = 0;
  for (std::size_t si = 0; si < f.series.size(); ++si) {
    const double y = top + 10 + line_h * static_cast<double>(si);
    const double x = right + legend_gap;
    k.put("<g class=\"legend\" data-series=\"{}\">\n", xml_escape(f.series[si].name));
    k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1.5\"/>\n", x, y, x + 24, y,
          colour[si]);
    marker(k, si, x + 12, y, colour[si]);
    k.text(x + 30, y + 4, f.series[si].name);
    k.put("</g>\n");
    legend_w = std::max(legend_w, 30 + estimated_text_width_px(f.series[si].name, 12));
  }

  // Under the plot: the gaps' reasons, then the caption.
  double y = bottom + 62, text_w = 0;
  for (std::size_t i = 0; i < notes.size(); ++i, y += line_h) {
    const std::string line = fmt::format("({}) {}", i + 1, notes[i]);
    k.text(10, y, line, "start", " class=\"note\" font-size=\"11\"");
    text_w = std::max(text_w, estimated_text_width_px(line, 11));
  }
  if (!notes.empty()) y += 6;
  for (const auto& c : f.caption) {
    k.text(10, y, c, "start", " class=\"caption\" font-size=\"11\" fill=\"#444\"");
    text_w = std::max(text_w, estimated_text_width_px(c, 11));
    y += line_h;
  }
  const double width = std::max({right + legend_gap + legend_w + 10, 20 + text_w, 20 + estimated_text_width_px(f.title, 12, true)});
  out << svg_open(width, y + 4, f.title);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  out << "</svg>\n";
}

}  // namespace sbs::sim
