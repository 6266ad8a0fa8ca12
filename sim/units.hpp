#pragma once
// The one place where the world's scale is set. Box2D's tolerances (linear slop 0.05 units,
// max translation 2 units a step) suit bodies 0.1-10 units across, so 1 unit = 1 cm: a
// Khepera is 5.5 units. Masses are kg, so forces are kg*cm/s^2 (1 N = 100 units).
// 1 unit = 1 dm was tried for speed (Box2D's broad-phase margin, 0.1 units, would be 10 mm
// instead of 1 mm), with every conversion through here: free driving stayed the same to float
// rounding, but Box2D's slop (0.5 mm) and polygon skin (1 mm) grow with the unit, and pushing
// changed (S1 57.7% -> 63.8% over 3 x 1000 trials; two robots lost a heavy box on 7 of 60
// seeds, none at 1 cm). The margin alone is widened instead (sim/world.cpp, MoveProxy).
#include <numbers>

namespace sbs::sim::units {

inline constexpr double per_mm = 0.1;                  ///< Box2D units per mm
inline constexpr double mm(double units) { return units / per_mm; }   ///< units -> mm
inline constexpr double len(double mm) { return mm * per_mm; }        ///< mm -> units
inline constexpr double kg(double grams) { return grams / 1000.0; }  ///< g -> kg (mass unit)
/// N -> kg*unit/s^2 (1 N = 1 kg*m/s^2 = 1000 * per_mm units; the product is exactly 100 here).
inline constexpr double force(double newtons) { return newtons * (1000.0 * per_mm); }
/// Degrees per radian: 180 / pi, the same double as the 57.29577951308232 it replaced.
inline constexpr double deg_per_rad = 180 / std::numbers::pi;
inline constexpr double deg(double rad) { return rad * deg_per_rad; }  ///< rad -> deg
inline constexpr double rad(double deg) { return deg / deg_per_rad; }  ///< deg -> rad

}  // namespace sbs::sim::units
