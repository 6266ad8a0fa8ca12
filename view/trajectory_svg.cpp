#include "trajectory_svg.hpp"

#include "xml_escape.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <string>

namespace sbs::sim {
namespace {

// One colour per situation index; the paper's four first.
const char* situation_colour(int i) {
  static const char* c[] = {"#1f77b4", "#2ca02c", "#d62728", "#7f7f7f", "#9467bd", "#8c564b"};
  return i < 0 ? "#000000" : c[static_cast<size_t>(i) % 6];
}

}  // namespace

void write_trajectory_svg(std::ostream& out, const scenario& s, const run_result& r, const std::string& caption) {
  const double scale = 0.6;  // px per mm
  const double margin = 30;
  const double W = s.arena.width_mm, H = s.arena.height_mm;
  const double lamp_extra = std::max(0.0, s.lamp.x_mm - W) + 40;
  const double legend_w = 190;
  const double width = margin * 2 + (W + lamp_extra) * scale + legend_w;
  const double height = margin * 2 + H * scale + 40;  // the scale bar and the caption under the table
  auto X = [&](double x) { return margin + x * scale; };
  auto Y = [&](double y) { return margin + (H - y) * scale; };
  fmt::memory_buffer b;
  auto it = std::back_inserter(b);
  fmt::format_to(it,
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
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

  // boxes: path in brown dashes, start outline dashed, end filled
  for (const auto& path : r.box_paths) {
    if (path.empty()) continue;
    fmt::format_to(it, "<polyline fill=\"none\" stroke=\"#8b5a2b\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\" points=\"");
    for (size_t k = 0; k < path.size(); k += 5) fmt::format_to(it, "{:.1f},{:.1f} ", X(path[k].where.x_mm), Y(path[k].where.y_mm));
    fmt::format_to(it, "{:.1f},{:.1f}\"/>\n", X(path.back().where.x_mm), Y(path.back().where.y_mm));
  }
  for (size_t j = 0; j < r.box_paths.size(); ++j) {
    const auto& path = r.box_paths[j];
    if (path.empty()) continue;
    // box size from the scenario's kind is not in the result: draw 70 mm squares unless heavy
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

  // robots: one polyline per run of the same situation
  for (size_t i = 0; i < r.robot_paths.size(); ++i) {
    const auto& path = r.robot_paths[i];
    if (path.empty()) continue;
    size_t k = 0;
    while (k < path.size()) {
      size_t e = k;
      while (e + 1 < path.size() && path[e + 1].situation == path[k].situation) ++e;
      size_t stop = std::min(e + 1, path.size() - 1);  // join to the next run's first point
      fmt::format_to(it, "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"2\" points=\"", situation_colour(path[k].situation));
      for (size_t q = k; q <= stop; ++q) fmt::format_to(it, "{:.1f},{:.1f} ", X(path[q].where.x_mm), Y(path[q].where.y_mm));
      fmt::format_to(it, "\"/>\n");
      k = e + 1;
    }
    const auto& a = path.front().where;
    const auto& z = path.back().where;
    const double d = i < r.robots.size() && r.robots[i].diameter_mm > 0 ? r.robots[i].diameter_mm
                                                                        : s.physics.robot.body_diameter_mm;
    double rr = d / 2 * scale;
    std::string name = i < r.robots.size() ? r.robots[i].name : fmt::format("r{}", i + 1);
    fmt::format_to(it, "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"none\" stroke=\"#000\" stroke-dasharray=\"2 2\"/>\n", X(a.x_mm), Y(a.y_mm), rr);
    fmt::format_to(it, "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"#000\" fill-opacity=\"0.25\" stroke=\"#000\"/>\n", X(z.x_mm), Y(z.y_mm), rr);
    double hx = std::cos(z.heading_deg * M_PI / 180) * rr, hy = std::sin(z.heading_deg * M_PI / 180) * rr;
    fmt::format_to(it, "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000\" stroke-width=\"2\"/>\n",
                   X(z.x_mm), Y(z.y_mm), X(z.x_mm) + hx, Y(z.y_mm) - hy);
    fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\">{}</text>\n", X(a.x_mm) + rr + 2, Y(a.y_mm) - rr, xml_escape(name));
  }

  // legend
  double lx = margin * 2 + (W + lamp_extra) * scale, ly = margin + 10;
  fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\" font-weight=\"bold\">{}</text>\n", lx, ly, xml_escape(s.name));
  ly += 18;
  fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\">{:.1f} s, {} of {} boxes at goal</text>\n", lx, ly, r.end_s, r.boxes_at_goal, r.boxes_present);
  ly += 22;
  for (size_t k = 0; k < r.situation_names.size(); ++k) {
    fmt::format_to(it, "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"3\"/>\n", lx, ly - 4, lx + 24, ly - 4,
                   situation_colour(static_cast<int>(k)));
    fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\">robot in {}</text>\n", lx + 30, ly, xml_escape(r.situation_names[k]));
    ly += 18;
  }
  fmt::format_to(it, "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#8b5a2b\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>\n", lx, ly - 4, lx + 24, ly - 4);
  fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\">box path</text>\n", lx + 30, ly);
  ly += 18;
  fmt::format_to(it, "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"6\" fill=\"none\" stroke=\"#000\" stroke-dasharray=\"2 2\"/>\n", lx + 12, ly - 4);
  fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\">start</text>\n", lx + 30, ly);
  ly += 18;
  fmt::format_to(it, "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"6\" fill=\"#000\" fill-opacity=\"0.25\" stroke=\"#000\"/>\n", lx + 12, ly - 4);
  fmt::format_to(it, "<text x=\"{:.1f}\" y=\"{:.1f}\">end (heading)</text>\n", lx + 30, ly);
  fmt::format_to(it, "</svg>\n");
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
}

}  // namespace sbs::sim
