#include "sim/emulation.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace sbs::sim {

double step_for_emulation(scenario& s, std::optional<double> world_step_s) {
  auto& ph = s.physics;
  std::vector<robot_model*> models{&ph.robot};
  for (auto& [name, m] : s.models) models.push_back(&m);
  const std::string where = s.path.empty() ? s.name : s.path;
  // A model file must give a speed step; a scenario may set its own to 0 (no D command then).
  if (!(ph.robot.speed_step_mm_s > 0))
    throw scenario_error(fmt::format("{}: key 'physics.speed_quantum_mm_s': the emulator needs a speed step (the D "
                                     "command counts in it)", where));
  const double cycle_s = ph.robot.control_cycle_s;
  const auto [lo, hi] = *physics_key_range("step_s");
  const double step = world_step_s.value_or(std::min(default_emulated_step_s, cycle_s));
  if (!(step >= lo))
    throw emulated_step_error(fmt::format("{:g} ms is below {:g} ms, the least physics.step_s", step * 1000, lo * 1000));
  if (step > hi)
    throw emulated_step_error(fmt::format("{:g} ms is above {:g} ms, the most physics.step_s", step * 1000, hi * 1000));
  if (step > cycle_s * (1 + 1e-9))
    throw emulated_step_error(
        fmt::format("{:g} ms is above the scenario's control cycle ({:g} ms)", step * 1000, cycle_s * 1000));
  if (step < cycle_s) {
    // Whole Box2D steps of at most the scenario's length in each world step.
    ph.step_s = step / std::ceil(step / ph.step_s - 1e-9);
    // A model with a cycle of its own stays so: the world refuses it, as the simulator does.
    for (robot_model* m : models)
      if (std::abs(m->control_cycle_s - cycle_s) <= 1e-9) m->control_cycle_s = step;
  }
  return step;
}

}  // namespace sbs::sim
