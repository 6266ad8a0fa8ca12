#include "trajectory_svg.hpp"

#include "path_simplify.hpp"
#include "situation_colours.hpp"
#include "situation_timeline_svg.hpp"
#include "text_extent.hpp"
#include "xml_escape.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace sbs::sim {

std::string run_caption(const std::string& scenario, const std::string& rules_file, std::uint64_t seed, int trial) {
  const std::string file = std::filesystem::path(rules_file).filename().string();
  if (trial >= 0) return fmt::format("{} - {} - trial {}, seed {}", scenario, file, trial, seed);
  return fmt::format("{} - {} - seed {}", scenario, file, seed);
}

namespace {

constexpr double legend_font_px = 12, legend_row_px = 18, legend_gap_px = 18;
constexpr double swatch_px = 24, swatch_gap_px = 6;  // an item's sample, then its text

// A faded trail's age bands: the last 30 s in full, then each doubling of age about halves
// the opacity, down to a faint trace beyond 240 s, so that a run of any length shows where the
// robots went lately and only a haze of where they went before.
constexpr double band_ages_s[] = {30, 60, 120, 240};  // upper bound of each band's age, s
constexpr double band_opacities[] = {1, 0.55, 0.3, 0.16, 0.08};
constexpr int full_band = 0, faint_band = 4;
const char* const box_path_colour = "#5c3a1a";

// The band of a trail point at time t of a run that ended at end_s: 0 (newest, full) ..
// faint_band; with a window only two, in it and before it.
int age_band(double t, double end_s, const trajectory_style& style) {
  const double age = end_s - t;
  if (style.window_s > 0) return age <= style.window_s + 1e-9 ? full_band : faint_band;
  int band = 0;
  while (band < faint_band && age > band_ages_s[band] + 1e-9) ++band;
  return band;
}

// The points `pts[from..to]` thinned within the plot's resolution, as "x,y x,y ...".
std::string polyline_points(const std::vector<plot_point>& pts, std::size_t from, std::size_t to) {
  std::vector<plot_point> piece(pts.begin() + static_cast<std::ptrdiff_t>(from),
                                pts.begin() + static_cast<std::ptrdiff_t>(to) + 1);
  std::string o;
  for (std::size_t q : simplify_polyline(piece, trajectory_tolerance_px))
    o += fmt::format("{}{:.1f},{:.1f}", o.empty() ? "" : " ", piece[q][0], piece[q][1]);
  return o;
}

// The legend, in rows from x = left to at most x = right, the first row's baseline at y = top:
// what the run came to, then a sample and a text per item. Returns the last row's bottom, px.
double append_legend(fmt::memory_buffer& b, const scenario& s, const run_result& r, const trajectory_style& style,
                     double left, double right, double top) {
  auto it = std::back_inserter(b);
  struct item {
    std::string text;
    bool bold = false, new_row = false;
    std::function<void(double x, double y)> sample;  // drawn at (x, y - 4), swatch_px wide; none: text only
  };
  std::vector<item> items;
  items.push_back({fmt::format("{}: {:.1f} s, {} of {} boxes at the goal", s.name, r.end_s, r.boxes_at_goal, r.boxes_present),
                   true, false, nullptr});
  auto line = [&](std::string colour, double w, double opacity) {
    return [&b, colour, w, opacity](double x, double y) {
      fmt::format_to(std::back_inserter(b), "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\"{} stroke-width=\"{:g}\"/>\n",
                     x, y - 4, x + swatch_px, y - 4, colour, opacity < 1 ? fmt::format(" stroke-opacity=\"{:g}\"", opacity) : "", w);
    };
  };
  for (std::size_t k = 0; k < r.situation_names.size(); ++k)
    items.push_back({"robot in " + r.situation_names[k], false, k == 0, line(situation_colour(static_cast<int>(k)), 3, 1)});
  // the trail's age: three pieces at the opacities of its newest, middle and faint bands
  items.push_back({style.window_s > 0 ? fmt::format("trail: the last {:g} s in full, faint before", style.window_s)
                                      : fmt::format("trail: the last {:g} s in full, fading, faint past {:g} s", band_ages_s[0],
                                                    band_ages_s[faint_band - 1]),
                   false, false, [&b, &style](double x, double y) {
                     const double third = swatch_px / 3;
                     const double ops[] = {band_opacities[faint_band], style.window_s > 0 ? band_opacities[faint_band] : band_opacities[2],
                                           band_opacities[full_band]};
                     for (int q = 0; q < 3; ++q)
                       fmt::format_to(std::back_inserter(b), "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000\" stroke-opacity=\"{:g}\" stroke-width=\"3\"/>\n",
                                      x + q * third, y - 4, x + (q + 1) * third, y - 4, ops[q]);
                   }});
  items.push_back({"box path", false, false, line(box_path_colour, 4, 1)});
  items.push_back({"start", false, false, [&b](double x, double y) {
    fmt::format_to(std::back_inserter(b), "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"6\" fill=\"none\" stroke=\"#000\" stroke-dasharray=\"2 2\"/>\n", x + 12, y - 4);
  }});
  items.push_back({"end (heading)", false, false, [&b](double x, double y) {
    fmt::format_to(std::back_inserter(b), "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"6\" fill=\"#000\" fill-opacity=\"0.25\" stroke=\"#000\"/>\n", x + 12, y - 4);
  }});
  fmt::format_to(it, "<g class=\"legend\">\n");
  double x = left, y = top;
  for (const auto& i : items) {
    const double text_x = i.sample ? swatch_px + swatch_gap_px : 0;
    const double w = text_x + estimated_text_width_px(i.text, legend_font_px, i.bold);
    if (x > left && (i.new_row || x + w > right)) {
      x = left;
      y += legend_row_px;
    }
    if (i.sample) i.sample(x, y);
    fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\"{}>{}</text>\n", x + text_x, y, i.bold ? " font-weight=\"bold\"" : "",
                   xml_escape(i.text));
    x += w + legend_gap_px;
  }
  fmt::format_to(it, "</g>\n");
  return y + legend_row_px - legend_font_px;
}

}  // namespace

void write_trajectory_svg(std::ostream& out, const scenario& s, const run_result& r, const trajectory_style& style) {
  const std::string& caption = style.caption;
  const double margin = 30;
  const double W = s.arena.width_mm, H = s.arena.height_mm;
  const double lamp_extra = std::max(0.0, s.lamp.x_mm - W) + 40;
  // px per mm: 0.6, the paper's table 774 px wide with its lamp; a larger table within 900 px
  const double scale = std::min(0.6, 900 / (W + lamp_extra));
  const double thin = std::max(0.3, scale / 0.6);  // lines thinner on a table drawn smaller (a swarm's)
  const double width = margin * 2 + (W + lamp_extra) * scale;
  auto X = [&](double x) { return margin + x * scale; };
  auto Y = [&](double y) { return margin + (H - y) * scale; };
  // under the table: the scale bar and the caption, the legend in rows, then the timeline
  fmt::memory_buffer legend;
  const double legend_bottom = append_legend(legend, s, r, style, X(0), width - 10, Y(0) + 58);
  const double timeline_top = legend_bottom + 14;
  const double height = timeline_top + situation_timeline_height(r.robot_paths.size()) + margin;
  auto to_plot = [&](const std::vector<path_point>& path) {
    std::vector<plot_point> pts;
    pts.reserve(path.size());
    for (const auto& p : path) pts.push_back({X(p.where.x_mm), Y(p.where.y_mm)});
    return pts;
  };
  fmt::memory_buffer b;
  auto it = std::back_inserter(b);
  fmt::format_to(it,
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
                 "font-family=\"sans-serif\" font-size=\"12\">\n",
                 width, height);
  fmt::format_to(it, "<title>{} - {:.1f} s{}</title>\n", xml_escape(caption.empty() ? s.name : caption), r.end_s,
                 r.success ? ", task done" : "");
  // under the table: a scale bar of a round length near 150 px, then the caption
  const double want_mm = 150 / scale, decade = std::pow(10.0, std::floor(std::log10(want_mm)));
  double bar_mm = decade;
  for (double k : {2.0, 5.0}) if (k * decade <= want_mm) bar_mm = k * decade;
  const double by = Y(0) + 16;
  fmt::format_to(it, "<path d=\"M{0:.1f},{1:.1f} v4 h{2:.1f} v-4\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.5\"/>\n",
                 X(0), by - 4, bar_mm * scale);
  fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\">{:g} mm</text>\n", X(0) + bar_mm * scale + 6, by + 1, bar_mm);
  if (!caption.empty())
    fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#444\">{}</text>\n", X(0), by + 20, xml_escape(caption));
  // table and walls; the goal wall in heavy red
  fmt::format_to(it, "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#fbfaf5\" stroke=\"#333\" stroke-width=\"3\"/>\n",
                 X(0), Y(H), W * scale, H * scale);
  fmt::format_to(it, "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#c00\" stroke-width=\"6\"/>\n",
                 X(W), Y(0), Y(H));
  fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#c00\" text-anchor=\"end\">goal</text>\n", X(W) - 6, Y(H) - 6);
  // lamp
  fmt::format_to(it, "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"9\" fill=\"#ffd700\" stroke=\"#b8860b\"/>\n", X(s.lamp.x_mm), Y(s.lamp.y_mm));
  fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">lamp</text>\n", X(s.lamp.x_mm), Y(s.lamp.y_mm) + 22);

  // robots' trails: one polyline per run of the same situation and age band, each joined to
  // the next run's first point, so the trail is unbroken up to the robot's last pose
  for (std::size_t i = 0; i < r.robot_paths.size(); ++i) {
    const auto& path = r.robot_paths[i];
    if (path.empty()) continue;
    std::string name = i < r.robots.size() ? r.robots[i].name : fmt::format("r{}", i + 1);
    const auto pts = to_plot(path);
    fmt::format_to(it, "<g class=\"trail\" data-robot=\"{}\" fill=\"none\" stroke-width=\"{:g}\" stroke-linejoin=\"round\">\n",
                   xml_escape(name), 2 * thin);
    auto band = [&](std::size_t q) { return age_band(path[q].time_s, r.end_s, style); };
    for (std::size_t k = 0; k < path.size();) {
      std::size_t e = k;
      while (e + 1 < path.size() && path[e + 1].situation == path[k].situation && band(e + 1) == band(k)) ++e;
      const std::size_t stop = std::min(e + 1, path.size() - 1);
      const int level = band(k);
      fmt::format_to(it, "<polyline stroke=\"{}\"{} points=\"{}\"/>\n", situation_colour(path[k].situation),
                     level == full_band ? std::string()
                                        : fmt::format(" stroke-opacity=\"{:g}\" stroke-width=\"{:g}\"", band_opacities[level],
                                                      (level == faint_band ? 1.2 : 2) * thin),
                     polyline_points(pts, k, stop));
      k = e + 1;
    }
    fmt::format_to(it, "</g>\n");
  }

  // boxes: the whole path bold over the trails (on a white halo), start outline dashed, end filled
  for (const auto& path : r.box_paths) {
    if (path.empty()) continue;
    const std::string points = polyline_points(to_plot(path), 0, path.size() - 1);
    fmt::format_to(it, "<polyline fill=\"none\" stroke=\"#fff\" stroke-width=\"{:g}\" stroke-opacity=\"0.8\" "
                       "stroke-linejoin=\"round\" stroke-linecap=\"round\" points=\"{}\"/>\n", 8 * thin, points);
    fmt::format_to(it, "<polyline class=\"box-path\" fill=\"none\" stroke=\"{}\" stroke-width=\"{:g}\" "
                       "stroke-linejoin=\"round\" stroke-linecap=\"round\" points=\"{}\"/>\n", box_path_colour, 4 * thin, points);
  }
  for (size_t j = 0; j < r.box_paths.size(); ++j) {
    const auto& path = r.box_paths[j];
    if (path.empty()) continue;
    for (int end = 0; end < 2; ++end) {
      const auto& p = end ? path.back().where : path.front().where;
      double sx = s.physics.light_box_size_x_mm, sy = s.physics.light_box_size_y_mm;
      if (j < r.box_sizes_mm.size()) sx = r.box_sizes_mm[j][0], sy = r.box_sizes_mm[j][1];
      fmt::format_to(it,
                     "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" transform=\"rotate({:.1f} {:.1f} {:.1f})\" "
                     "fill=\"{}\" stroke=\"#8b5a2b\" stroke-width=\"1.5\"{}/>\n",
                     X(p.x_mm) - sx * scale / 2, Y(p.y_mm) - sy * scale / 2, sx * scale, sy * scale, -p.heading_deg,
                     X(p.x_mm), Y(p.y_mm), end ? "#deb887" : "none", end ? "" : " stroke-dasharray=\"3 2\"");
    }
  }

  // robots: start dashed, end filled in the situation it ended in, with its heading and name
  for (size_t i = 0; i < r.robot_paths.size(); ++i) {
    const auto& path = r.robot_paths[i];
    if (path.empty()) continue;
    const auto& a = path.front().where;
    const auto& z = path.back().where;
    const double d = i < r.robots.size() && r.robots[i].diameter_mm > 0 ? r.robots[i].diameter_mm
                                                                        : s.physics.robot.body_diameter_mm;
    double rr = d / 2 * scale;
    std::string name = i < r.robots.size() ? r.robots[i].name : fmt::format("r{}", i + 1);
    fmt::format_to(it, "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"none\" stroke=\"#000\" stroke-dasharray=\"2 2\"/>\n", X(a.x_mm), Y(a.y_mm), rr);
    fmt::format_to(it, "<circle class=\"robot-end\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"{}\" fill-opacity=\"0.6\" stroke=\"#000\" stroke-width=\"{:g}\"/>\n",
                   X(z.x_mm), Y(z.y_mm), rr, situation_colour(path.back().situation), 1.5 * thin);
    double hx = std::cos(z.heading_deg * M_PI / 180) * rr, hy = std::sin(z.heading_deg * M_PI / 180) * rr;
    fmt::format_to(it, "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000\" stroke-width=\"{:g}\"/>\n",
                   X(z.x_mm), Y(z.y_mm), X(z.x_mm) + hx, Y(z.y_mm) - hy, 2 * thin);
    if (2 * rr >= 12)  // a body under 12 px: its name would outweigh it (and bury the others)
      fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" font-weight=\"bold\">{}</text>\n", X(z.x_mm) + rr + 2, Y(z.y_mm) - rr, xml_escape(name));
  }

  fmt::format_to(it, "{}", std::string_view(legend.data(), legend.size()));
  append_situation_timeline(b, s, r, {X(0), timeline_top, W * scale});
  fmt::format_to(it, "</svg>\n");
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

}  // namespace sbs::sim
