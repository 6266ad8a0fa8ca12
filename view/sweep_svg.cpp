#include "sweep_svg.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "lab/experiment.hpp"
#include "sim/physics_keys.hpp"
#include "svg_canvas.hpp"
#include "xml_escape.hpp"

namespace sbs::sim {
namespace {

// One colour per file (the first is the reference), as the trajectory plot's palette.
const char* file_colour(std::size_t i) {
  static const char* c[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f"};
  return c[i % 8];
}

std::string key_with_unit(const std::string& key) {
  const std::string unit = physics_key_unit(key);
  return unit.empty() ? key : fmt::format("{} ({})", key, unit);
}

/// Ticks for [lo, hi]: every value when there are few, else about 6 round numbers.
std::vector<double> ticks(const std::vector<double>& values, double lo, double hi) {
  if (values.size() <= 10) return values;
  const double raw = (hi - lo) / 6, mag = std::pow(10, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push_back(std::abs(t) < step * 1e-9 ? 0 : t);
  return out;
}

/// The success rate's colour: a light-to-dark blue ramp (0 light, 1 dark), readable in grey.
std::string rate_colour(double r) {
  const double lo[3] = {247, 251, 255}, hi[3] = {8, 48, 107};
  auto ch = [&](int k) { return static_cast<int>(std::lround(lo[k] + (hi[k] - lo[k]) * std::clamp(r, 0.0, 1.0))); };
  return fmt::format("#{:02x}{:02x}{:02x}", ch(0), ch(1), ch(2));
}

/// The figure's title lines: what is drawn, the files, the trials and the seed.
std::vector<std::string> title_lines(const sweep_data& d, const std::string& what) {
  const auto& c = d.config;
  std::vector<std::string> out{what};
  for (std::size_t f = 0; f < c.rules_files.size(); ++f)
    out.push_back(fmt::format("{} = {}{}", file_label(f), c.rules_files[f],
                              f == 0 && c.rules_files.size() > 1 ? " (the reference)" : ""));
  out.push_back(fmt::format("{} trials per situation, point and file, seed {}; {}", c.trials, c.seed,
                            c.time_limit_s > 0 ? fmt::format("time limit {:g} s", c.time_limit_s)
                                               : std::string("the scenario's time limit")));
  out.push_back(fmt::format("trial i is the same world at every point{}",
                            c.rules_files.size() > 1 ? " and for every file" : ""));
  std::string set;
  for (const auto& p : c.physics) set += fmt::format("{}{}={}", set.empty() ? "set: " : ", ", p.key, p.value);
  if (!set.empty()) out.push_back(set);
  if (!d.shards.empty()) out.push_back(fmt::format("INCOMPLETE: {} of {} shards", d.shards.size(), c.shard_count));
  return out;
}

void header(svg_canvas& k, double width, double height, const std::vector<std::string>& title) {
  k.put("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" "
        "font-family=\"sans-serif\" font-size=\"12\">\n",
        width, height, width, height);
  k.put("<title>{}</title>\n", xml_escape(title.front()));
  k.put("<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n");
  double y = 24;
  for (std::size_t i = 0; i < title.size(); ++i) {
    k.text(20, y, title[i], "start", i == 0 ? " font-size=\"16\" font-weight=\"bold\"" : "");
    y += i == 0 ? 20 : 16;
  }
}

double title_height(const std::vector<std::string>& title) { return 24 + 20 + 16.0 * (title.size() - 1) + 10; }

/// A file's letter and its name without folder and extension, as the legend shows it: "A yamada-saito".
std::string legend_name(const sweep_config& c, std::size_t f) {
  return fmt::format("{} {}", file_label(f), std::filesystem::path(c.rules_files[f]).stem().string());
}

/// One key: per situation a panel, success rate (0..100%) against the key, a line per file.
void line_figure(svg_canvas& k, const sweep_data& d) {
  const auto& c = d.config;
  const auto& axis = c.axes.front();
  const auto cells = sweep_statistics(d);
  const auto title = title_lines(d, fmt::format("Success rate against {}, 95% Wilson intervals", key_with_unit(axis.key)));
  const double pw = 420, ph = 260, ml = 60, mr = 20, mt = 34, mb = 50;
  const std::size_t n = c.situations.size(), cols = n > 1 ? 2 : 1, rows = (n + cols - 1) / cols;
  const double width = std::max(cols * (ml + pw + mr) + 20, 720.0);
  // The file legend: one line sample and the file's name per file, in rows that fit the width.
  std::vector<std::pair<double, int>> at;  // each entry's x and row
  {
    double lx = 20;
    int row = 0;
    for (std::size_t f = 0; f < c.rules_files.size(); ++f) {
      const double w = 30 + 7.0 * double(legend_name(c, f).size()) + 24;
      if (lx > 20 && lx + w > width - 20) lx = 20, ++row;
      at.emplace_back(lx, row);
      lx += w;
    }
  }
  const int legend_rows = at.empty() ? 1 : at.back().second + 1;
  const double top = title_height(title) + 22 + 18.0 * (legend_rows - 1);  // below the legend
  const double height = top + rows * (mt + ph + mb) + 10;
  header(k, width, height, title);
  for (std::size_t f = 0; f < c.rules_files.size(); ++f) {
    const double lx = at[f].first, ly = title_height(title) + 22 + 18.0 * at[f].second;
    k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"2.5\"/>\n", lx,
          ly - 16, lx + 24, ly - 16, file_colour(f));
    k.put("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"/>\n", lx + 12, ly - 16, file_colour(f));
    k.text(lx + 30, ly - 12, legend_name(c, f));
  }
  auto [mn, mx] = std::minmax_element(axis.values.begin(), axis.values.end());
  double lo = *mn, hi = *mx;
  const double pad = hi > lo ? (hi - lo) * 0.05 : std::max(std::abs(lo) * 0.1, 1.0);
  lo -= pad, hi += pad;
  const auto xt = ticks(axis.values, lo, hi);
  for (std::size_t si = 0; si < n; ++si) {
    const auto& s = c.situations[si];
    const double ox = 20 + (si % cols) * (ml + pw + mr) + ml, oy = top + (si / cols) * (mt + ph + mb) + mt;
    auto X = [&](double v) { return ox + (v - lo) / (hi - lo) * pw; };
    auto Y = [&](double r) { return oy + (1 - r) * ph; };
    k.put("<g class=\"panel\" data-situation=\"{}\">\n", xml_escape(s));
    k.text(ox, oy - 12, s, "start", " font-size=\"14\" font-weight=\"bold\"");
    k.put("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#fbfbfb\" stroke=\"#444\"/>\n", ox, oy,
          pw, ph);
    for (int t = 0; t <= 5; ++t) {
      const double r = t / 5.0;
      k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>\n", ox, Y(r), ox + pw, Y(r));
      k.text(ox - 6, Y(r) + 4, fmt::format("{}%", t * 20), "end");
    }
    for (double t : xt) {
      k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#444\"/>\n", X(t), oy + ph, X(t), oy + ph + 5);
      k.text(X(t), oy + ph + 18, fmt::format("{:g}", t), "middle");
    }
    k.text(ox + pw / 2, oy + ph + 38, key_with_unit(axis.key), "middle");
    k.text(ox - 44, oy + ph / 2, "success rate", "middle",
           fmt::format(" transform=\"rotate(-90 {:.1f} {:.1f})\"", ox - 44, oy + ph / 2));
    const std::size_t files = c.rules_files.size();
    for (std::size_t f = 0; f < files; ++f) {
      // Files side by side at a point, a few px apart, so that their bars do not hide each other.
      const double dx = (static_cast<double>(f) - (files - 1) / 2.0) * 5;
      std::vector<std::pair<double, const situation_summary*>> pts;
      for (const auto& cell : cells)
        if (cell.file == f && cell.stats.name == s) pts.emplace_back(axis.values[cell.point], &cell.stats);
      std::sort(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.first < b.first; });
      k.put("<g class=\"file\" data-file=\"{}\">\n", file_label(f));
      std::string line;
      for (auto& [v, st] : pts) line += fmt::format("{:.1f},{:.1f} ", X(v) + dx, Y(st->success_rate));
      k.put("<polyline class=\"rate\" data-file=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\" points=\"{}\"/>\n",
            file_label(f), file_colour(f), line);
      for (auto& [v, st] : pts) {
        const double x = X(v) + dx;
        k.put("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\" stroke-width=\"1.2\"/>\n", x,
              Y(st->ci_low), Y(st->ci_high), file_colour(f));
        for (double r : {st->ci_low, st->ci_high})
          k.put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"1.2\"/>\n", x - 3,
                Y(r), x + 3, Y(r), file_colour(f));
        k.put("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3.5\" fill=\"{}\"><title>{} {}={:g}: {} of {} ({:.1f}%, 95% {:.1f}-{:.1f}%)</title></circle>\n",
              x, Y(st->success_rate), file_colour(f), file_label(f), axis.key, v, st->successes, st->trials,
              100 * st->success_rate, 100 * st->ci_low, 100 * st->ci_high);
      }
      k.put("</g>\n");
    }
    k.put("</g>\n");
  }
}

/// Two keys: per situation (rows) and file (side by side) a heat map of the success rate.
void heat_figure(svg_canvas& k, const sweep_data& d) {
  const auto& c = d.config;
  const auto &ax = c.axes[0], &ay = c.axes[1];
  const auto cells = sweep_statistics(d);
  const auto title = title_lines(d, fmt::format("Success rate over {} and {}", key_with_unit(ax.key), key_with_unit(ay.key)));
  // Cells in value order along each axis (the grid's own order may be any).
  auto order = [](const sweep_axis& a) {
    std::vector<std::size_t> o(a.values.size());
    for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
    std::sort(o.begin(), o.end(), [&](auto x, auto y) { return a.values[x] < a.values[y]; });
    std::vector<std::size_t> rank(o.size());
    for (std::size_t i = 0; i < o.size(); ++i) rank[o[i]] = i;
    return rank;
  };
  const auto rx = order(ax), ry = order(ay);
  const std::size_t nx = ax.values.size(), ny = ay.values.size();
  const double cw = std::clamp(300.0 / nx, 6.0, 48.0), chh = std::clamp(200.0 / ny, 6.0, 36.0);
  const double pw = cw * nx, ph = chh * ny, ml = 70, mr = 24, mt = 34, mb = 52;
  const std::size_t files = c.rules_files.size(), sits = c.situations.size();
  // A row per situation, the files side by side (three to a row): the paired view.
  const std::size_t cols = std::min<std::size_t>(files, 3), rows_per_situation = (files + cols - 1) / cols;
  const double top = title_height(title) + 40;  // the colour bar below the title
  const double width = std::max(cols * (ml + pw + mr) + 20, 720.0),
               height = top + sits * rows_per_situation * (mt + ph + mb) + 10;
  header(k, width, height, title);
  // The colour bar: 0% .. 100% in ten steps.
  for (int i = 0; i < 10; ++i)
    k.put("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"20\" height=\"12\" fill=\"{}\" stroke=\"#888\" stroke-width=\"0.5\"/>\n",
          140 + i * 20.0, top - 34, rate_colour((i + 0.5) / 10));
  k.text(20, top - 24, "success rate (%)");
  k.text(140, top - 8, "0%", "middle");
  k.text(240, top - 8, "50%", "middle");
  k.text(340, top - 8, "100%", "middle");
  k.put("<rect x=\"370\" y=\"{:.1f}\" width=\"20\" height=\"12\" fill=\"#bbbbbb\" stroke=\"#888\" stroke-width=\"0.5\"/>\n", top - 34);
  k.text(396, top - 24, "no trials");
  for (std::size_t si = 0; si < sits; ++si)
    for (std::size_t f = 0; f < files; ++f) {
      const auto& s = c.situations[si];
      const std::size_t row = si * rows_per_situation + f / cols;
      const double ox = 20 + (f % cols) * (ml + pw + mr) + ml, oy = top + row * (mt + ph + mb) + mt;
      k.put("<g class=\"panel\" data-situation=\"{}\" data-file=\"{}\">\n", xml_escape(s), file_label(f));
      k.text(ox, oy - 12, fmt::format("{}  {}", s, legend_name(c, f)), "start", " font-size=\"14\" font-weight=\"bold\"");
      k.put("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#bbbbbb\"/>\n", ox, oy, pw, ph);
      for (const auto& cell : cells) {
        if (cell.file != f || cell.stats.name != s) continue;
        const auto at = point_indices(c, cell.point);
        const double x = ox + rx[at[0]] * cw, y = oy + (ny - 1 - ry[at[1]]) * chh;
        const auto& st = cell.stats;
        k.put("<rect class=\"cell\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"><title>{}={:g}, "
              "{}={:g}: {} of {} ({:.1f}%, 95% {:.1f}-{:.1f}%)</title></rect>\n",
              x, y, cw, chh, rate_colour(st.success_rate), ax.key, ax.values[at[0]], ay.key, ay.values[at[1]],
              st.successes, st.trials, 100 * st.success_rate, 100 * st.ci_low, 100 * st.ci_high);
        if (cw >= 30 && chh >= 14)
          k.text(x + cw / 2, y + chh / 2 + 4, fmt::format("{:.0f}", 100 * st.success_rate), "middle",
                 st.success_rate > 0.5 ? " fill=\"#ffffff\"" : " fill=\"#000000\"");
      }
      k.put("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#444\"/>\n", ox, oy, pw, ph);
      // Tick labels: every value when they fit, else every few.
      const std::size_t sx = static_cast<std::size_t>(std::ceil(40.0 / cw)), sy = static_cast<std::size_t>(std::ceil(14.0 / chh));
      for (std::size_t i = 0; i < nx; ++i)
        if (rx[i] % sx == 0) k.text(ox + (rx[i] + 0.5) * cw, oy + ph + 16, fmt::format("{:g}", ax.values[i]), "middle");
      for (std::size_t i = 0; i < ny; ++i)
        if (ry[i] % sy == 0) k.text(ox - 6, oy + (ny - 1 - ry[i] + 0.5) * chh + 4, fmt::format("{:g}", ay.values[i]), "end");
      k.text(ox + pw / 2, oy + ph + 36, key_with_unit(ax.key), "middle");
      k.text(ox - 54, oy + ph / 2, key_with_unit(ay.key), "middle",
             fmt::format(" transform=\"rotate(-90 {:.1f} {:.1f})\"", ox - 54, oy + ph / 2));
      k.put("</g>\n");
    }
}

}  // namespace

std::string sweep_svg_problem(const sweep_config& c) {
  if (c.axes.empty() || c.axes.size() > 2)
    return fmt::format("a figure draws one varied key (lines) or two (heat maps), the sweep varies {}", c.axes.size());
  return "";
}

void write_sweep_svg(std::ostream& out, const sweep_data& d) {
  if (const auto why = sweep_svg_problem(d.config); !why.empty()) throw std::invalid_argument(why);
  fmt::memory_buffer b;
  svg_canvas k{b};
  if (d.config.axes.size() == 1) line_figure(k, d);
  else heat_figure(k, d);
  k.put("</svg>\n");
  out.write(k.b.data(), static_cast<std::streamsize>(k.b.size()));
}

}  // namespace sbs::sim
