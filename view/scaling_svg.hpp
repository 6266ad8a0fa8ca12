#pragma once
// The simulator's scaling figure (`bench_sim_bench --curve-svg FILE`, docs/img/speed-scaling.svg):
// speed in robot-seconds simulated per second against the number of robots, one line per
// engine, on log-log axes. A size an engine was not run at is marked on the axis and its
// reason written under the figure, so a gap never reads as a slow point.
#include <ostream>
#include <string>
#include <vector>

namespace sbs::sim {

/// One size of one line.
struct scaling_point {
  int robots = 0;       ///< robots in the world (> 0)
  double speed = -1;    ///< robot-seconds simulated per second (> 0); < 0: not measured
  std::string missing;  ///< why it was not measured (shown under the figure); "" when measured
};

/// One engine's line.
struct scaling_series {
  std::string name;                   ///< the legend's text
  std::vector<scaling_point> points;  ///< in order of robots
};

/// The figure's content.
struct scaling_figure {
  std::string title;                  ///< the heading (also the SVG's <title>)
  std::string y_label;                ///< the vertical axis's label with its unit
  std::vector<scaling_series> series;  ///< at most 6 lines (colours and markers)
  std::vector<std::string> caption;   ///< lines under the figure: the command, times, commit
};

/// Writes `f` as a standalone SVG; throws std::invalid_argument when no point is measured, a
/// size is not positive or there are more than 6 lines.
void write_scaling_svg(std::ostream& out, const scaling_figure& f);

}  // namespace sbs::sim
