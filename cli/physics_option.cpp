// --physics KEY=VALUE (cli/physics_option.hpp).
#include "physics_option.hpp"

#include <sys/stat.h>

#include <fmt/core.h>

#include "lab/experiment.hpp"
#include "sim/runner.hpp"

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
          "set a [physics] key in every scenario, e.g. step_s=0.002 (repeatable; default: each scenario's own; docs/simulator.md)")
      ->type_name("KEY=VALUE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

bool physics_fits(const std::string& cmd, const std::vector<std::string>& scenario_files,
                  const std::vector<sim::physics_override>& overrides, const compiled_rules& rules) {
  if (overrides.empty()) return true;
  for (const auto& file : scenario_files) {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;  // a FIFO's open would wait
    sim::scenario s;
    try {
      s = sim::load_scenario(file);
    } catch (const std::exception&) {
      continue;  // the file's own fault: the run reports it (exit 1)
    }
    try {
      sim::apply_physics_overrides(s, overrides);
    } catch (const sim::scenario_error& e) {
      fmt::print(stderr, "sbs {}: error: {} (in `{}`)\n", cmd, e.what(), file);
      return false;
    }
    // A cycle the flag set that is not the rules': the flag's fault. A file whose own cycle
    // differs is the file's (the run says so, exit 1).
    std::string flag;
    for (const auto& o : overrides)
      if (o.key == "control_cycle_s") flag = fmt::format("--physics {}={}", o.key, o.value);
    if (flag.empty()) continue;
    try {
      sim::check_cycle(rules, s);
    } catch (const sim::cycle_mismatch& e) {
      fmt::print(stderr, "sbs {}: error: {}: key 'physics.control_cycle_s': {}\n", cmd, flag, e.what());
      return false;
    }
  }
  return true;
}

std::vector<std::string> batch_scenario_files(const std::string& dir, const std::vector<std::string>& situations,
                                              bool transitions) {
  std::vector<std::string> files;
  for (const auto& s : situations) files.push_back(sim::situation_scenario_path(dir, s));
  if (transitions)
    for (const auto& [from, to] : sim::all_transitions()) files.push_back(sim::transition_scenario_path(dir, from, to));
  return files;
}

}  // namespace sbs::cli
