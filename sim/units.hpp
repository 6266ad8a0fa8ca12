#pragma once
// The one place where the world's scale is set. Box2D's tolerances (linear slop 0.05 units,
// max translation 2 units a step) suit bodies 0.1-10 units across, so 1 unit = 1 cm: a
// Khepera is 5.5 units. Masses are kg, so forces are kg*cm/s^2 (1 N = 100 units).
namespace sbs::sim::units {

inline constexpr double per_mm = 0.1;                  ///< Box2D units per mm
inline constexpr double mm(double units) { return units / per_mm; }   ///< units -> mm
inline constexpr double len(double mm) { return mm * per_mm; }        ///< mm -> units
inline constexpr double kg(double grams) { return grams / 1000.0; }  ///< g -> kg (mass unit)
inline constexpr double force(double newtons) { return newtons * 100.0; }  ///< N -> units
inline constexpr double deg(double rad) { return rad * 57.29577951308232; }
inline constexpr double rad(double deg) { return deg / 57.29577951308232; }

}  // namespace sbs::sim::units
