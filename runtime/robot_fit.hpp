#pragma once
// What a rule file asks of one robot model that the robot cannot give: thresholds in mm beyond
// its proximity curve, wheel speeds above its top speed. `sbs check` and `sbs lint` report
// these as diagnostics (docs/lint.md, docs/robots.md); the controller saturates speeds anyway.
#include <string_view>

#include "lang/diagnostic.hpp"
#include "lang/model.hpp"
#include "runtime/robot_model.hpp"

namespace sbs {

/// A threshold in mm on `robot`: a note per threshold saying its raw value (when `notes`), and
/// for one beyond the curve a `[proximity-range]` diagnostic of severity `beyond` (an error
/// for the model the user named, a warning when every shipped model is tried).
diagnostics threshold_diagnostics(const model& m, const robot_model& robot, bool notes,
                                  severity beyond);

/// A `[sensor-range]` warning per raw threshold (object-threshold, presence-threshold,
/// change-threshold, light-change-threshold; not one written in mm) that no reading of
/// `robot` can reach (above its ir_reading_max) or that every reading reaches (0 for the
/// object and presence levels): the states on it then never hold, or always. It names the
/// model's largest reading and points at the value in `source`, the text `m` was checked
/// from (no place for a default never written).
diagnostics reading_diagnostics(const model& m, const robot_model& robot, std::string_view source);

/// A `[speed-limit]` warning per action step whose wheel speed, mm/s, exceeds
/// robot.max_wheel_speed_mm_s: it names both speeds and the step's place.
diagnostics speed_diagnostics(const model& m, const robot_model& robot);

}  // namespace sbs
