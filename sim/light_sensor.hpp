#pragma once
// The Khepera's ambient light response, as simulated. LOWER is BRIGHTER.
//
// Curve: facing the lamp at distance d, the reading is piecewise linear through
// physics.light_distance_mm / physics.light_reading (default, docs/khepera.md's 50 W lamp):
// 20 at 0, 75 at 75 mm, 100 at 100, 250 at 200, 375 at 400, 400 at 550, 425 at 750,
// 450 at 900, 500 (dark) from 1500 mm on.
// Angle: the light reaching a sensor follows the cosine of the angle between its axis and the
// lamp (intensity ~ cos(theta) / d^2), so a sensor at angle theta reads what a sensor facing
// the lamp reads at the equivalent distance d / sqrt(cos(theta)). From behind (cos <= 0): dark.
// Occlusion: robots are opaque (a robot whose disc crosses the segment sensor -> lamp puts
// the sensor in the dark); boxes are clear plastic and walls are low: neither occludes.
// Dark = physics.light_dark_reading (default 500). Noise: Gaussian, sd
// physics.light_noise_relative (default 3%) of the reading; rounded, clamped to 0..1023.
#include <vector>

namespace sbs::sim {

/// Noise-free light reading of a sensor `distance_mm` from the lamp, at `cos_angle` between
/// its axis and the lamp's direction (1 = facing it). E.g. 250 facing the lamp at 200 mm.
double light_response(const std::vector<double>& distance_mm, const std::vector<double>& reading,
                      double dark, double distance_mm_value, double cos_angle);

}  // namespace sbs::sim
