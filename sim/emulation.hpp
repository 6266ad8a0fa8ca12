#pragma once
// How a world behind the serial emulator (`sbs emulate`) is stepped. A real robot's encoders
// and sensors change continuously; a world stepped once per 100 ms control cycle would show a
// driver, unsynchronised with it, frozen frames (zero encoder travel: a false stall) and double
// ones. So the emulator steps its world finer than the robots' control cycle.
#include <optional>
#include <stdexcept>

#include "sim/scenario.hpp"

namespace sbs::sim {

/// The emulator's world step when none is asked for, s (or the control cycle, if shorter).
inline constexpr double default_emulated_step_s = 0.01;

/// A world step the emulator cannot use; what() says the bound, e.g. "0.001 ms is below
/// 0.01 ms, the least physics.step_s".
class emulated_step_error : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Makes `s` a world that world::step() advances by `world_step_s` (nullopt: the default),
/// in whole Box2D steps of at most the scenario's physics.step_s. The step must lie within
/// physics.step_s's own range and be at most the scenario's control cycle; every robot model in
/// the scenario with that cycle (its own, physics.robot, and those its robots name) then takes
/// the step as its cycle, so the world keeps one cycle (a model with a cycle of its own is
/// still refused by the world, as in the simulator). Returns the world step, s. Throws emulated_step_error for a
/// step out of bounds; scenario_error for a robot model the emulator cannot serve (one with no
/// speed step: the D command counts in it).
double step_for_emulation(scenario& s, std::optional<double> world_step_s = std::nullopt);

}  // namespace sbs::sim
