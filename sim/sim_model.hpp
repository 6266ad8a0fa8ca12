#pragma once
// A robot model as the simulator uses it: the model (runtime/robot_model.hpp) and what its
// robots' drive and sensor reads need, precomputed in Box2D units (sim/units.hpp). Internal to
// sim/: the world builds one per model (sim/world.cpp), its robots read it.
#include <box2d/box2d.h>

#include <array>
#include <cstdint>
#include <vector>

#include "runtime/robot_model.hpp"
#include "sim/proximity_sensor.hpp"

namespace sbs::sim {

/// A reading rounded to the nearest count and clamped to 0..max (robot_model::ir_reading_max;
/// NaN: 0). Branch-free: the noise makes the clamps unpredictable.
inline int to_count(double v, int max) {
  const double top = max;
  v = v > 0 ? v : 0.0;
  v = v < top ? v : top;
  return static_cast<int>(v + 0.5);
}

/// How far inside the body a proximity ray starts, mm: an object touching the sensor is still hit.
inline constexpr double proximity_ray_back_mm = 6;

/// A response curve with a bucket index over its segments: the same points and the same
/// arithmetic as interpolate_curve (sim/sensor_curves.cpp), so the same value bit for bit,
/// without the binary search (two readings per sensor per cycle).
struct fast_curve {
  std::vector<double> xs, ys;  ///< the curve's points: distance mm, reading counts
  double past_end = 0;         ///< the reading past the last point, counts
  double x0 = 0, inv_w = 0;    ///< the first point, mm; 1 / a bucket's width, 1/mm
  /// Per bucket: a segment index i >= 1 with xs[i-1] <= every x that falls in the bucket.
  std::vector<std::uint8_t> start;

  /// Takes the points (x mm, y counts) and the reading past the end; builds the buckets.
  void build(const std::vector<double>& x, const std::vector<double>& y, double past) {
    xs = x;
    ys = y;
    past_end = past;
    start.clear();
    if (xs.size() < 2 || xs.size() > 255 || !(xs.back() > xs.front())) return;  // the slow path
    constexpr int buckets = 128;
    x0 = xs.front();
    const double w = (xs.back() - x0) / buckets;
    inv_w = 1 / w;
    for (int b = 0; b < buckets; ++b) {
      const double edge = x0 + b * w - 1e-6 * w;  // below any x the bucket can receive
      std::size_t i = 1;
      while (i + 1 < xs.size() && xs[i] <= edge) ++i;
      start.push_back(static_cast<std::uint8_t>(i));
    }
  }

  /// The reading at `x` mm, counts.
  double operator()(double x) const {
    if (start.empty()) return interpolate_curve(xs, ys, x, past_end);
    if (x <= xs.front()) return ys.front();
    if (!(x < xs.back())) return x == xs.back() ? ys.back() : past_end;
    std::size_t b = static_cast<std::size_t>((x - x0) * inv_w);
    if (b >= start.size()) b = start.size() - 1;
    std::size_t i = start[b];
    while (xs[i] <= x) ++i;
    const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    return ys[i - 1] + t * (ys[i] - ys[i - 1]);
  }
};

/// A sensor's mount in the robot frame, Box2D units, with its three ray directions.
struct mount {
  b2Vec2 pos, axis;    ///< position, units; unit vector of its axis
  b2Vec2 ray[3];       ///< the proximity rays' unit directions (-a, 0, +a about the axis)
  double ray_cos[3];   ///< cos of each ray's angle off the axis
};

/// A robot model as the world uses it: the model and what its robots' steps and reads need,
/// precomputed in Box2D units.
struct sim_model {
  robot_model m;                ///< the model as read
  double radius_u = 0;          ///< body radius, units
  double half_base_u = 0;       ///< half the wheel base, units
  double mount_reach_u = 0;     ///< the farthest sensor mount from the centre, units
  /// A proximity ray's length, units: the proximity curve's last distance (beyond it the
  /// model's sensors see nothing: 120 mm on the Khepera, 70 on the e-puck) plus
  /// proximity_ray_back_mm.
  double ray_max_u = 0;
  /// A read's reach: how far from the robot's centre its proximity rays can hit, units
  /// (radius_u + ray_max_u). The one statement of it: the reads and the world's sensing grid
  /// (robot_scene::grid) derive from it.
  double read_reach_u = 0;
  std::array<mount, 8> mounts;  ///< the 8 sensors
  fast_curve proximity_curve, light_curve;  ///< the model's response curves (mm -> counts)
  /// Builds it; `half_angle_rad` is the proximity rays' spread (physics), rad.
  sim_model(const robot_model& model, double half_angle_rad);
};

}  // namespace sbs::sim
