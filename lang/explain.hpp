#pragma once
// `sbs explain` as data: one state vector of one set through the paper's conflict rule (the
// applicable behaviors ranked, the winner, why each other one lost, whether the state can
// occur). `sbs explain` prints it; the studio serves it for a robot's present decision.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compile.hpp"

namespace sbs {

/// One applicable behavior in the ranking.
struct explain_entry {
  int behavior = -1;   ///< index into model::behaviors
  std::string why;     ///< "wins", or "loses to B-4: fewer propositions (1 < 2)"
};

/// The explanation of one decision.
struct explanation {
  int set = -1;                         ///< index into model::sets
  state_vector state = 0;
  std::vector<std::string> true_states; ///< names, in declaration order
  bool feasible = true;
  std::vector<std::string> infeasible_because;
  std::vector<explain_entry> ranking;   ///< winner first; empty: the default runs
  int winner = -1;                      ///< behavior index, -1 = the default action
  int action = -1;                      ///< index into model::actions
};

/// Explains state `s` in set `set` (an index of rules.model.sets).
explanation explain(const compiled_rules& rules, int set, state_vector s);

/// docs/commands.md's `sbs explain --format json` shape: set, state, feasible, (infeasible_because),
/// winner, action, applicable, and ranking [{id, propositions, number, action, why}].
nlohmann::json explanation_json(const compiled_rules& rules, const explanation& e);

}  // namespace sbs
