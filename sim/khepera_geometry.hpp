#pragma once
// Where a Khepera's 8 IR sensors sit (khepera.md, after Webots' Khepera1 model). Robot frame:
// x forward, y left, mm; direction CCW from forward, deg. The same 8 parts read proximity
// (reflected IR) and ambient light. The paper: forward = 1-4, back = 6-7, left = 0, right = 5.
#include <array>

namespace sbs::sim {

/// One sensor's place on the body.
struct sensor_mount {
  double x_mm, y_mm;  ///< position in the robot frame, mm
  double dir_deg;     ///< facing, deg CCW from forward
};

/// The 8 sensors, numbered as the robot numbers them (clockwise from the left side).
inline constexpr std::array<sensor_mount, 8> khepera_sensors{{
    {12, 24.5, 85},   // 0 left
    {21, 18.5, 45},   // 1 front-left
    {27, 7.5, 0},     // 2 front, left of centre
    {27, -7.5, 0},    // 3 front, right of centre
    {21, -18.5, -45}, // 4 front-right
    {12, -24.5, -85}, // 5 right
    {-26, -9, 180},   // 6 back-right
    {-26, 9, 180},    // 7 back-left
}};

}  // namespace sbs::sim
