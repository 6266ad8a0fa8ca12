#pragma once
// The robot as the runtime sees it: a small interface (after Enki). The simulated robot
// (sim/) and the serial Khepera or e-puck (robot/) implement it; the runtime knows neither.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace sbs {

/// One reading of everything a Khepera senses, taken at the start of a control cycle.
struct sensor_frame {
  /// Reflected IR, sensors 0..7 (docs/khepera.md numbering): 0 = nothing, 1023 = touching.
  /// About 450 at 20 mm, 150 at 50 mm against a white wall.
  std::array<int, 8> proximity{};
  /// Ambient light, sensors 0..7: LOWER is BRIGHTER; about 500 in the dark, 20-50 under a lamp.
  std::array<int, 8> light{};
  /// Wheel encoders [left, right], pulses of 0.08 mm of wheel travel, signed, wrapping 32-bit.
  std::array<std::int32_t, 2> encoders{};
  /// Time of the reading, s, from the start of the run (simulated or wall clock).
  double time_s = 0;
};

/// A robot the runtime can drive. Errors of the link (a serial robot that stops answering)
/// are thrown as robot_error.
class robot {
 public:
  virtual ~robot() = default;
  /// Reads all sensors now.
  virtual sensor_frame read_sensors() = 0;
  /// Commands the wheel speeds, mm/s (positive = forward); held until the next command.
  /// A Khepera quantizes to 8 mm/s and saturates at about 1016 mm/s.
  virtual void set_wheel_speeds(double left_mm_s, double right_mm_s) = 0;
  /// Stops both wheels. Must be safe to call on every way out, even after an error.
  virtual void stop() { set_wheel_speeds(0, 0); }
};

/// A failure of the robot or its link: what was sent, what came back, how long it waited.
class robot_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sbs
