#include "scaling_svg.hpp"

#include <algorithm>
#include <cmath>
#include <map>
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
  bool gaps = false;
  for (const auto& s : f.series)
    for (const auto& p : s.points) gaps = gaps || p.speed <= 0;
  // The gaps' marks sit in a strip above the horizontal axis: a decade below the slowest point.
  const double y_lo = std::floor(std::log10(v_lo)) - (gaps ? 1 : 0), y_hi = std::max(y_lo + 1, std::ceil(std::log10(v_hi)));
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

  // The lines, broken where a size is missing.
  for (std::size_t si = 0; si < f.series.size(); ++si) {
    std::vector<std::string> runs(1);
    for (const auto& p : f.series[si].points) {
      if (p.speed > 0)
        runs.back() += fmt::format("{}{:.1f},{:.1f}", runs.back().empty() ? "" : " ", X(p.robots), Y(p.speed));
      else if (!runs.back().empty())
        runs.emplace_back();
    }
    for (const auto& r : runs)
      if (!r.empty())
        k.put("<polyline class=\"line\" data-series=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\"/>\n",
              xml_escape(f.series[si].name), r, colour[si]);
  }
  // Each point's value right of it; the values at one size pushed apart to stay legible.
  std::map<int, std::vector<std::pair<double, std::size_t>>> at_size;  // robots -> (point's y, line)
  for (std::size_t si = 0; si < f.series.size(); ++si)
    for (const auto& p : f.series[si].points)
      if (p.speed > 0) at_size[p.robots].emplace_back(Y(p.speed), si);
  std::map<std::pair<int, std::size_t>, double> label_y;
  for (auto& [n, ys] : at_size) {
    std::sort(ys.begin(), ys.end());
    double last = -1e9;
    for (const auto& [y, si] : ys) last = label_y[{n, si}] = std::max(y + 3, last + 11);
  }
  std::vector<std::string> notes;
  std::map<int, int> missing_at_size;  // gaps drawn at each size so far: they stack up
  for (std::size_t si = 0; si < f.series.size(); ++si) {
    const auto& s = f.series[si];
    const std::string name = xml_escape(s.name);
    for (const auto& p : s.points) {
      const double x = X(p.robots);
      if (p.speed > 0) {
        k.put("<g class=\"point\" data-series=\"{}\" data-robots=\"{}\" data-speed=\"{:.6g}\">\n", name, p.robots, p.speed);
        k.put("<title>{}, {} robots: {} robot-s/s</title>\n", name, grouped(p.robots), readable(p.speed));
        marker(k, si, x, Y(p.speed), colour[si]);
        // A white halo keeps the value legible where a line crosses it.
        k.text(x + 7, label_y[{p.robots, si}], readable(p.speed), "start",
               fmt::format(" font-size=\"9\" fill=\"{}\" stroke=\"#fff\" stroke-width=\"3\" paint-order=\"stroke\"", colour[si]));
        k.put("</g>\n");
        continue;
      }
      notes.push_back(fmt::format("{} at {} robots: not measured{}{}", s.name, grouped(p.robots), p.missing.empty() ? "" : ": ",
                                  p.missing));
      const double y = bottom - 10 - 14 * missing_at_size[p.robots]++;
      k.put("<g class=\"missing\" data-series=\"{}\" data-robots=\"{}\">\n", name, p.robots);
      k.put("<title>{}</title>\n", xml_escape(notes.back()));
      marker(k, si, x, y, "#fff");
      k.text(x + 7, y + 3, fmt::format("({})", notes.size()), "start", fmt::format(" font-size=\"9\" fill=\"{}\"", colour[si]));
      k.put("</g>\n");
    }
  }

  // The legend, right of the plot; a hollow marker on the axis when a size is missing.
  double legend_w = 0;
  const double lx = right + legend_gap;
  auto legend_text = [&](double y, const std::string& t) {
    k.text(lx + 30, y + 4, t);
    legend_w = std::max(legend_w, 30 + estimated_text_width_px(t, 12));
  };
  for (std::size_t si = 0; si < f.series.size(); ++si) {
    const double y = top + 10 + line_h * static_cast<double>(si);
    k.put("<g class=\"legend\" data-series=\"{}\">\n", xml_escape(f.series[si].name));
    k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1.5\"/>\n", lx, y, lx + 24,
          y, colour[si]);
    marker(k, si, lx + 12, y, colour[si]);
    legend_text(y, f.series[si].name);
    k.put("</g>\n");
  }
  if (!notes.empty()) {
    const double y = top + 10 + line_h * static_cast<double>(f.series.size());
    k.put("<g class=\"legend\" data-series=\"\">\n");
    k.put("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"#fff\" stroke=\"#666\"/>\n", lx + 12, y);
    legend_text(y, "hollow, on the axis: not measured (see below)");
    k.put("</g>\n");
  }

  // Under the plot: the gaps' reasons, then the caption, each wrapped to the figure's width.
  const double wrap_w = std::max(right + legend_gap + legend_w, 700.0) - 10;
  double y = bottom + 62;
  auto paragraph = [&](const std::string& t, const std::string& extra) {
    std::string line, word;
    auto flush = [&] {
      k.text(10, y, line, "start", extra);
      y += line_h - 2;
      line.clear();
    };
    for (std::size_t i = 0; i <= t.size(); ++i) {
      if (i < t.size() && t[i] != ' ') {
        word += t[i];
        continue;
      }
      if (word.empty()) continue;
      const std::string longer = line.empty() ? word : line + " " + word;
      if (!line.empty() && estimated_text_width_px(longer, 11) > wrap_w) {
        flush();
        line = word;
      } else {
        line = longer;
      }
      word.clear();
    }
    if (!line.empty()) flush();
  };
  for (std::size_t i = 0; i < notes.size(); ++i) paragraph(fmt::format("({}) {}", i + 1, notes[i]), " class=\"note\" font-size=\"11\"");
  if (!notes.empty()) y += 6;
  for (const auto& c : f.caption) paragraph(c, " class=\"caption\" font-size=\"11\" fill=\"#444\"");
  const double width = std::max({wrap_w + 20, 20 + estimated_text_width_px(f.title, 12, true)});
  out << svg_open(width, y + 4, f.title);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  out << "</svg>\n";
}

}  // namespace sbs::sim
