// --physics KEY=VALUE (cli/physics_option.hpp).
#include "physics_option.hpp"

namespace sbs::cli {

CLI::Option* add_physics_option(CLI::App* cmd, std::vector<sim::physics_override>& target) {
  return cmd
      ->add_option_function<std::vector<std::string>>(
          "--physics",
          [&target](const std::vector<std::string>& texts) {
            target.clear();
            try {
              for (const auto& text : texts) target.push_back(sim::parse_physics_override(text));
              sim::scenario probe;  // the defaults: a value out of range is refused now, not mid-batch
              sim::apply_physics_overrides(probe, target);
            } catch (const sim::scenario_error& e) {
              throw CLI::ValidationError(e.what());
            }
          },
          "set a [physics] key in every scenario, e.g. step_s=0.002 (repeatable; docs/simulator.md)")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

}  // namespace sbs::cli
