#include "sim/line_finder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sbs::sim {
namespace {

constexpr double deg = std::numbers::pi / 180;
/// Up to this many robots a scan of them all is cheaper than the grid.
constexpr std::size_t scan_max = 32;

/// |a - b| as an angle, deg in [0, 180].
double angle_between(double a_deg, double b_deg) {
  double d = std::fmod(std::abs(a_deg - b_deg), 360.0);
  return d > 180 ? 360 - d : d;
}

double direction_deg(double dx, double dy) { return std::atan2(dy, dx) / deg; }

}  // namespace

line_finder::line_finder(const line_spec& spec) : spec_(spec) {}

void line_finder::build(const world& w) {
  const std::size_t n = w.robot_count();
  poses_.resize(n);
  active_.resize(n);
  r_mm_.resize(n);
  used_.assign(n, 0);
  r_max_mm_ = 0;
  double xlo = 1e300, ylo = 1e300, xhi = -1e300, yhi = -1e300;
  for (std::size_t k = 0; k < n; ++k) {
    active_[k] = w.state(k) == robot_state::active;
    if (!active_[k]) continue;
    poses_[k] = w.robot_pose(k);
    r_mm_[k] = w.model(k).body_diameter_mm / 2;
    r_max_mm_ = std::max(r_max_mm_, r_mm_[k]);
    xlo = std::min(xlo, poses_[k].x_mm), xhi = std::max(xhi, poses_[k].x_mm);
    ylo = std::min(ylo, poses_[k].y_mm), yhi = std::max(yhi, poses_[k].y_mm);
  }
  gridded_ = false;
  if (n <= scan_max || !(xhi >= xlo)) return;
  // One queue step (2 r + gap, the largest r) a cell, at most 2 n cells a side.
  const double cell_mm = 2 * r_max_mm_ + spec_.gap_mm;
  const long nx = std::max(1L, std::min(static_cast<long>((xhi - xlo) / cell_mm) + 1, 2L * static_cast<long>(n)));
  const long ny = std::max(1L, std::min(static_cast<long>((yhi - ylo) / cell_mm) + 1, 2L * static_cast<long>(n)));
  grid_.reset(xlo, ylo, cell_mm, nx, ny);
  for (std::size_t k = 0; k < n; ++k)  // in index order: each cell's list is sorted
    if (active_[k]) grid_.add(k, poses_[k].x_mm, poses_[k].y_mm);
  grid_.finish();
  gridded_ = true;
}

void line_finder::near(double x, double y, double reach, std::vector<std::size_t>& out) const {
  out.clear();
  auto close = [&](std::size_t k) { return std::hypot(poses_[k].x_mm - x, poses_[k].y_mm - y) <= reach; };
  if (!gridded_) {
    for (std::size_t k = 0; k < poses_.size(); ++k)
      if (active_[k] && close(k)) out.push_back(k);
    return;
  }
  // Cells are clamped at the grid's edges, so a robot within reach lies in the cells the
  // reach's square covers (clamped the same way).
  grid_.find_near(x, y, reach, [&](std::size_t k) {
    if (close(k)) out.push_back(k);
    return false;
  });
  std::sort(out.begin(), out.end());
}

const std::vector<line_chain>& line_finder::find(const world& w) {
  found_.clear();
  build(w);
  const double step_mm = 2 * r_max_mm_ + spec_.gap_mm;  // centre to centre, the farthest queued
  std::vector<std::size_t> chain;
  for (std::size_t j = 0; j < w.box_count(); ++j) {
    if (!w.box_present(j)) continue;
    const pose b = w.box_pose(j);
    const auto size = w.box_size_mm(j);
    const double hx = size[0] / 2, hy = size[1] / 2, ca = std::cos(b.heading_deg * deg), sa = std::sin(b.heading_deg * deg);
    near(b.x_mm, b.y_mm, std::hypot(hx, hy) + r_max_mm_ + spec_.contact_mm, near_);
    const std::vector<std::size_t> heads = near_;
    for (std::size_t h : heads) {
      if (used_[h]) continue;
      // The robot's centre in the box's frame, and the box's point nearest to it.
      const pose& p = poses_[h];
      const double dx = p.x_mm - b.x_mm, dy = p.y_mm - b.y_mm;
      const double lx = dx * ca + dy * sa, ly = -dx * sa + dy * ca;
      const double qx = std::clamp(lx, -hx, hx), qy = std::clamp(ly, -hy, hy);
      const double dist = std::hypot(lx - qx, ly - qy);
      if (dist - r_mm_[h] > spec_.contact_mm) continue;
      // Toward that point (toward the centre when the body overlaps the box), in the table's frame.
      const double vx = dist > 1e-9 ? qx - lx : -lx, vy = dist > 1e-9 ? qy - ly : -ly;
      const double toward = direction_deg(vx * ca - vy * sa, vx * sa + vy * ca);
      if (angle_between(toward, p.heading_deg) > spec_.box_ahead_deg) continue;
      chain.assign(1, h);
      used_[h] = 1;
      for (;;) {  // the nearest robot queued behind the chain's last
        const pose& a = poses_[chain.back()];
        near(a.x_mm, a.y_mm, step_mm, near_);
        std::size_t best = poses_.size();
        double best_d = 0;
        for (std::size_t k : near_) {
          if (used_[k]) continue;
          const pose& q = poses_[k];
          const double d = std::hypot(q.x_mm - a.x_mm, q.y_mm - a.y_mm);
          if (d - (r_mm_[chain.back()] + r_mm_[k]) > spec_.gap_mm || d < 1e-9) continue;
          if (angle_between(q.heading_deg, a.heading_deg) > spec_.heading_deg) continue;
          if (angle_between(direction_deg(q.x_mm - a.x_mm, q.y_mm - a.y_mm), a.heading_deg + 180) > spec_.behind_deg) continue;
          if (best == poses_.size() || d < best_d) best = k, best_d = d;
        }
        if (best == poses_.size()) break;
        chain.push_back(best);
        used_[best] = 1;
      }
      if (chain.size() >= static_cast<std::size_t>(spec_.min_queued) + 1) {
        found_.push_back({j, chain});
      } else {
        for (std::size_t k : chain) used_[k] = 0;  // too short: its robots may join another line
        used_[h] = 1;                               // but a head stays a head
      }
    }
  }
  return found_;
}

}  // namespace sbs::sim
