#pragma once
// Lines of robots on the table at one moment (paper Sec. III-D, Fig. 8): a head robot pushing a
// box, and the robots queued behind it one after another. Geometry only, from the world's poses
// and the scenario's [line] keys (sim/scenario.hpp line_spec); it never changes the world.
// Heads are looked for around each box, then the queue behind each head, with a grid of the
// robots: the cost is linear in the robots, not quadratic (swarms of 10,000).
#include <cstddef>
#include <vector>

#include "sim/cell_grid.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace sbs::sim {

/// One line seen at one moment.
struct line_chain {
  std::size_t box = 0;               ///< the box its head pushes (world box index)
  std::vector<std::size_t> robots;   ///< robot indices: the head first, then each one behind
  bool operator==(const line_chain&) const = default;
};

/// Finds the lines of a world; keeps its buffers from one call to the next.
class line_finder {
 public:
  /// Each robot's body is its own model's (world::model): a world may mix robots.
  explicit line_finder(const line_spec& spec);

  /// Every line now: per present box (in index order) each active robot that pushes it (in
  /// index order) with the chain behind it, kept when at least spec.min_queued robots queue.
  /// A robot belongs to one line at most. Same world, same answer.
  const std::vector<line_chain>& find(const world& w);

 private:
  /// The active robots within `reach_mm` of (x, y), centre to centre, by index.
  void near(double x_mm, double y_mm, double reach_mm, std::vector<std::size_t>& out) const;
  void build(const world& w);

  line_spec spec_;
  double r_max_mm_ = 0;         ///< the largest active robot's body radius, mm
  std::vector<double> r_mm_;   ///< per robot: its body radius, mm
  std::vector<pose> poses_;
  std::vector<char> active_, used_;
  /// The active robots by cell, a queue step (2 r_max + gap) a cell; unused (gridded_ false)
  /// below scan_max robots, where a scan is cheaper.
  cell_grid<std::size_t> grid_;
  bool gridded_ = false;
  std::vector<std::size_t> near_;
  std::vector<line_chain> found_;
};

}  // namespace sbs::sim
