#pragma once
// The one grid of square cells for the searches that ask what is near a point among many bodies
// (the robots' sensing and free-cycle tests, sim/robot_scene.hpp; the runner's near-robot test;
// the line finder): cells `cell` wide from (x0, y0), nx x ny of them, a point outside falling in
// the nearest edge cell. Items are filed with a counting sort, so that a cell's items keep the
// order they were added in; a search visits the cells of a rectangle row by row, bottom to top,
// each row left to right. Any length unit (mm or Box2D units), the callers'. Internal to sim/.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace sbs::sim {

/// A grid of cells over items of type T (an index, a pointer).
template <class T>
class cell_grid {
 public:
  /// Empties it and sets its cells: `cell` wide (> 0) from (x0, y0), nx x ny of them (>= 1).
  void reset(double x0, double y0, double cell, long nx, long ny) {
    x0_ = x0, y0_ = y0, cell_ = cell, nx_ = nx, ny_ = ny;
    pending_.clear();
    start_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
    items_.clear();
  }
  /// The column of x, clamped to the grid.
  long col(double x) const { return std::clamp(static_cast<long>(std::floor((x - x0_) / cell_)), 0L, nx_ - 1); }
  /// The row of y, clamped to the grid.
  long row(double y) const { return std::clamp(static_cast<long>(std::floor((y - y0_) / cell_)), 0L, ny_ - 1); }
  /// Files `item` at (x, y); it is found once finish() has run.
  void add(const T& item, double x, double y) {
    const auto c = static_cast<std::size_t>(row(y) * nx_ + col(x));
    pending_.push_back({item, c});
    ++start_[c + 1];
  }
  /// Sorts the added items into their cells (a counting sort: each cell keeps the adding order).
  void finish() {
    for (std::size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
    items_.resize(pending_.size());
    fill_.assign(start_.begin(), start_.end() - 1);
    for (const auto& [item, c] : pending_) items_[fill_[c]++] = item;
    pending_.clear();
  }
  /// Calls f(item) for every item in the cells of columns c0..c1 and rows r0..r1 (clamped to
  /// the grid) until f returns true; whether one did.
  template <class F>
  bool find_in_cells(long c0, long c1, long r0, long r1, F&& f) const {
    c0 = std::max(0L, c0), c1 = std::min(nx_ - 1, c1), r0 = std::max(0L, r0), r1 = std::min(ny_ - 1, r1);
    for (long r = r0; r <= r1; ++r)
      for (long c = c0; c <= c1; ++c) {
        const auto cell = static_cast<std::size_t>(r * nx_ + c);
        for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k)
          if (f(items_[k])) return true;
      }
    return false;
  }
  /// The same over the cells that the square of half side `reach` about (x, y) meets.
  template <class F>
  bool find_near(double x, double y, double reach, F&& f) const {
    return find_in_cells(col(x - reach), col(x + reach), row(y - reach), row(y + reach), f);
  }
  /// The cell (column, row) that (x, y) falls in.
  std::pair<long, long> cell_of(double x, double y) const { return {col(x), row(y)}; }
  long columns() const { return nx_; }  ///< nx
  long rows() const { return ny_; }     ///< ny

 private:
  double x0_ = 0, y0_ = 0, cell_ = 1;  ///< the grid's corner and a cell's side, the callers' unit
  long nx_ = 1, ny_ = 1;               ///< cells across and up
  std::vector<std::pair<T, std::size_t>> pending_;  ///< added, not yet sorted: item, cell
  std::vector<std::uint32_t> start_{0, 0};  ///< cell c's items: items_[start_[c] .. start_[c+1])
  std::vector<std::uint32_t> fill_;         ///< finish()'s cursors
  std::vector<T> items_;                    ///< by cell
};

}  // namespace sbs::sim
