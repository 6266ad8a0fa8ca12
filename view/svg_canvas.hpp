#pragma once
// The pieces the SVG figures share (the batch summary, the comparison, the sweep, the run's
// situation timeline): formatted text into one buffer, escaped <text>, a tick axis, round
// tick steps and a standalone figure's opening.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace sbs::sim {

/// An SVG being written into `b`.
struct svg_canvas {
  fmt::memory_buffer& b;  ///< the text so far

  /// Appends `f` formatted with `a`.
  template <class... A>
  void put(fmt::format_string<A...> f, A&&... a) {
    fmt::format_to(std::back_inserter(b), f, std::forward<A>(a)...);
  }
  /// A <text> at (x, y), px, of `s` escaped; `extra`: more attributes (" font-size=\"10\"").
  void text(double x, double y, const std::string& s, const char* anchor = "start", const std::string& extra = "");
  /// A horizontal axis at y, px: its line from x_lo to x_hi, then at each tick (its x, its
  /// label) a 4 px mark down and the label 15 px below, centred, with attributes `label_extra`.
  void axis(double y, double x_lo, double x_hi, const std::vector<std::pair<double, std::string>>& ticks,
            const std::string& label_extra = "");
  /// One row of a "situation changes" panel, centred on `cy` px: <g class="change"
  /// data-change="FROM-to-TO">, the label "FROM -> TO" at x 10 px, what `marks` draws (the
  /// figure's bars and dots), then `said` at x `said_x` px in 10 px type.
  void change_row(double cy, const std::string& from, const std::string& to, double said_x, const std::string& said,
                  const std::function<void()>& marks);
};

/// The smallest of 1, 2, 5 or 10 times a power of ten that is at least `raw` (> 0): a round
/// step between ticks (raw = the range / the most ticks wanted).
double round_step(double raw);

/// A standalone figure's opening: <svg> `width` x `height` px (sans-serif, 12 px), its <title>
/// (`title` escaped) and a white background.
std::string svg_open(double width, double height, const std::string& title);

}  // namespace sbs::sim
