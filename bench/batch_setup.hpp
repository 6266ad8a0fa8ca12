#pragma once
// What the experiment benchmarks share: a rule file compiled as `sbs experiment FILE` compiles
// it, and the default batch's configuration over the shipped scenarios (run from the source tree).
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "lang/compile.hpp"
#include "lab/experiment.hpp"

namespace sbs::bench {

/// The rules of `rules_file`, or null after printing why to stderr.
inline std::shared_ptr<const sbs::compiled_rules> compile_rules(const std::string& rules_file) {
  auto out = sbs::compile_file(rules_file);
  if (!out.rules) {
    fmt::print(stderr, "{}: does not compile\n", rules_file);
    return nullptr;
  }
  return std::make_shared<const sbs::compiled_rules>(std::move(*out.rules));
}

/// The default batch (4 situations x 30 trials + the 12 changes) of `rules_file`.
inline sbs::sim::experiment_config default_batch(const std::string& rules_file) {
  sbs::sim::experiment_config c;
  c.rules_file = rules_file;
  c.scenario_dir = "sim/scenarios";
  return c;
}

}  // namespace sbs::bench
