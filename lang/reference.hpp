#pragma once
// The reference evaluator: the paper's conflict resolution applied directly to the rules, no
// table. Slow on purpose and obviously right; the oracle the compiled tables are tested against.
#include <vector>

#include "model.hpp"

namespace sbs {

/// The behaviors of `set` whose IF part holds in `s`, ranked: the winner first (most distinct
/// propositions, then smallest number).
std::vector<int> reference_applicable(const model& m, int set, state_vector s);

/// The winning behavior (index into m.behaviors) of `set` in `s`, or -1: the default runs.
int reference_decide(const model& m, int set, state_vector s);

/// True when `s` respects the built-in exclusions and every `never` (docs/language.md).
bool reference_feasible(const model& m, state_vector s);

}  // namespace sbs
