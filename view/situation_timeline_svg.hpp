#pragma once
// The situation timeline under a trajectory plot: one strip per robot, coloured by the
// situation it was in, a mark at each change, a time axis in seconds, and the scenario's events
// (robots or boxes added, removed, broken) marked across all strips.
#include <cstddef>

#include <fmt/format.h>

#include "sim/runner.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {

/// Where the timeline goes in the drawing, px.
struct timeline_frame {
  double left = 0, top = 0;  ///< the strips' top-left corner (robot names go left of it)
  double width = 0;          ///< the strips' width: 0 s to the run's end
};

/// Robots given a strip of their own; the others are counted in a line under the strips.
inline constexpr std::size_t timeline_max_strips = 16;

/// The timeline's height for `robots` robots, px (axis and event labels included).
double situation_timeline_height(std::size_t robots);

/// Appends the timeline of `r` (run with run_options::keep_paths) on `s` to the SVG in `b`.
void append_situation_timeline(fmt::memory_buffer& b, const scenario& s, const run_result& r,
                               const timeline_frame& at);

}  // namespace sbs::sim
