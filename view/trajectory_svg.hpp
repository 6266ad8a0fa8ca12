#pragma once
// A trajectory plot in the style of the paper's figures 9-13: the table, the goal wall, the
// lamp, each robot's path coloured by the situation it was in and fading with its age, each
// box's path in bold, start and end marks, and under the table a legend and a situation timeline
// (view/situation_timeline_svg.hpp). Paths are thinned within the drawing's resolution, so a
// long run stays small: 1800 s of four robots is under 300 KB.
#include <cstdint>
#include <ostream>
#include <string>

#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {

/// How the plot draws time on the table.
struct trajectory_style {
  /// > 0: each robot's last `window_s` seconds (before the run's end) in full, the earlier
  /// trail faint; 0: the trail fades with its age (the last 30 s in full, about half as opaque
  /// at each doubling of age, faint past 240 s). Seconds.
  double window_s = 0;
  /// The rules file, trial and seed (run_caption), written under the
  /// table and in the title; empty: the scenario's name in the title only.
  std::string caption;
};

/// A run's caption, "S3 - yamada-saito.sbs - seed 1" (with `trial` >= 0: "... - trial 2, seed
/// 1"): the rules by their file name, as the trajectory SVG and the replay show it.
std::string run_caption(const std::string& scenario, const std::string& rules_file, std::uint64_t seed,
                        int trial = -1);

/// The plot's resolution: points closer than this to the drawn line are dropped, px.
inline constexpr double trajectory_tolerance_px = 0.5;

/// Writes an SVG of `r` (run with run_options::keep_paths) on `s`'s table (0.6 px/mm, less for a
/// table that would pass 900 px), with a scale bar, the legend in rows within the picture's width
/// and the situation timeline under it.
void write_trajectory_svg(std::ostream& out, const scenario& s, const run_result& r,
                          const trajectory_style& style = {});

}  // namespace sbs::sim
