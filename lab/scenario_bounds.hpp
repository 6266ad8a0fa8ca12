#pragma once
// What a scenario's own physics rule out, read off its file: a task no run can do, so a 0%
// row is the design (the paper's S4: one robot, a heavy box) and not a failure of the rules.
#include <optional>
#include <string>

#include "sim/scenario.hpp"

namespace sbs::sim {

/// Why no run of `s` can bring every box to the goal, or nullopt when its physics allow it.
/// A robot pushes on the world through its tyres only: at most tyre_friction x its weight, N,
/// in any direction, so all the robots together (those placed and those events add) push at
/// most the sum of theirs; a box slides only under more than box_table_friction x its weight.
/// "cannot succeed by design (1 robot, heavy box): 1 robot pushes at most 0.34 N, the heavy
/// box needs 0.39 N to slide".
std::optional<std::string> cannot_succeed_note(const scenario& s);

}  // namespace sbs::sim
