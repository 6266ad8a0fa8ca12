#pragma once
// The built-in exclusions (docs/language.md, "states"): the one place that says which states
// exclude each other without a `never`. The reference evaluator, the disassembler (`sbs
// table`, `sbs explain`) and lint's feasible-state BDD all build their check from this.
#include <utility>
#include <vector>

#include "model.hpp"

namespace sbs {

/// The exclusions a model's states are under, by state index.
struct builtin_exclusions {
  /// The light(·) states and no-light: at most one of them holds.
  std::vector<int> lights;
  /// Exactly one of `lights` holds: no-light is declared and the light groups cover every
  /// sensor (all eight of a Khepera: the brightest reading can lie on a sensor that is in no
  /// group, and then neither a light state nor no-light holds).
  bool exactly_one_light = false;
  /// (robot(g), robot-leaving(g)) pairs over the same group: never both true.
  std::vector<std::pair<int, int>> robot_leaving;
};

/// The exclusions of `m`'s declared states.
builtin_exclusions builtin_exclusions_of(const model& m);

}  // namespace sbs
