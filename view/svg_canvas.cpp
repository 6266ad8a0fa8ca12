#include "svg_canvas.hpp"

#include <cmath>

#include "xml_escape.hpp"

namespace sbs::sim {

void svg_canvas::text(double x, double y, const std::string& s, const char* anchor, const std::string& extra) {
  put("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"{}\"{}>{}</text>\n", x, y, anchor, extra, xml_escape(s));
}

void svg_canvas::axis(double y, double x_lo, double x_hi, const std::vector<std::pair<double, std::string>>& ticks,
                      const std::string& label_extra) {
  put("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#333\"/>\n", x_lo, y, x_hi, y);
  for (const auto& [x, label] : ticks) {
    put("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#333\"/>\n", x, y, y + 4);
    text(x, y + 15, label, "middle", label_extra);
  }
}

void svg_canvas::change_row(double cy, const std::string& from, const std::string& to, double said_x,
                            const std::string& said, const std::function<void()>& marks) {
  put("<g class=\"change\" data-change=\"{}-to-{}\">\n", xml_escape(from), xml_escape(to));
  put("<text x=\"10\" y=\"{:.1f}\">{} -&gt; {}</text>\n", cy + 4, xml_escape(from), xml_escape(to));
  marks();
  put("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\">{}</text>\n", said_x, cy + 4, said);
  put("</g>\n");
}

double round_step(double raw) {
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

std::string svg_open(double width, double height, const std::string& title) {
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<title>{}</title>\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n",
      width, height, xml_escape(title));
}

}  // namespace sbs::sim
