#pragma once
// The Khepera's proximity (reflected IR) response, as simulated.
//
// Curve: piecewise linear through the points physics.proximity_distance_mm /
// physics.proximity_reading (default: the Khepera II measured against a white wall,
// docs/khepera.md): 1023 at 0-8 mm, 1000 at 10, 450 at 20, 275 at 30, 190 at 40, 150 at 50,
// 125 at 60, 110 at 70, 100 at 80, 90 at 90, 80 at 100, then down to 0 at 120 mm; 0 beyond.
// Every object reflects alike (walls, boxes, robots).
// Geometry: each sensor casts 3 rays from its mount, at -a, 0, +a around its axis
// (a = physics.proximity_ray_half_angle_deg, default 15, after Enki); a ray that hits at
// distance d counts as d*cos(angle off axis) (so a wall face-on reads the table exactly);
// the reading is the highest of the three. Noise: Gaussian, sd physics.proximity_noise_sd
// counts (default 10), added to the reading, then rounded and clamped to 0..1023.
#include <vector>

namespace sbs::sim {

/// Piecewise-linear y(x) through (xs, ys), xs increasing; y(xs.front()) below, 0 past the end.
double interpolate_curve(const std::vector<double>& xs, const std::vector<double>& ys, double x,
                         double past_end);

/// Noise-free proximity reading for an object at `distance_mm` along the sensor's axis.
/// E.g. 450 at 20 mm, 150 at 50 mm with the default table.
double proximity_response(const std::vector<double>& distance_mm, const std::vector<double>& reading,
                          double distance_mm_value);

}  // namespace sbs::sim
